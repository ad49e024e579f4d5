//! A sweep's text: its table and the trust horizon in words.

use crate::text::{input_words, sci, table};
use crate::trust::TrustHorizon;

use super::results::{SideKind, SweepReport};

impl SweepReport {
    /// The human tables: the errors of every side at every step, then the fitted orders.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): error at the horizon T = {} s from ({}) = {:?}; input {}\n\
             errors are max_i |x_i(T) − x_ref,i(T)|; h = dt/substeps; reference floor {:.1e}\n{}{}\n",
            self.system,
            self.exercise,
            self.horizon,
            self.states.join(", "),
            self.initial_state,
            input_words(&self.input),
            self.reference_floor,
            self.trust.as_ref().map_or(String::new(), trust_line),
            self.horizon_requested.map_or(String::new(), |t| format!(
                "\nthe trust horizon is shorter than the scenario's {t} s: errors are measured at \
                 half of it, where the reference is known to √(δ0·tol)"
            )),
        );
        let mut columns: Vec<(f64, usize)> = Vec::new();
        for p in &self.points {
            if !columns.contains(&(p.dt, p.substeps)) {
                columns.push((p.dt, p.substeps));
            }
        }
        let mut header = vec!["side".to_string(), "kind".to_string()];
        header.extend(columns.iter().map(|(dt, n)| format!("{dt:.3e}/{n}")));
        let rows: Vec<Vec<String>> = self
            .convergence
            .iter()
            .map(|c| {
                let mut row = vec![c.side.clone(), kind_word(c.kind).to_string()];
                row.extend(columns.iter().map(|&(dt, n)| {
                    self.points
                        .iter()
                        .find(|p| {
                            p.side == c.side && p.kind == c.kind && p.dt == dt && p.substeps == n
                        })
                        .map_or("—".to_string(), |p| {
                            match (p.error_final, p.diverged_at) {
                                (Some(e), _) => sci(Some(e)),
                                (None, Some(t)) => format!("div@{t:.2}"),
                                (None, None) => "—".to_string(),
                            }
                        })
                }));
                row
            })
            .collect();
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        out.push_str("\nerror at T for dt/substeps\n");
        out.push_str(&table(&header_refs, &rows));
        out.push('\n');
        out.push_str(&table(
            &["side", "kind", "order", "r²", "expected", "finding"],
            &self
                .convergence
                .iter()
                .map(|c| {
                    vec![
                        c.side.clone(),
                        kind_word(c.kind).to_string(),
                        c.fit.map_or("—".to_string(), |f| format!("{:.2}", f.slope)),
                        c.fit.map_or("—".to_string(), |f| format!("{:.4}", f.r2)),
                        c.expected_order.map_or("—".to_string(), |p| p.to_string()),
                        c.finding.clone(),
                    ]
                })
                .collect::<Vec<_>>(),
        ));
        out
    }
}

pub(super) fn kind_word(kind: SideKind) -> &'static str {
    match kind {
        SideKind::Engine => "engine",
        SideKind::Harness => "harness",
    }
}

/// The trust horizon in one line.
pub fn trust_line(t: &TrustHorizon) -> String {
    match (t.lambda, t.horizon, &t.unavailable) {
        (_, _, Some(why)) => format!("trust horizon: unavailable ({why})"),
        (Some(l), Some(h), None) if t.limits_run => format!(
            "trust horizon: λ = {l:.3} 1/s, ln(tol/δ0)/λ = {h:.3} s (δ0 = {:.1e}): state error judged on [0, {h:.3}] s only",
            t.delta0
        ),
        (Some(l), Some(h), None) => format!(
            "trust horizon: λ = {l:.3} 1/s, ln(tol/δ0)/λ = {h:.3} s: beyond the run (perturbations grew ×{:.3})",
            t.amplification
        ),
        (Some(l), None, None) => {
            format!("trust horizon: unlimited (λ = {l:.3} 1/s: perturbations do not grow)")
        }
        (None, _, None) => "trust horizon: unavailable".to_string(),
    }
}
