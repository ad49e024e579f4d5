//! The report's text tables: one row per system × flavour, the derivations, linearity and
//! comparator-science sections, drawn as plain text or Markdown.

use crate::run::RunReport;
use crate::sweep::FloorCause;
use crate::text::{md_table, round, sci, table};
use crate::trust::Growth;
use crate::verdict::Verdict;

use super::model::Report;

pub(super) const HEADER: [&str; 11] = [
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

pub(super) fn row(r: &RunReport) -> Vec<String> {
    let (worst, tolerance) = worst_component(&r.accuracy);
    vec![
        r.system.to_string(),
        r.exercise.to_string(),
        r.scenario.flavour.to_string(),
        agreement_cell(r),
        r.verdict_words(),
        worst,
        tolerance,
        r.band_verdict.to_string(),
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

pub(super) const DERIVATION_HEADER: [&str; 6] = [
    "system",
    "variant",
    "vs",
    "agrees",
    "component",
    "worst rel. diff",
];

pub(super) fn derivation_rows(report: &Report) -> Vec<Vec<String>> {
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

pub(super) const LINEARITY_HEADER: [&str; 4] =
    ["system", "linear (harness)", "book says", "worst residual"];

pub(super) fn linearity_rows(report: &Report) -> Vec<Vec<String>> {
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
pub(super) enum Style {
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
pub(super) fn science_tables(report: &Report, style: Style) -> String {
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
