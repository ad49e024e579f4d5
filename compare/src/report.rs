//! The report over every system: each default scenario in each flavour, as a table,
//! `index.html` (plots; see [`crate::html`]), `report.json` (deterministic: no wall-clock
//! figures, no trajectories; fields documented in `docs/report-json.md`), `timings.json`,
//! `summary.md` and, on request, one CSV of trajectories per run.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use analytic::Params;
use analytic::checks::{self, Derivation, Linearity};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::ScenarioError;
use crate::files::{self, WriteError, write_atomically};
use crate::front::{FrontReport, Grid, front};
use crate::local::{LocalReport, LocalSpec, local};
use crate::registry::{self, SYSTEMS, System};
use crate::run::{RunOptions, RunReport, Timings, Verdict, add_agreement, run};
use crate::scenario::Scenario;
use crate::progress::Progress;
use crate::study::{Study, StudyResult};
use crate::sweep::{FloorCause, SweepReport, SweepSpec, modest_base, sweep};
use crate::text::{md_table, round, sci, table};
use crate::trust::Growth;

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

const HEADER: [&str; 11] = [
    "system",
    "ex.",
    "flavour",
    "agreement",
    "accuracy",
    "worst component: error / scale",
    "tolerance",
    "band",
    "energy drift",
    "residual",
    "µs/step",
];

fn verdict_word(r: &RunReport) -> String {
    match (r.verdict, &r.divergence) {
        (Verdict::Diverged, Some(d)) => format!("diverged ({} at {})", d.side, d.when()),
        (Verdict::Diverged, None) => "diverged (a non-finite metric)".to_string(),
        (v, _) => v.word().to_string(),
    }
}

/// The component whose error is the largest fraction of its tolerance, as `name: error unit /
/// scale unit (from) = x %`, and its tolerance with its unit.
pub fn worst_component(a: &crate::accuracy::Accuracy) -> (String, String) {
    let worst = a
        .components
        .iter()
        .filter(|c| c.relative.is_finite())
        .max_by(|p, q| p.relative.total_cmp(&q.relative));
    match worst {
        None => ("—".to_string(), "—".to_string()),
        Some(c) => (
            format!(
                "{}: {:.2e} / {:.2e} {} ({}) = {:.2} %",
                c.name,
                c.error,
                c.scale,
                c.unit,
                c.scale_from.words(),
                100.0 * c.relative
            ),
            format!(
                "{:.2e} {} ({} %)",
                c.tolerance,
                c.unit,
                analytic::Num(100.0 * a.relative_tolerance)
            ),
        ),
    }
}

/// The agreement verdict's cell: the verdict and the components its findings name.
pub fn agreement_cell(r: &RunReport) -> String {
    r.agreement
        .as_ref()
        .map_or("not measured".to_string(), |a| a.cell())
}

fn row(r: &RunReport) -> Vec<String> {
    let (worst, tolerance) = worst_component(&r.accuracy);
    vec![
        r.system.to_string(),
        r.exercise.to_string(),
        r.scenario.flavour.to_string(),
        agreement_cell(r),
        verdict_word(r),
        worst,
        tolerance,
        r.band_verdict.word().to_string(),
        sci(r.metrics.engine.energy_drift.map(|d| d.max)),
        sci(r.metrics.engine.constraint_residual_max),
        format!("{:.2}", r.timings.engine_us_per_step),
    ]
}

/// The human tables: one row per system × flavour, then derivations, linearity and studies.
pub fn human_table(report: &Report) -> String {
    let mut out = table(&HEADER, &report.runs.iter().map(row).collect::<Vec<_>>());
    if !report.derivations.is_empty() {
        out.push_str("\nderivations (each variant of f against the default, sampled states)\n");
        out.push_str(&table(&DERIVATION_HEADER, &derivation_rows(report)));
    }
    out.push_str("\nlinearity (superposition test of f)\n");
    out.push_str(&table(&LINEARITY_HEADER, &linearity_rows(report)));
    out.push_str(&science_tables(report, Style::Text));
    for study in &report.studies {
        out.push_str(&format!("\n{} — {}\n", study.system, study.title));
        let header: Vec<&str> = study.columns.iter().map(String::as_str).collect();
        let rows: Vec<Vec<String>> = study
            .rows
            .iter()
            .map(|r| r.iter().map(ToString::to_string).collect())
            .collect();
        out.push_str(&table(&header, &rows));
        for f in &study.findings {
            out.push_str(&format!("  {f}\n"));
        }
    }
    out
}

const DERIVATION_HEADER: [&str; 6] = [
    "system",
    "variant",
    "vs",
    "agrees",
    "component",
    "worst rel. diff",
];

fn derivation_rows(report: &Report) -> Vec<Vec<String>> {
    report
        .derivations
        .iter()
        .map(|d| {
            let worst = d.disagreements.first();
            vec![
                d.system.to_string(),
                d.variant.to_string(),
                d.default.to_string(),
                if d.agrees { "yes" } else { "NO" }.to_string(),
                worst.map_or("—".to_string(), |w| {
                    d.disagreements
                        .iter()
                        .map(|x| x.component)
                        .collect::<Vec<_>>()
                        .join(", ")
                        + &format!(" (worst at x = {:?})", round(&w.worst_state))
                }),
                sci(worst.map(|w| w.worst_relative)),
            ]
        })
        .collect()
}

const LINEARITY_HEADER: [&str; 4] = ["system", "linear (harness)", "book says", "worst residual"];

fn linearity_rows(report: &Report) -> Vec<Vec<String>> {
    let word = |b: bool| if b { "yes" } else { "no" }.to_string();
    report
        .linearity
        .iter()
        .map(|l| {
            vec![
                l.system.to_string(),
                if l.samples == 0 {
                    "untested (no sampled pair in the domain)".to_string()
                } else {
                    word(l.linear)
                },
                l.book_says.map_or("—".to_string(), word),
                sci(Some(l.worst_residual)),
            ]
        })
        .collect()
}

/// How a section of the report is drawn.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Style {
    Text,
    Markdown,
}

impl Style {
    fn heading(self, title: &str) -> String {
        match self {
            Style::Text => format!("\n{title}\n"),
            Style::Markdown => {
                let mut chars = title.chars();
                let first = chars.next().map(|c| c.to_uppercase().to_string());
                format!("\n## {}{}\n\n", first.unwrap_or_default(), chars.as_str())
            }
        }
    }

    fn table(self, header: &[&str], rows: &[Vec<String>]) -> String {
        match self {
            Style::Text => table(header, rows),
            Style::Markdown => md_table(header, rows),
        }
    }
}

/// The comparator-science sections of the report: trust horizons, convergence, one-step
/// errors, speed–accuracy (and, as text, the audit flags; `summary.md` lists them with fixes).
fn science_tables(report: &Report, style: Style) -> String {
    let draw = |header: &[&str], rows: &[Vec<String>]| style.table(header, rows);
    let mut out = style.heading("trust horizon (perturbation growth along each run)");
    let rows: Vec<Vec<String>> = report
        .runs
        .iter()
        .map(|r| {
            let t = &r.metrics.trust;
            vec![
                r.system.to_string(),
                r.scenario.flavour.to_string(),
                t.lambda.map_or("—".to_string(), |l| format!("{l:.3}")),
                match (t.horizon, t.limits_run) {
                    (Some(h), true) => format!("{h:.3} s (limits the run)"),
                    (Some(h), false) => format!("{h:.3e} s"),
                    (None, _) => "unlimited".to_string(),
                },
                format!("{:.3e}", t.amplification),
                match t.engine_growth.kind {
                    Growth::NoAmplification => "no amplification".to_string(),
                    kind => kind.words().to_string(),
                },
            ]
        })
        .collect();
    out.push_str(&draw(
        &[
            "system",
            "flavour",
            "λ (1/s)",
            "trust horizon",
            "growth e^G(T)",
            "divergence",
        ],
        &rows,
    ));
    out.push_str(&style.heading(
        "convergence (modest sweep: error at T/8, dt × 2 … 1/8, order over the asymptotic range)",
    ));
    let rows: Vec<Vec<String>> = report
        .sweeps
        .iter()
        .flat_map(|s| {
            s.convergence.iter().map(move |c| {
                vec![
                    s.system.to_string(),
                    c.side.clone(),
                    c.expected_order.map_or("—".to_string(), |p| p.to_string()),
                    c.fit.map_or("—".to_string(), |f| format!("{:.2}", f.slope)),
                    c.fit.map_or("—".to_string(), |f| format!("{:.4}", f.r2)),
                    match (c.flattens_below, c.floor_error, c.floor_cause) {
                        (Some(h), Some(_), Some(FloorCause::Reference)) => {
                            format!("below h = {h:.2e}: under the reference floor")
                        }
                        (Some(h), Some(e), _) => format!("below h = {h:.2e} at {e:.1e}"),
                        (None, Some(e), _) => format!("flat at {e:.1e}"),
                        _ => "—".to_string(),
                    },
                ]
            })
        })
        .collect();
    out.push_str(&draw(
        &["system", "side", "formal", "order", "r²", "floor"],
        &rows,
    ));
    out.push_str(&style.heading(
        "one-step error (sampled states; one engine step vs one reference step at the scenario's dt)",
    ));
    let rows: Vec<Vec<String>> = report
        .local_errors
        .iter()
        .flat_map(|l| {
            l.flavours.iter().map(move |f| {
                let s = &f.steps[0];
                vec![
                    l.system.to_string(),
                    f.flavour.to_string(),
                    sci(Some(s.step.median)),
                    sci(Some(s.step.p95)),
                    sci(Some(s.step.max)),
                    format!("{:?}", round(&s.step.worst_state)),
                    f.step_order
                        .map_or("—".to_string(), |o| format!("{:.2}", o.slope)),
                    f.field_order
                        .map_or("—".to_string(), |o| format!("{:.2}", o.slope)),
                ]
            })
        })
        .collect();
    out.push_str(&draw(
        &[
            "system",
            "flavour",
            "median",
            "p95",
            "max",
            "worst state",
            "step order",
            "field order",
        ],
        &rows,
    ));
    out.push_str(&style.heading(
        "speed–accuracy (modest grid, over T/8; work = solver passes per simulated second)",
    ));
    let rows: Vec<Vec<String>> = report
        .fronts
        .iter()
        .map(|f| {
            let cheapest = f.points.iter().find(|p| p.verdict == Verdict::Pass);
            vec![
                f.system.to_string(),
                f.points.len().to_string(),
                f.points.iter().filter(|p| p.pareto).count().to_string(),
                cheapest.map_or("none passes".to_string(), |p| {
                    format!(
                        "{} dt = {:.3e}, {} substeps, stab {} (work {:.0}, error {})",
                        p.flavour,
                        p.dt,
                        p.substeps,
                        p.stabilization_iterations,
                        p.work,
                        sci(p.error)
                    )
                }),
            ]
        })
        .collect();
    out.push_str(&draw(
        &["system", "settings", "on the front", "cheapest passing"],
        &rows,
    ));
    let flags: Vec<Vec<String>> = report
        .runs
        .iter()
        .flat_map(|r| {
            r.audit.iter().map(move |f| {
                vec![
                    r.system.to_string(),
                    r.scenario.flavour.to_string(),
                    f.code.to_string(),
                    f.saw.clone(),
                ]
            })
        })
        .collect();
    if !flags.is_empty() && style == Style::Text {
        out.push_str("\nengine audit (fixes in report.json and summary.md)\n");
        out.push_str(&draw(&["system", "flavour", "flag", "saw"], &flags));
    }
    out
}

/// `summary.md`: what was run and the table, in Markdown.
pub fn summary_markdown(report: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# xval report\n");
    let _ = writeln!(
        s,
        "{} — {} runs{}. Accuracy: per state component, the engine's error against the \
         converged reference (DOP853), max over the trust horizon, divided by the component's \
         scale (declared, or the reference's range over the run), against a tolerance of that \
         fraction of the scale; the worst component is shown with its unit. `band` is the \
         regression band of the overall state error (`tolerances.state`, SI). Agreement: do the \
         model and the second formulation describe the same physics — the engine's one-step \
         field (x₁ − x₀)/dt − f(x₀, u) and its trajectory error must fall with dt, and a floor \
         counts only when a named fact explains it; `disagree` names the components. Energy \
         drift is max |E(t) − E(0)| / energy scale.\n",
        report.generator,
        report.runs.len(),
        if report.quick {
            ", quick (horizons / 10)"
        } else {
            ""
        }
    );
    s.push_str(&md_table(
        &HEADER,
        &report.runs.iter().map(row).collect::<Vec<_>>(),
    ));
    if !report.derivations.is_empty() {
        let _ = writeln!(
            s,
            "\n## Derivations\n\nEach variant of `f` against the default at {CHECK_SAMPLES} sampled states; relative differences above {:e} count.\n",
            checks::AGREE
        );
        s.push_str(&md_table(&DERIVATION_HEADER, &derivation_rows(report)));
    }
    let _ = writeln!(
        s,
        "\n## Linearity\n\nSuperposition test of `f` at {CHECK_SAMPLES} sampled pairs of states and inputs.\n"
    );
    s.push_str(&md_table(&LINEARITY_HEADER, &linearity_rows(report)));
    s.push_str(&science_tables(report, Style::Markdown));
    for study in &report.studies {
        let _ = writeln!(s, "\n## {}: {}\n", study.system, study.title);
        let header: Vec<&str> = study.columns.iter().map(String::as_str).collect();
        let rows: Vec<Vec<String>> = study
            .rows
            .iter()
            .map(|r| r.iter().map(ToString::to_string).collect())
            .collect();
        s.push_str(&md_table(&header, &rows));
        for f in &study.findings {
            let _ = writeln!(s, "\n- {f}");
        }
    }
    let flagged: Vec<_> = report.runs.iter().filter(|r| !r.audit.is_empty()).collect();
    if !flagged.is_empty() {
        let _ = writeln!(s, "\n## Engine audit\n");
        for r in flagged {
            for f in &r.audit {
                let _ = writeln!(
                    s,
                    "- {} ({}): **{}** — {}; fix: {}",
                    r.system, r.scenario.flavour, f.code, f.saw, f.fix
                );
            }
        }
    }
    let failed: Vec<_> = report
        .runs
        .iter()
        .filter(|r| !r.failures.is_empty())
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "\n## Accuracy failures\n");
        for r in failed {
            let _ = writeln!(
                s,
                "- {} ({}): {}",
                r.system,
                r.scenario.flavour,
                r.failures.join("; ")
            );
        }
    }
    s
}

/// Wall-clock figures of a report, kept apart from `report.json` so that file is the same
/// bytes from run to run.
#[derive(Debug, Serialize)]
struct TimingsFile<'a> {
    schema_version: u32,
    runs: Vec<RunTimings<'a>>,
    build: &'a BuildTimings,
    /// Work per section and the longest piece (see [`Budget`]).
    budget: Budget,
}

#[derive(Debug, Serialize)]
struct RunTimings<'a> {
    system: &'a str,
    flavour: &'a str,
    timings: Timings,
}

/// Removes every `timings` field, at any depth: wall-clock figures are the only fields that
/// differ from run to run, and all of them live under that name.
pub fn strip_timings(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("timings");
            map.values_mut().for_each(strip_timings);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_timings),
        _ => {}
    }
}

/// The content of `report.json`: the report without wall-clock timings (in `timings.json`)
/// and trajectories (in the plots and the CSV files), so it is the same bytes from run to run.
pub fn json(report: &Report) -> serde_json::Value {
    let mut value = serde_json::to_value(report).expect("a report serialises");
    strip_timings(&mut value);
    if let Some(runs) = value.get_mut("runs").and_then(|r| r.as_array_mut()) {
        for run in runs {
            if let Some(obj) = run.as_object_mut() {
                obj.remove("trajectory");
            }
        }
    }
    value
}

/// Writes `index.html`, `report.json`, `timings.json`, `summary.md` (and with `csv` the
/// trajectories; without `timings` no `timings.json`) into `dir`, created if needed. Once they are complete, the files an older
/// report wrote there and this one did not are removed — only those, as listed in the
/// directory's manifest ([`files::MANIFEST`]; without one, the names a report writes) — and
/// the manifest is replaced.
pub fn write(
    report: &Report,
    dir: &Path,
    csv: bool,
    timings: bool,
) -> Result<Vec<PathBuf>, WriteError> {
    fs::create_dir_all(dir).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        source,
    })?;
    let rendering_started = Instant::now();
    let value = json(report);
    let html = crate::html::render(report);
    let summary = summary_markdown(report);
    let report_json = pretty(&value);
    let rendering = rendering_started.elapsed().as_secs_f64();
    let timings_file = TimingsFile {
        schema_version: SCHEMA_VERSION,
        runs: report
            .runs
            .iter()
            .map(|r| RunTimings {
                system: r.system,
                flavour: r.scenario.flavour,
                timings: r.timings,
            })
            .collect(),
        build: &report.timings,
        budget: Budget::of(&report.timings, rendering),
    };
    let mut files = vec![
        ("index.html".to_string(), html),
        ("report.json".to_string(), report_json),
        ("summary.md".to_string(), summary),
    ];
    if timings {
        files.insert(2, ("timings.json".to_string(), pretty(&timings_file)));
    }
    if csv {
        fs::create_dir_all(dir.join("csv")).map_err(|source| WriteError {
            path: dir.join("csv"),
            source,
        })?;
        for r in &report.runs {
            if let Some(tr) = &r.trajectory {
                files.push((
                    csv_name(r.system, r.scenario.flavour),
                    trajectory_csv(&r.scenario.states, tr),
                ));
            }
        }
    }
    let old = files::read_manifest(dir).unwrap_or_else(names_a_report_writes);
    let mut written = Vec::new();
    let mut names = Vec::new();
    for (name, content) in files {
        let path = dir.join(&name);
        write_atomically(&path, &content)?;
        written.push(path);
        names.push(name);
    }
    files::replace_manifest(dir, &old, &names)?;
    Ok(written)
}

/// The name of a run's trajectory file in a report directory.
fn csv_name(system: &str, flavour: &str) -> String {
    format!("csv/{system}-{flavour}.csv")
}

/// What a report of an xval without manifests may have written: its four files and a CSV per
/// system and flavour.
fn names_a_report_writes() -> std::collections::BTreeSet<String> {
    let mut names: std::collections::BTreeSet<String> =
        ["index.html", "report.json", "timings.json", "summary.md"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    for s in SYSTEMS {
        for f in s.flavours {
            names.insert(csv_name(s.model.info.id, f.name));
        }
    }
    names
}

/// Trajectories as CSV: `t`, then `reference_<state>`, `engine_<state>`, `same_class_<state>`
/// per state, `engine_error`, and the energies when the model has one.
pub fn trajectory_csv(states: &[&str], tr: &crate::run::Trajectory) -> String {
    let mut header = vec!["t".to_string()];
    for side in ["reference", "engine", "same_class"] {
        header.extend(states.iter().map(|s| format!("{side}_{s}")));
    }
    header.push("engine_error".to_string());
    let energy = !tr.engine_energy.is_empty();
    if energy {
        header.extend(["engine_energy".to_string(), "reference_energy".to_string()]);
    }
    let mut out = header.join(",");
    out.push('\n');
    for k in 0..tr.t.len() {
        let mut row = vec![tr.t[k]];
        for side in [&tr.reference, &tr.engine, &tr.same_class] {
            row.extend(side.iter().map(|c| c[k]));
        }
        row.push(tr.engine_error[k]);
        if energy {
            row.extend([tr.engine_energy[k], tr.reference_energy[k]]);
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn pretty<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("report values serialise");
    s.push('\n');
    s
}
