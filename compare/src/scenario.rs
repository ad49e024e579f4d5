//! A scenario: system, parameters, initial state, input signal, horizon, engine settings and
//! tolerances — everything a run needs, nothing it has to guess.

use analytic::{DynModel, Num, Params, Signal, Tolerance};
use rapier_scenes::{EngineSettings, Flavour, Joints};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::registry::{self, System};

/// The longest horizon a scenario may ask for, in ticks: 10⁸ ticks of the pendulum take ten
/// minutes (10⁶ took 5.9 s: `time xval run pendulum --t-end 16666.666666666668`), so beyond
/// it a run takes hours.
pub const MAX_TICKS: u64 = 100_000_000;

/// The most solver passes a run may ask of the engine: `ticks · substeps · (1 + PGS +
/// stabilisation iterations)`, as [`crate::front::work`] counts them — [`MAX_TICKS`] at
/// Rapier's defaults (4 substeps, 1 PGS and 1 stabilisation iteration: 12 passes a tick).
pub const MAX_PASSES: f64 = MAX_TICKS as f64 * 12.0;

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

/// A scenario whose every field was checked: ready to run.
pub struct Resolved {
    pub system: &'static System,
    pub model: Box<dyn DynModel>,
    pub variant: &'static str,
    /// The model's parameters (`params` with `model_params` on top).
    pub params: Params,
    /// The second formulation's parameters (`params` with `scene_params` on top): equal to
    /// [`Resolved::params`] unless a one-sided parameter was given.
    pub scene_params: Params,
    /// The one-sided overrides as given (for the echo).
    pub model_overrides: Vec<(String, f64)>,
    pub scene_overrides: Vec<(String, f64)>,
    pub flavour: &'static Flavour,
    pub initial_state: Vec<f64>,
    pub input: Vec<Signal>,
    pub horizon: f64,
    /// Number of ticks: `horizon / dt`, rounded to the nearest whole tick.
    pub ticks: u64,
    pub engine: EngineSettings,
    pub tolerances: Tolerances,
    pub reference: Tolerance,
}

impl Scenario {
    /// The default scenario of a system.
    pub fn default_for(id: &str) -> Result<Scenario, ScenarioError> {
        Ok((registry::find(id)?.default_scenario)())
    }

    /// Chooses the flavour whose joints are `joints`.
    pub fn set_joints(&mut self, joints: Joints) -> Result<(), ScenarioError> {
        let system = registry::find(&self.system)?;
        let flavour = system
            .flavours
            .iter()
            .find(|f| f.joints == Some(joints))
            .ok_or_else(|| {
                ScenarioError::field(
                    "joints",
                    joints.name(),
                    format!(
                        "{} has no {} flavour (flavours: {})",
                        self.system,
                        joints.name(),
                        system.flavour_names()
                    ),
                )
            })?;
        self.flavour = Some(flavour.name.to_string());
        Ok(())
    }

    /// The same scenario with another flavour and engine settings (a point of a sweep or a
    /// front).
    pub fn with_engine(&self, flavour: &Flavour, engine: EngineSettings) -> Scenario {
        Scenario {
            flavour: Some(flavour.name.to_string()),
            engine,
            ..self.clone()
        }
    }

    /// Checks every field and builds the model.
    pub fn resolve(&self) -> Result<Resolved, ScenarioError> {
        let system = registry::find(&self.system)?;
        let info = system.model.info;
        let variant = match &self.variant {
            None => 0,
            Some(name) => info.variant(name)?,
        };
        let params = Params::resolve(info, &self.params)?;
        let one_sided = |field: &'static str, extra: &[(String, f64)]| {
            let mut p = params.clone();
            for (k, (name, value)) in extra.iter().enumerate() {
                if extra[..k].iter().any(|(n, _)| n == name) {
                    return Err(ScenarioError::field(field, name.clone(), "given twice"));
                }
                p.set(name, *value).map_err(|e| {
                    ScenarioError::field(field, format!("{name}={}", Num(*value)), e.to_string())
                })?;
            }
            Ok(p)
        };
        let scene_params = one_sided("scene_params", &self.scene_params)?;
        let params = one_sided("model_params", &self.model_params)?;
        let model = system.model.build(&params, variant)?;
        model.check_state(&self.initial_state)?;
        // A start beyond the blow-up bound would be reported as a blow-up at t = 0 (the bound
        // holds for continuous models; a discrete map's states may grow by design).
        if let Some((k, &v)) =
            self.initial_state.iter().enumerate().find(|(_, v)| {
                info.kind == analytic::Kind::Continuous && v.abs() > crate::run::BLOW_UP
            })
        {
            return Err(ScenarioError::field(
                "initial_state",
                format!("{} = {}", info.states[k].name, Num(v)),
                format!(
                    "beyond the blow-up bound ±{:e} of the comparator: a run from there ends \
                     `diverged` before its first step",
                    crate::run::BLOW_UP
                ),
            ));
        }
        let flavour = match &self.flavour {
            None => system.flavours.first().ok_or_else(|| {
                ScenarioError::field(
                    "flavour",
                    "(none)",
                    format!("{} has no second formulation", info.id),
                )
            })?,
            Some(name) => system.flavour(name)?,
        };
        if self.input.len() != info.m() {
            return Err(ScenarioError::field(
                "input",
                format!("{} signals", self.input.len()),
                format!(
                    "{} takes {} input signal(s), one per input ({})",
                    info.id,
                    info.m(),
                    info.inputs
                        .iter()
                        .map(|v| v.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        for signal in &self.input {
            signal.validate()?;
        }
        self.engine.validate()?;
        let dt = self.engine.dt;
        if !(self.horizon.is_finite() && self.horizon > 0.0) {
            return Err(ScenarioError::field(
                "horizon",
                self.horizon,
                "must be a finite number > 0 (s)",
            ));
        }
        if dt > self.horizon {
            return Err(ScenarioError::field(
                "dt",
                dt,
                format!("must not exceed the horizon ({} s)", Num(self.horizon)),
            ));
        }
        let steps = (self.horizon / dt).round();
        if steps > MAX_TICKS as f64 {
            return Err(ScenarioError::field(
                "horizon",
                self.horizon,
                format!(
                    "needs {} steps of dt = {} s; at most {MAX_TICKS:e} are allowed",
                    Num(steps),
                    Num(dt)
                ),
            ));
        }
        // At most MAX_TICKS (checked above), so the conversion is exact.
        let ticks = steps as u64;
        let e = &self.engine;
        let passes = crate::front::work(e) * dt * steps;
        if passes > MAX_PASSES {
            return Err(ScenarioError::field(
                "engine",
                format!(
                    "{} substeps, {} PGS and {} stabilisation iterations",
                    e.substeps, e.pgs_iterations, e.stabilization_iterations
                ),
                format!(
                    "{} steps × substeps × (1 + PGS + stabilisation) = {passes:.1e} solver \
                     passes; at most {MAX_PASSES:.1e} are allowed ({MAX_TICKS:e} steps at \
                     Rapier's defaults)",
                    Num(steps)
                ),
            ));
        }
        check_tolerance("tolerances.accuracy", self.tolerances.accuracy)?;
        check_tolerance("tolerances.state", self.tolerances.state)?;
        if let Some(e) = self.tolerances.energy {
            check_tolerance("tolerances.energy", e)?;
        }
        check_tolerance("reference.rtol", self.reference.rtol)?;
        check_tolerance("reference.atol", self.reference.atol)?;
        Ok(Resolved {
            system,
            model,
            variant: info.variants[variant].name,
            params,
            scene_params,
            model_overrides: self.model_params.clone(),
            scene_overrides: self.scene_params.clone(),
            flavour,
            initial_state: self.initial_state.clone(),
            input: self.input.clone(),
            horizon: ticks as f64 * dt,
            ticks,
            engine: self.engine,
            tolerances: self.tolerances,
            reference: self.reference,
        })
    }
}

fn default_accuracy() -> f64 {
    crate::accuracy::DEFAULT_TOLERANCE
}

fn check_tolerance(field: &'static str, value: f64) -> Result<(), ScenarioError> {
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

impl Resolved {
    /// The input at time `t`, one value per input channel, written into `u`.
    pub fn sample_input(&self, t: f64, u: &mut [f64]) {
        for (slot, signal) in u.iter_mut().zip(&self.input) {
            *slot = signal.at(t);
        }
    }

    /// True when every input signal is identically zero (the system is free).
    pub fn input_is_zero(&self) -> bool {
        self.input.iter().all(Signal::is_zero)
    }
}
