//! A scenario: system, parameters, initial state, input signal, horizon, engine settings and
//! tolerances — everything a run needs, nothing it has to guess.

use analytic::{Signal, Tolerance};
use rapier_scenes::{EngineSettings, Flavour};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;

/// The longest horizon a scenario may ask for, in ticks: 10⁸ ticks of the pendulum take ten
/// minutes (10⁶ took 5.9 s: `time xval run pendulum --t-end 16666.666666666668`), so beyond
/// it a run takes hours.
pub const MAX_TICKS: u64 = 100_000_000;

/// The most solver passes a run may ask of the engine: `ticks · substeps · (1 + PGS +
/// stabilisation iterations)`, as [`crate::front::cost::work`] counts them — [`MAX_TICKS`] at
/// Rapier's defaults (4 substeps, 1 PGS and 1 stabilisation iteration: 12 passes a tick).
pub const MAX_PASSES: f64 = MAX_TICKS as f64 * 12.0;

/// Any state component beyond this magnitude is a blow-up even if still finite — for a
/// continuous model; a discrete map's states may grow without bound by design (Fibonacci
/// numbers pass 1e12 at k = 60), and its domain says where it stops.
///
/// One bound serves every continuous system because every state of the chapter is an SI
/// quantity of a machine on a desk or a road: the largest magnitude a registered default
/// scenario reaches is the pneumatic cylinder's pressure, 1.0e5 Pa, then 715 (the high-gain
/// cart-pole's sampled loop), 196 rad/s (the DC motors), every other state below 51
/// (`tests/it/blow_ups.rs` measures them and asserts the bound is ≥ 1e6 × each). An angle of
/// 1e12 rad is still resolved to 1e-4 rad by an f64, so a trajectory is stopped before its
/// arithmetic stops meaning anything, and an exponential instability reaches the bound within
/// a few dozen steps of where it would overflow to ∞.
pub const BLOW_UP: f64 = 1e12;

/// Pass/fail thresholds of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// The accuracy the user asks for: the largest allowed error of each state component,
    /// as a fraction of that component's scale, inside the trust horizon (see
    /// [`crate::accuracy`]; default [`crate::accuracy::DEFAULT_TOLERANCE`], 1 %). It decides the
    /// run's verdict.
    #[serde(default = "default_accuracy")]
    pub accuracy: f64,
    /// The regression band of the state error (the `band_verdict`): largest allowed
    /// engine-vs-reference state error, max over time and components, in SI. It also sets the
    /// trust horizon (the time the reference is known to this error).
    pub state: f64,
    /// Largest allowed engine energy drift `|E(t) − E(0)| / energy_scale`, when the model has
    /// an energy and the input does no work.
    #[serde(default)]
    pub energy: Option<f64>,
}

/// Everything a run needs. Built from a system's defaults and then overridden from the
/// command line or a scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    pub system: String,
    /// Model variant (`None`: the model's default).
    pub variant: Option<String>,
    /// Second formulation flavour (`None`: the system's first).
    pub flavour: Option<String>,
    /// Parameter overrides, book symbols in ASCII.
    pub params: Vec<(String, f64)>,
    /// Parameters applied to the model only, on top of `params` (`--model-param`,
    /// `[model_params]`): "what if my model's rod is 1 % longer than my scene's?".
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub model_params: Vec<(String, f64)>,
    /// Parameters applied to the second formulation only, on top of `params`
    /// (`--scene-param`, `[scene_params]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scene_params: Vec<(String, f64)>,
    pub initial_state: Vec<f64>,
    /// One signal per input.
    pub input: Vec<Signal>,
    /// Simulated time, s.
    pub horizon: f64,
    pub engine: EngineSettings,
    pub tolerances: Tolerances,
    pub reference: Tolerance,
}

impl Scenario {
    /// The same scenario with another flavour and engine settings (a point of a sweep or a
    /// front).
    pub fn with_engine(&self, flavour: &Flavour, engine: EngineSettings) -> Scenario {
        Scenario {
            flavour: Some(flavour.name.to_string()),
            engine,
            ..self.clone()
        }
    }
}

fn default_accuracy() -> f64 {
    crate::accuracy::DEFAULT_TOLERANCE
}

pub(crate) fn check_tolerance(field: &'static str, value: f64) -> Result<(), ScenarioError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::field(
            field,
            value,
            "must be a finite number > 0",
        ))
    }
}
