//! The text of `xval run`: one report, read top to bottom as the run went.

use analytic::Num;

use super::{OrderedMap, RunReport, ScenarioEcho, Verdict};
use crate::accuracy::Accuracy;
use crate::metrics::Drift;
use crate::sweep::trust_line;
use crate::text::{input_words, sci, table};
use crate::trust::Growth;

/// `n` and the noun, plural unless `n` is 1 (`1 step`, `2 steps`).
pub(crate) fn count(n: u64, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

impl RunReport {
    /// The verdict in words, with where a divergence happened: `pass`, `fail`,
    /// `diverged (engine at t = 3.210 s)`.
    pub fn verdict_words(&self) -> String {
        match (self.verdict, &self.divergence) {
            (Verdict::Diverged, Some(d)) => format!("diverged ({} at {})", d.side, d.when()),
            (Verdict::Diverged, None) => "diverged (a non-finite metric)".to_string(),
            (v, _) => v.to_string(),
        }
    }

    /// The text `xval run` prints: the echo of the scenario, the error table, drifts, trust
    /// horizon, audit, timings, the agreement and the accuracy verdict.
    pub fn text(&self) -> String {
        let r = self;
        let s = &r.scenario;
        let mut out = format!(
            "{} (exercise {}), flavour {} — {}\n\
         dt = {} s, {} substeps, {} stabilisation iterations, horizon {} s ({})\n\
         initial state ({}) = {:?}; input {}\n{}\n",
            r.system,
            r.exercise,
            s.flavour,
            s.flavour_doc,
            Num(s.dt),
            s.substeps,
            s.stabilization_iterations,
            Num(s.horizon),
            count(s.ticks, "step"),
            s.states.join(", "),
            s.initial_state,
            input_words(&s.input),
            one_sided_words(s),
        );
        let m = &r.metrics;
        let mut rows: Vec<Vec<String>> = m
            .engine
            .error
            .components
            .iter()
            .zip(&m.same_class.error.components)
            .map(|(e, c)| {
                vec![
                    format!("{} [{}]", e.name, e.unit),
                    sci(Some(e.max)),
                    sci(Some(e.rms)),
                    sci(Some(e.last)),
                    sci(Some(c.max)),
                ]
            })
            .collect();
        rows.push(vec![
            "overall".to_string(),
            sci(Some(m.engine.error.max)),
            sci(Some(m.engine.error.rms)),
            sci(Some(m.engine.error.last)),
            sci(Some(m.same_class.error.max)),
        ]);
        out.push_str(&table(
            &[
                "error vs reference",
                "engine max",
                "engine rms",
                "engine final",
                "sie max",
            ],
            &rows,
        ));
        if let Some(d) = &r.divergence {
            // The metrics cover the ticks before the divergence only.
            let first_tick = d.t <= s.dt * (1.0 + 1e-9);
            out.push_str(&format!(
                "(over the ticks before the {} diverged at {}{})\n",
                d.side,
                d.when(),
                if first_tick {
                    ": only the initial state was compared, these errors say nothing"
                } else {
                    ""
                }
            ));
        }
        let drift = |d: Option<Drift>| {
            d.map_or("— (no energy, or the input does work)".to_string(), |d| {
                format!("max {:.3e}, final {:+.3e}", d.max, d.signed_final)
            })
        };
        out.push_str(&format!(
            "\nenergy drift / scale: engine {}; sie {}; reference {}\n",
            drift(m.engine.energy_drift),
            drift(m.same_class.energy_drift),
            drift(m.reference_energy_drift)
        ));
        if let Some(res) = m.engine.constraint_residual_max {
            out.push_str(&format!(
                "constraint residual ({}): max {:.3e}\n",
                m.engine.residual_unit, res
            ));
        }
        out.push_str(&format!(
            "engine vs sie: max {:.3e}\n",
            m.engine_vs_same_class
        ));
        out.push_str(&format!("{}\n", trust_line(&m.trust)));
        if m.trust.engine_growth.kind != Growth::NoAmplification {
            let g = &m.trust.engine_growth;
            out.push_str(&format!(
            "divergence: {} (slope {} against perturbation growth, seed {}; engine error ×{} the \
             same-class integrator's over the growth phase, ×{} at its worst in the judged window)\n",
            g.kind.words(),
            g.slope.map_or("—".to_string(), |b| format!("{b:.2}")),
            sci(g.seed),
            sci(g.over_same_class),
            sci((m.trust.judged_same_class_max > 0.0)
                .then(|| m.trust.judged_error_max / m.trust.judged_same_class_max)),
        ));
        }
        if let (Some(t), Some(h), true) = (m.trust.exceeded_at, m.trust.horizon, m.trust.limits_run)
            && t > h
        {
            out.push_str(&format!(
            "the error exceeded the tolerance at t = {t:.3} s, beyond the trust horizon: not judged\n"
        ));
        }
        for flag in &r.audit {
            out.push_str(&format!(
                "audit {}: {}; fix: {}\n",
                flag.code, flag.saw, flag.fix
            ));
        }
        let t = &r.timings;
        out.push_str(&format!(
        "timings: engine {:.4} s ({:.2} µs/step), reference {:.4} s, analytic {:.4} s{}, total {:.4} s\n",
        t.engine,
        t.engine_us_per_step,
        t.reference,
        t.analytic,
        t.agreement
            .map_or(String::new(), |a| format!(", agreement {a:.4} s")),
        t.total
    ));
        if let Some(a) = &r.agreement {
            out.push_str(&a.lines());
        }
        out.push_str(&accuracy_table(&r.accuracy));
        let band = match (r.band_verdict, r.band_failures.is_empty()) {
            (Verdict::Fail, false) => format!("fail: {}", r.band_failures.join("; ")),
            (v, _) => v.to_string(),
        };
        out.push_str(&format!(
            "band verdict (regression band, tolerances.state = {} SI): {band}\n",
            Num(s.tolerance_state)
        ));
        let a = &r.accuracy;
        let verdict = match (a.verdict, &a.reason) {
            (Verdict::Diverged, Some(reason)) => format!("diverged: {reason}"),
            (Verdict::Fail, _) => format!("fail: {}", a.failures.join("; ")),
            (v, _) => v.to_string(),
        };
        out.push_str(&format!("verdict (accuracy): {verdict}\n"));
        out
    }
}

/// The accuracy verdict's table: per component, the error over the judged window beside its
/// scale and tolerance, each with its unit.
fn accuracy_table(a: &Accuracy) -> String {
    let rows: Vec<Vec<String>> = a
        .components
        .iter()
        .map(|c| {
            vec![
                c.name.clone(),
                format!("{:.3e} {}", c.error, c.unit),
                format!("{:.3e} {} ({})", c.scale, c.unit, c.scale_from.words()),
                format!("{:.3e} {}", c.tolerance, c.unit),
                format!("{:.2e}", c.relative),
                if c.error <= c.tolerance { "ok" } else { "FAIL" }.to_string(),
            ]
        })
        .collect();
    format!(
        "\naccuracy over {}, tolerance {} × each component's scale:\n{}",
        a.window.words(),
        Num(a.relative_tolerance),
        table(
            &[
                "component",
                "error",
                "scale",
                "tolerance",
                "error/scale",
                ""
            ],
            &rows
        )
    )
}

/// `model only: g = 9.9; scene only: l = 1.01` lines of the echo (empty without one-sided
/// parameters).
fn one_sided_words(s: &ScenarioEcho) -> String {
    let words = |label: &str, m: &OrderedMap| {
        (!m.is_empty()).then(|| {
            format!(
                "{label}: {}\n",
                m.0.iter()
                    .map(|(k, v)| format!("{k} = {}", Num(*v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
    };
    [
        words("model-only parameters", &s.model_params),
        words("scene-only parameters", &s.scene_params),
    ]
    .into_iter()
    .flatten()
    .collect()
}
