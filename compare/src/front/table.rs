//! A front's text: one row per setting, the front, the work–time rank correlation.

use crate::text::{sci, table};
use crate::verdict::Verdict;

use super::points::{FrontPoint, FrontReport};

impl FrontPoint {
    /// The table cells of a point: setting, work, error, drift, verdict.
    pub(super) fn cells(&self) -> Vec<String> {
        vec![
            self.flavour.to_string(),
            format!("{:.3e}", self.dt),
            self.substeps.to_string(),
            self.stabilization_iterations.to_string(),
            self.pgs_iterations.to_string(),
            format!("{:.0}", self.work),
            match (self.error, self.diverged_at) {
                (Some(e), _) => sci(Some(e)),
                (None, Some(t)) => format!("diverged at {t:.3} s"),
                (None, None) => "—".to_string(),
            },
            sci(self.energy_drift),
            verdict_word(self.verdict).to_string(),
        ]
    }
}

pub(super) const POINT_HEADER: [&str; 9] = [
    "flavour",
    "dt",
    "substeps",
    "stab",
    "pgs",
    "work",
    "error",
    "energy drift",
    "verdict",
];

pub(super) fn verdict_word(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "pass",
        Verdict::Fail => "fail",
        Verdict::Diverged => "diverged",
    }
}

impl FrontReport {
    /// The Pareto front, then every point.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): speed–accuracy over {} settings, horizon {} s, state tolerance \
             {:e}\nwork = solver passes per simulated second, (1/dt)·substeps·(pgs + 1 + stab); \
             error = engine state error within the trust horizon\n\nPareto front\n",
            self.system,
            self.exercise,
            self.points.len(),
            self.horizon,
            self.tolerance_state
        );
        let front: Vec<Vec<String>> = self
            .points
            .iter()
            .filter(|p| p.pareto)
            .map(FrontPoint::cells)
            .collect();
        out.push_str(&table(&POINT_HEADER, &front));
        out.push_str("\nevery setting, cheapest first\n");
        let mut header = POINT_HEADER.to_vec();
        header.push("µs per simulated s");
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .zip(&self.timings.engine_us_per_simulated_second)
            .map(|(p, us)| {
                let mut row = p.cells();
                row.push(format!("{us:.0}"));
                row
            })
            .collect();
        out.push_str(&table(&header, &rows));
        if let Some(rho) = self.timings.work_rank_correlation {
            out.push_str(&format!(
                "rank correlation of work with measured cost: {rho:.3}\n"
            ));
        }
        if let Some(k) = self.timings.cheapest_passing_measured {
            let p = &self.points[k];
            out.push_str(&format!(
                "cheapest passing setting in measured time on this machine: {} dt = {:.3e}, {} substeps, stab {}, pgs {}\n",
                p.flavour, p.dt, p.substeps, p.stabilization_iterations, p.pgs_iterations
            ));
        }
        out
    }
}
