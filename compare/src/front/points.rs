//! What a front gives: one point per setting, the Pareto front over work and error, and the
//! report.

use rapier_scenes::{EngineSettings, Flavour, Joints};
use serde::{Deserialize, Serialize};

use crate::verdict::Verdict;

use super::cost::work;

/// One setting and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    pub flavour: &'static str,
    pub joints: Option<Joints>,
    pub dt: f64,
    pub substeps: usize,
    pub stabilization_iterations: usize,
    pub pgs_iterations: usize,
    /// Solver passes per simulated second.
    pub work: f64,
    pub verdict: Verdict,
    /// The engine's state error the verdict judged (within the trust horizon); `None` when
    /// the run diverged.
    pub error: Option<f64>,
    pub energy_drift: Option<f64>,
    pub diverged_at: Option<f64>,
    /// On the Pareto front of (work, error).
    pub pareto: bool,
}

impl FrontPoint {
    pub(super) fn of(flavour: &'static Flavour, s: EngineSettings, outcome: &FrontOutcome) -> Self {
        FrontPoint {
            flavour: flavour.name,
            joints: flavour.joints,
            dt: s.dt,
            substeps: s.substeps,
            stabilization_iterations: s.stabilization_iterations,
            pgs_iterations: s.pgs_iterations,
            work: work(&s),
            verdict: outcome.verdict,
            error: outcome.error,
            energy_drift: outcome.energy_drift,
            diverged_at: outcome.diverged_at,
            pareto: false,
        }
    }

    pub(super) fn settings(&self) -> EngineSettings {
        EngineSettings {
            dt: self.dt,
            substeps: self.substeps,
            stabilization_iterations: self.stabilization_iterations,
            pgs_iterations: self.pgs_iterations,
            ..Default::default()
        }
    }
}

/// Marks the points no other point beats in both work and error.
pub(super) fn mark_pareto(points: &mut [FrontPoint]) {
    let dominated = |p: &FrontPoint, all: &[FrontPoint]| {
        let Some(e) = p.error else { return true };
        all.iter().any(|q| {
            q.error
                .is_some_and(|qe| q.work <= p.work && qe <= e && (q.work < p.work || qe < e))
        })
    };
    let flags: Vec<bool> = points.iter().map(|p| !dominated(p, points)).collect();
    for (p, on) in points.iter_mut().zip(flags) {
        p.pareto = on;
    }
}

/// A speed–accuracy front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub horizon: f64,
    pub tolerance_state: f64,
    pub tolerance_energy: Option<f64>,
    /// Every setting, cheapest first.
    pub points: Vec<FrontPoint>,
    pub timings: FrontTimings,
}

/// Wall-clock figures of a front: the measured cost of each point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontTimings {
    pub total: f64,
    /// Measured engine µs per simulated second, in the order of the points.
    pub engine_us_per_simulated_second: Vec<f64>,
    /// Spearman rank correlation between solver work and measured cost over the points.
    pub work_rank_correlation: Option<f64>,
    /// Index of the passing point with the smallest measured cost.
    pub cheapest_passing_measured: Option<usize>,
}

/// What one setting's run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontOutcome {
    pub verdict: Verdict,
    /// The engine's state error within the trust horizon; `None` when the run diverged.
    pub error: Option<f64>,
    pub energy_drift: Option<f64>,
    pub diverged_at: Option<f64>,
    pub timings: OutcomeTimings,
}

/// The measured cost of one setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutcomeTimings {
    pub engine_us_per_simulated_second: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(work: f64, error: Option<f64>) -> FrontPoint {
        FrontPoint {
            flavour: "f",
            joints: None,
            dt: 1.0 / work,
            substeps: 1,
            stabilization_iterations: 0,
            pgs_iterations: 1,
            work,
            verdict: Verdict::Pass,
            error,
            energy_drift: None,
            diverged_at: None,
            pareto: false,
        }
    }

    #[test]
    fn pareto_keeps_the_undominated() {
        let mut p = vec![
            point(1.0, Some(1e-2)),
            point(2.0, Some(1e-3)),
            point(2.0, Some(2e-3)), // same work, worse error
            point(3.0, Some(5e-3)), // more work, worse error than 2.0
            point(4.0, None),       // diverged
            point(5.0, Some(1e-4)),
        ];
        mark_pareto(&mut p);
        let on: Vec<bool> = p.iter().map(|p| p.pareto).collect();
        assert_eq!(on, [true, true, false, false, false, true]);
    }
}
