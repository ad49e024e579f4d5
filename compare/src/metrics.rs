//! Metrics computed while a run streams: nothing is stored per tick but the plotted samples.

use analytic::Var;
use serde::Serialize;

use crate::trust::TrustHorizon;

/// Error of one side against the reference, per state component and overall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ErrorMetrics {
    pub components: Vec<ComponentError>,
    /// Over time of `max_i |e_i(t)|` (SI units of each component, unweighted).
    pub max: f64,
    /// Time at which `max` was reached, s.
    pub t_max: f64,
    /// `sqrt(mean_t mean_i e_i(t)²)`.
    pub rms: f64,
    /// `max_i |e_i(T)|` at the horizon (or at the last tick before a divergence).
    #[serde(rename = "final")]
    pub last: f64,
}

/// Error of one state component.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentError {
    pub name: &'static str,
    pub unit: &'static str,
    pub max: f64,
    pub rms: f64,
    #[serde(rename = "final")]
    pub last: f64,
}

/// Streams `|x_side − x_ref|` tick by tick.
#[derive(Debug, Clone)]
pub struct ErrorAccumulator {
    ticks: u64,
    max: Vec<f64>,
    sum_sq: Vec<f64>,
    last: Vec<f64>,
    overall_max: f64,
    t_max: f64,
    overall_sum_sq: f64,
}

impl ErrorAccumulator {
    pub fn new(n: usize) -> Self {
        ErrorAccumulator {
            ticks: 0,
            max: vec![0.0; n],
            sum_sq: vec![0.0; n],
            last: vec![0.0; n],
            overall_max: 0.0,
            t_max: 0.0,
            overall_sum_sq: 0.0,
        }
    }

    /// Adds the error at time `t`; returns `max_i |e_i|`.
    pub fn observe(&mut self, t: f64, side: &[f64], reference: &[f64]) -> f64 {
        let mut worst = 0.0f64;
        let mut sum = 0.0;
        for i in 0..side.len() {
            let e = (side[i] - reference[i]).abs();
            self.max[i] = self.max[i].max(e);
            self.sum_sq[i] += e * e;
            self.last[i] = e;
            worst = worst.max(e);
            sum += e * e;
        }
        self.overall_sum_sq += sum / side.len().max(1) as f64;
        if worst > self.overall_max {
            self.overall_max = worst;
            self.t_max = t;
        }
        self.ticks += 1;
        worst
    }

    /// The metrics so far, with the component names of `states`.
    pub fn finish(&self, states: &'static [Var]) -> ErrorMetrics {
        let n = self.ticks.max(1) as f64;
        ErrorMetrics {
            components: states
                .iter()
                .enumerate()
                .map(|(i, var)| ComponentError {
                    name: var.name,
                    unit: var.unit,
                    max: self.max[i],
                    rms: (self.sum_sq[i] / n).sqrt(),
                    last: self.last[i],
                })
                .collect(),
            max: self.overall_max,
            t_max: self.t_max,
            rms: (self.overall_sum_sq / n).sqrt(),
            last: self.last.iter().fold(0.0, |a, &e| a.max(e)),
        }
    }
}

/// Drift of an invariant relative to a scale: `|I(t) − I(0)| / scale`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Drift {
    pub max: f64,
    #[serde(rename = "final")]
    pub last: f64,
    /// Signed `(I(T) − I(0)) / scale`: gaining (> 0) or losing (< 0).
    pub signed_final: f64,
    /// How monotone the drift is: the fraction of ticks at which `|I − I(0)|` reached a new
    /// maximum. Near 1: a steady drift; near 0: bounded oscillation.
    pub monotonicity: f64,
    /// `max` over the first half of the run: a steady drift keeps growing after it (about
    /// doubles), a bounded oscillation has reached its size by then.
    pub first_half_max: f64,
}

/// Streams the drift of an invariant.
#[derive(Debug, Clone)]
pub struct DriftAccumulator {
    initial: f64,
    scale: f64,
    max: f64,
    last_signed: f64,
    new_maxima: u64,
    ticks: u64,
    half_max: Option<f64>,
}

impl DriftAccumulator {
    pub fn new(initial: f64, scale: f64) -> Self {
        DriftAccumulator {
            initial,
            scale,
            max: 0.0,
            last_signed: 0.0,
            new_maxima: 0,
            ticks: 0,
            half_max: None,
        }
    }

    /// Marks the middle of the run (for [`Drift::first_half_max`]).
    pub fn halfway(&mut self) {
        self.half_max = Some(self.max);
    }

    /// Adds the invariant's value at one tick.
    pub fn observe(&mut self, value: f64) {
        let signed = (value - self.initial) / self.scale;
        if signed.abs() > self.max {
            self.max = signed.abs();
            self.new_maxima += 1;
        }
        self.last_signed = signed;
        self.ticks += 1;
    }

    pub fn finish(&self) -> Drift {
        Drift {
            max: self.max,
            last: self.last_signed.abs(),
            signed_final: self.last_signed,
            monotonicity: self.new_maxima as f64 / self.ticks.max(1) as f64,
            first_half_max: self.half_max.unwrap_or(self.max),
        }
    }
}

/// A running maximum.
#[derive(Debug, Clone, Copy, Default)]
pub struct MaxAccumulator(Option<f64>);

impl MaxAccumulator {
    pub fn observe(&mut self, value: Option<f64>) {
        if let Some(v) = value {
            self.0 = Some(self.0.map_or(v, |m| m.max(v)));
        }
    }

    pub fn get(self) -> Option<f64> {
        self.0
    }
}

/// Metrics of one side of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SideMetrics {
    /// What this side is (`rapier impulse`, `semi-implicit-euler h = dt/4`).
    pub label: String,
    /// Error against the reference.
    pub error: ErrorMetrics,
    /// Drift of the model's energy along this side's trajectory, relative to the model's
    /// energy scale; `None` when the model has no energy or the input does work.
    pub energy_drift: Option<Drift>,
    /// Largest constraint residual, in [`SideMetrics::residual_unit`].
    pub constraint_residual_max: Option<f64>,
    pub residual_unit: &'static str,
}

/// Everything measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub engine: SideMetrics,
    pub same_class: SideMetrics,
    /// `max_t max_i |x_engine − x_same_class|`: what the engine does differently from plain
    /// semi-implicit Euler at its substep.
    pub engine_vs_same_class: f64,
    /// The reference's own energy drift (how converged it is, for conservative systems).
    pub reference_energy_drift: Option<Drift>,
    /// The model's energy scale, J (or the unit of its energy).
    pub energy_scale: Option<f64>,
    /// How fast perturbations of the model grow along this trajectory, the window within which
    /// the state error is judged, and what the engine's divergence is (see [`crate::trust`]).
    pub trust: TrustHorizon,
}

#[cfg(test)]
mod tests {
    use super::*;

    const STATES: &[Var] = &[Var::new("a", "a", "m"), Var::new("b", "b", "m/s")];

    #[test]
    fn error_metrics_by_hand() {
        let mut acc = ErrorAccumulator::new(2);
        acc.observe(0.1, &[1.0, 0.0], &[0.0, 0.0]);
        acc.observe(0.2, &[0.0, -3.0], &[0.0, 1.0]);
        let m = acc.finish(STATES);
        assert_eq!(m.max, 4.0);
        assert_eq!(m.t_max, 0.2);
        assert_eq!(m.last, 4.0);
        assert_eq!(m.components[0].max, 1.0);
        assert_eq!(m.components[0].last, 0.0);
        // mean over ticks of mean over components: ((1 + 0)/2 + (0 + 16)/2)/2 = 4.25
        assert!((m.rms - 4.25f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn drift_monotonicity_separates_steady_from_bounded() {
        let mut steady = DriftAccumulator::new(1.0, 1.0);
        let mut bounded = DriftAccumulator::new(1.0, 1.0);
        for k in 0..1000 {
            steady.observe(1.0 + k as f64 * 1e-3);
            bounded.observe(1.0 + 1e-3 * (k as f64 * 0.1).sin());
        }
        assert!(steady.finish().monotonicity > 0.99);
        assert!(bounded.finish().monotonicity < 0.05);
        assert!((steady.finish().signed_final - 0.999).abs() < 1e-12);
    }
}
