//! A resolved scenario: every field of a [`Scenario`] checked against its [`System`], the model
//! built — ready to run. The system is an argument ([`Scenario::resolve_for`]); finding it by id
//! in the registry is `Scenario::resolve`'s job, above this file.

use analytic::{DynModel, Num, Params, Signal, Tolerance};
use rapier_scenes::{EngineSettings, Flavour};

use crate::error::ScenarioError;
use crate::front::cost::work;
use crate::scenario::{BLOW_UP, MAX_PASSES, MAX_TICKS, Scenario, Tolerances, check_tolerance};
use crate::system::System;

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
    /// Checks every field against `system` (the system the scenario names: the caller looks it
    /// up, so this file needs no registry) and builds the model.
    pub fn resolve_for(&self, system: &'static System) -> Result<Resolved, ScenarioError> {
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
        if let Some((k, &v)) = self
            .initial_state
            .iter()
            .enumerate()
            .find(|(_, v)| info.kind == analytic::Kind::Continuous && v.abs() > BLOW_UP)
        {
            return Err(ScenarioError::field(
                "initial_state",
                format!("{} = {}", info.states[k].name, Num(v)),
                format!(
                    "beyond the blow-up bound ±{:e} of the comparator: a run from there ends \
                     `diverged` before its first step",
                    BLOW_UP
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
        let passes = work(e) * dt * steps;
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
