//! What a sweep gives: its points, each side's convergence and the report.

use serde::{Deserialize, Serialize};

use crate::run::OrderedMap;
use crate::stats::LogLogFit;
use crate::trust::TrustHorizon;

/// Engine flavour or harness integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SideKind {
    Engine,
    Harness,
}

/// One side at one step size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Flavour name (engine) or method name (harness).
    pub side: String,
    pub kind: SideKind,
    pub dt: f64,
    pub substeps: usize,
    /// `dt / substeps`.
    pub h: f64,
    /// `max_i |x_i(T) − x_ref,i(T)|` at the horizon; `None` when the side diverged.
    pub error_final: Option<f64>,
    /// `max_i |x_i(T) − x_ref,i(T)| / s_i`: the error at the horizon in each component's scale
    /// ([`SweepReport::scales`]), what the order is fitted to; `None` when the side diverged.
    #[serde(default)]
    pub error_final_scaled: Option<f64>,
    /// Max over time of the same.
    pub error_max: Option<f64>,
    /// When the side diverged (non-finite, out of domain, blown up), s.
    pub diverged_at: Option<f64>,
}

/// Why a curve stops converging at small `h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FloorCause {
    /// The error reached the reference's own uncertainty at the horizon (or round-off).
    Reference,
    /// The side's error stops falling above the reference floor (constraint softness,
    /// stabilisation, solver tolerance).
    Side,
}

/// The convergence of one side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Convergence {
    pub side: String,
    pub kind: SideKind,
    /// The formal order where one is known (harness methods; the engine is semi-implicit Euler
    /// at its substep: 1).
    pub expected_order: Option<u32>,
    /// Fitted order over the asymptotic range and its r²; `None` without such a range.
    pub fit: Option<LogLogFit>,
    /// `[h_min, h_max]` of the asymptotic range.
    pub range: Option<[f64; 2]>,
    /// Below this `h` (the smallest of the asymptotic range) the curve flattens, or falls under
    /// the reference floor ([`Convergence::floor_cause`] says which).
    pub flattens_below: Option<f64>,
    /// The smallest error reached below it.
    pub floor_error: Option<f64>,
    pub floor_cause: Option<FloorCause>,
    /// Points above this `h` are pre-asymptotic (or diverged).
    pub pre_asymptotic_above: Option<f64>,
    /// The finding, in words, with its numbers.
    pub finding: String,
}

/// A convergence study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub variant: &'static str,
    pub params: OrderedMap,
    pub states: Vec<&'static str>,
    pub initial_state: Vec<f64>,
    pub input: Vec<String>,
    /// The horizon the errors are measured at: the scenario's, or half the trust horizon when
    /// that is shorter (see [`sweep`](super::plan::sweep)).
    pub horizon: f64,
    /// The scenario's horizon, when the trust horizon made the sweep measure earlier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon_requested: Option<f64>,
    pub stabilization_iterations: usize,
    pub pgs_iterations: usize,
    pub dts: Vec<f64>,
    pub substeps: Vec<usize>,
    /// Errors below this are not resolved by the reference at the horizon.
    pub reference_floor: f64,
    /// The same in each component's scale: the floor of the fit.
    pub reference_floor_scaled: f64,
    /// Each state component's scale `s_i` (its unit), from the reference at the scenario's dt
    /// over the measured horizon (see [`crate::accuracy`]).
    pub scales: Vec<f64>,
    /// The trust horizon of the scenario, from the run at the smallest `h` of the first
    /// flavour.
    pub trust: Option<TrustHorizon>,
    pub points: Vec<SweepPoint>,
    pub convergence: Vec<Convergence>,
    pub timings: SweepTimings,
}

/// Wall-clock seconds of a sweep, apart from the deterministic fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepTimings {
    pub total: f64,
    /// Seconds stepping each side at each point, in the order of [`SweepReport::points`].
    pub points: Vec<f64>,
}
