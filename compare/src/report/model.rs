//! The report's types: what a report holds ([`Report`]), what to run ([`ReportOptions`]),
//! its constants and its wall-clock figures (written to `timings.json`, never to `report.json`).

use analytic::checks::{Derivation, Linearity};
use serde::Serialize;

use crate::front::FrontReport;
use crate::local::LocalReport;
use crate::run::RunReport;
use crate::study::StudyResult;
use crate::sweep::SweepReport;

/// Trajectory samples kept per run for the plots.
pub const REPORT_SAMPLES: usize = 1000;

/// Samples of the formula checks (superposition, variant agreement), and their seed.
pub const CHECK_SAMPLES: usize = 1000;
pub const CHECK_SEED: u64 = 0x5EED_0FC4_EC00;

/// Version of the layout of `report.json`; bumped when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

/// How much of a report to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReportOptions {
    /// A tenth of each default horizon: a quick look, not the numbers to quote.
    pub quick: bool,
    /// Also write `csv/<system>-<flavour>.csv` with the plotted trajectories.
    pub csv: bool,
}

/// Every system × flavour run.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub schema_version: u32,
    pub generator: String,
    pub quick: bool,
    pub runs: Vec<RunReport>,
    /// Every model variant (formula as printed, independent derivation) against the default.
    pub derivations: Vec<Derivation>,
    /// The superposition test of every model, beside what the book says.
    pub linearity: Vec<Linearity>,
    pub studies: Vec<StudyResult>,
    /// A modest convergence study of every continuous-time system (its default scenario over an
    /// eighth of its horizon, dt × 2 … 1/8).
    pub sweeps: Vec<SweepReport>,
    /// The one-step error of every system's flavours at sampled states.
    pub local_errors: Vec<LocalReport>,
    /// A modest speed–accuracy front of every system (dt × 1, 1/2, 1/4; substeps 1, 4).
    pub fronts: Vec<FrontReport>,
    /// Wall-clock figures of the build: written to `timings.json`, left out of `report.json`.
    pub timings: BuildTimings,
}

/// Wall-clock seconds of one piece of a report (in `timings.json`, never in `report.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PieceTiming {
    pub piece: String,
    /// Its section of the budget (`runs`, `studies`, …).
    pub section: &'static str,
    pub seconds: f64,
}

/// One section of a report's time budget (in `timings.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionBudget {
    pub section: &'static str,
    pub pieces: usize,
    /// Wall-clock seconds summed over its pieces (on whichever thread ran each).
    pub seconds: f64,
    /// Of the work summed over every section.
    pub share: f64,
}

/// The time budget of a report: each section's work, and the longest single piece (which
/// bounds the wall time however many threads there are).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Budget {
    /// Seconds of work summed over every piece and the rendering.
    pub work: f64,
    pub sections: Vec<SectionBudget>,
    pub longest_piece: Option<PieceTiming>,
    /// The longest piece's seconds over `work`.
    pub longest_share: f64,
}

impl Budget {
    /// The budget of `build`'s pieces plus `rendering` seconds (writing the files).
    pub fn of(build: &BuildTimings, rendering: f64) -> Budget {
        let mut sections: Vec<SectionBudget> = Vec::new();
        for p in &build.pieces {
            match sections.iter_mut().find(|s| s.section == p.section) {
                Some(s) => {
                    s.pieces += 1;
                    s.seconds += p.seconds;
                }
                None => sections.push(SectionBudget {
                    section: p.section,
                    pieces: 1,
                    seconds: p.seconds,
                    share: 0.0,
                }),
            }
        }
        sections.push(SectionBudget {
            section: "rendering",
            pieces: 1,
            seconds: rendering,
            share: 0.0,
        });
        let work: f64 = sections.iter().map(|s| s.seconds).sum();
        for s in &mut sections {
            s.share = if work > 0.0 { s.seconds / work } else { 0.0 };
        }
        let longest_piece = build
            .pieces
            .iter()
            .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
            .cloned();
        let longest_share = match &longest_piece {
            Some(p) if work > 0.0 => p.seconds / work,
            _ => 0.0,
        };
        Budget {
            work,
            sections,
            longest_piece,
            longest_share,
        }
    }
}

/// Wall-clock figures of building a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildTimings {
    /// Threads the pieces ran on.
    pub threads: usize,
    /// Seconds from the first piece started to the last finished.
    pub wall: f64,
    /// Each piece, in plan order.
    pub pieces: Vec<PieceTiming>,
}
