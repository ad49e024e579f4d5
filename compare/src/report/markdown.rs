//! `summary.md`: what was run and the tables, in Markdown.

use std::fmt::Write as _;

use analytic::checks::{self};

use crate::text::md_table;

use super::model::{CHECK_SAMPLES, Report};
use super::tables::{
    DERIVATION_HEADER, HEADER, LINEARITY_HEADER, Style, derivation_rows, linearity_rows, row,
    science_tables,
};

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
