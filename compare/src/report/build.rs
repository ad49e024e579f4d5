//! Building a report: the plan of runs, then every piece of work (runs, formula checks,
//! comparator science, studies) in parallel, assembled in plan order.

use std::time::Instant;

use analytic::Params;
use analytic::checks::{self, Derivation, Linearity};
use rayon::prelude::*;

use crate::error::ScenarioError;
use crate::front::{FrontReport, Grid, front};
use crate::local::{LocalReport, LocalSpec, local};
use crate::progress::Progress;
use crate::registry::{self, SYSTEMS};
use crate::run::{RunOptions, RunReport, add_agreement, run};
use crate::scenario::Scenario;
use crate::study::{Study, StudyResult};
use crate::sweep::{SweepReport, SweepSpec, modest_base, sweep};
use crate::system::System;

use super::model::{
    BuildTimings, CHECK_SAMPLES, CHECK_SEED, PieceTiming, REPORT_SAMPLES, Report, ReportOptions,
    SCHEMA_VERSION,
};

/// The runs of a report: every system's default scenario in each of its flavours, or the
/// given scenarios (one without a flavour stands for all of its system's flavours).
pub fn plan(scenarios: Option<Vec<Scenario>>) -> Result<Vec<Scenario>, ScenarioError> {
    let given = match scenarios {
        Some(s) => s,
        None => SYSTEMS.iter().map(|s| (s.default_scenario)()).collect(),
    };
    let mut out = Vec::new();
    for scenario in given {
        if scenario.flavour.is_some() {
            out.push(scenario);
            continue;
        }
        for flavour in registry::find(&scenario.system)?.flavours {
            let mut s = scenario.clone();
            s.flavour = Some(flavour.name.to_string());
            out.push(s);
        }
    }
    Ok(out)
}

/// One piece of a report's work. Pieces run in parallel (rayon, over every core unless
/// `RAYON_NUM_THREADS` says otherwise) and are assembled in plan order, so the report is the
/// same whatever the number of threads.
enum Piece<'a> {
    /// A planned scenario in one flavour.
    Run(&'a Scenario),
    /// A system's modest sweep, one-step error and front.
    Science(&'static System),
    /// A system's formula checks: derivations and superposition.
    Checks(&'static System),
    /// One of a system's studies.
    Study(&'static System, &'static Study),
}

/// A system's comparator science.
struct Science {
    sweep: Option<SweepReport>,
    local: LocalReport,
    front: FrontReport,
}

/// What a piece produced.
enum Done {
    Run(Box<RunReport>),
    Science(Box<Science>),
    Checks {
        derivations: Vec<Derivation>,
        linearity: Linearity,
    },
    Study(StudyResult),
}

impl Piece<'_> {
    /// The section of `timings.json`'s budget the piece counts in.
    fn section(&self) -> &'static str {
        match self {
            Piece::Run(_) => "runs",
            Piece::Science(_) => "sweeps, one-step errors, fronts",
            Piece::Checks(_) => "formula checks",
            Piece::Study(..) => "studies",
        }
    }

    /// What the progress bar and `timings.json` call it.
    fn label(&self) -> String {
        match self {
            Piece::Run(s) => format!("{} ({})", s.system, s.flavour.as_deref().unwrap_or("")),
            Piece::Science(system) => format!("{} sweep, one-step error, front", system.id()),
            Piece::Checks(system) => format!("{} formula checks", system.id()),
            Piece::Study(system, study) => format!("{} study {}", system.id(), study.name),
        }
    }

    fn run(&self, options: ReportOptions) -> Result<Done, ScenarioError> {
        let shortened = |mut scenario: Scenario| {
            if options.quick {
                scenario.horizon /= 10.0;
            }
            scenario
        };
        Ok(match self {
            Piece::Run(s) => {
                let run_options = RunOptions {
                    samples: REPORT_SAMPLES,
                };
                let resolved = shortened((*s).clone()).resolve()?;
                let mut report = run(&resolved, run_options)?;
                add_agreement(&resolved, &mut report);
                Done::Run(Box::new(report))
            }
            Piece::Science(system) => {
                let scenario = shortened((system.default_scenario)());
                let resolved = scenario.resolve()?;
                let modest = modest_base(&scenario);
                let modest_resolved = modest.resolve()?;
                let continuous = resolved.model.info().kind == analytic::Kind::Continuous;
                Done::Science(Box::new(Science {
                    sweep: continuous
                        .then(|| sweep(&modest, &SweepSpec::modest(&modest_resolved)))
                        .transpose()?,
                    local: local(&resolved, &LocalSpec::modest(&resolved))?,
                    front: front(&modest, &Grid::modest(&modest_resolved))?,
                }))
            }
            Piece::Checks(system) => {
                let params = Params::defaults(system.model.info);
                let model = system.model.build(&params, 0)?;
                Done::Checks {
                    derivations: checks::derivations(
                        system.model,
                        &params,
                        CHECK_SAMPLES,
                        CHECK_SEED,
                    ),
                    linearity: checks::superposition(model.as_ref(), CHECK_SAMPLES, CHECK_SEED),
                }
            }
            Piece::Study(_, study) => Done::Study((study.run)(options.quick)?),
        })
    }
}

/// Runs the planned scenarios, then the formula checks and studies of their systems, every
/// piece in parallel; the result does not depend on the number of threads.
pub fn build(
    plan: &[Scenario],
    options: ReportOptions,
    progress: &dyn Progress,
) -> Result<Report, ScenarioError> {
    let started = Instant::now();
    let mut systems: Vec<&'static System> = Vec::new();
    for s in plan {
        let system = registry::find(&s.system)?;
        if !systems.iter().any(|x| x.id() == system.id()) {
            systems.push(system);
        }
    }
    let mut pieces: Vec<Piece> = plan.iter().map(Piece::Run).collect();
    for &system in &systems {
        pieces.push(Piece::Science(system));
        pieces.push(Piece::Checks(system));
        pieces.extend(
            system
                .studies
                .iter()
                .map(|study| Piece::Study(system, study)),
        );
    }
    progress.begin(pieces.len());
    let outcomes: Vec<Result<(Done, f64), ScenarioError>> = pieces
        .par_iter()
        .map(|piece| {
            let start = Instant::now();
            let done = piece.run(options)?;
            progress.done(&piece.label());
            Ok((done, start.elapsed().as_secs_f64()))
        })
        .collect();
    let mut report = Report {
        schema_version: SCHEMA_VERSION,
        generator: format!("xval {}", env!("CARGO_PKG_VERSION")),
        quick: options.quick,
        runs: Vec::new(),
        derivations: Vec::new(),
        linearity: Vec::new(),
        studies: Vec::new(),
        sweeps: Vec::new(),
        local_errors: Vec::new(),
        fronts: Vec::new(),
        timings: BuildTimings {
            threads: rayon::current_num_threads(),
            wall: started.elapsed().as_secs_f64(),
            pieces: Vec::new(),
        },
    };
    // In plan order: the first failing piece is the one reported, whatever finished first.
    for (piece, outcome) in pieces.iter().zip(outcomes) {
        let (done, seconds) = outcome?;
        report.timings.pieces.push(PieceTiming {
            piece: piece.label(),
            section: piece.section(),
            seconds,
        });
        match done {
            Done::Run(r) => report.runs.push(*r),
            Done::Science(science) => {
                report.sweeps.extend(science.sweep);
                report.local_errors.push(science.local);
                report.fronts.push(science.front);
            }
            Done::Checks {
                derivations,
                linearity,
            } => {
                report.derivations.extend(derivations);
                report.linearity.push(linearity);
            }
            Done::Study(s) => report.studies.push(s),
        }
    }
    Ok(report)
}
