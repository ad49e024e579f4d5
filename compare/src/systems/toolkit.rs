//! What the system files and their studies share: the default scenarios' building blocks
//! (a scenario at the tight reference, input shapes, engine settings), and for the studies,
//! building one side of a system (the reference or a flavour) for chosen parameters and
//! settings, stepping it under the held input while watching a quantity, and fitting an error
//! against a gain on log–log axes.

use analytic::{Method, Signal, Stepper, Tolerance};
use rapier_scenes::{EngineSettings, SceneError};

use crate::error::ScenarioError;
use crate::run::BLOW_UP;
use crate::scenario::{Resolved, Scenario, Tolerances};
use crate::stats::{LogLogFit, fit_loglog};
use crate::study::Cell;

/// The default scenario of `system`, edited by `edit`, resolved.
pub fn resolve(system: &str, edit: impl FnOnce(&mut Scenario)) -> Result<Resolved, ScenarioError> {
    let mut scenario = Scenario::default_for(system)?;
    edit(&mut scenario);
    scenario.resolve()
}

/// `(name, value)` overrides as a scenario holds them.
pub fn overrides(params: &[(&str, f64)]) -> Vec<(String, f64)> {
    params.iter().map(|(k, v)| (k.to_string(), *v)).collect()
}

/// One side of a resolved scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The model integrated by DOP853 at the scenario's reference tolerance.
    Reference,
    /// A flavour of the system's second formulation, by name.
    Flavour(&'static str),
    /// A harness integrator taking one step of the scenario's `dt` per tick.
    Integrator(Method),
}

/// Builds `side` of `r`, ticking at the scenario's `dt`.
pub fn stepper(r: &Resolved, side: Side) -> Result<Box<dyn Stepper>, ScenarioError> {
    Ok(match side {
        Side::Reference => r.model.reference(r.engine.dt, r.reference),
        Side::Flavour(name) => (r.system.flavour(name)?.build)(&r.scene_params, &r.engine)?,
        Side::Integrator(method) => r.model.integrator(method, r.engine.dt, 1),
    })
}

/// How a tracked side ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Ran to the horizon; the largest watched value.
    Finished(f64),
    /// Became non-finite or blew up at this time, s.
    Diverged(f64),
}

impl Outcome {
    /// The watched maximum, if the run finished.
    pub fn value(self) -> Option<f64> {
        match self {
            Outcome::Finished(v) => Some(v),
            Outcome::Diverged(_) => None,
        }
    }

    /// A table cell: the number, or `diverged at t = …`.
    pub fn cell(self) -> Cell {
        match self {
            Outcome::Finished(v) => Cell::Number(v),
            Outcome::Diverged(t) => Cell::Text(format!("diverged at t = {t:.3} s")),
        }
    }
}

/// Steps `sides` in lockstep from `x0` for `r.ticks`, each with the scenario's input sampled at
/// the tick and held, and keeps the largest `watch(t, states)` (the states in the order of
/// `sides`). A side that fails or blows up ends the run as [`Outcome::Diverged`].
pub fn track(
    r: &Resolved,
    sides: &mut [Box<dyn Stepper>],
    mut watch: impl FnMut(f64, &[Vec<f64>]) -> f64,
) -> Outcome {
    let n = r.initial_state.len();
    let mut states = vec![vec![0.0; n]; sides.len()];
    for side in sides.iter_mut() {
        if side.reset(0.0, &r.initial_state).is_err() {
            return Outcome::Diverged(0.0);
        }
    }
    let mut u = vec![0.0; r.input.len()];
    let mut worst = 0.0f64;
    for k in 0..r.ticks {
        let t = k as f64 * r.engine.dt;
        r.sample_input(t, &mut u);
        for (side, x) in sides.iter_mut().zip(states.iter_mut()) {
            if let Err(e) = side.step(&u) {
                return Outcome::Diverged(e.time());
            }
            side.state(x);
            if x.iter().any(|v| v.abs() > BLOW_UP) {
                return Outcome::Diverged(side.time());
            }
        }
        worst = worst.max(watch(t + r.engine.dt, &states));
    }
    Outcome::Finished(worst)
}

/// The log–log fit of the finished runs' errors against their gains.
pub fn fit(gains: &[f64], errors: &[Option<f64>]) -> Option<LogLogFit> {
    let (g, e): (Vec<f64>, Vec<f64>) = gains
        .iter()
        .zip(errors)
        .filter_map(|(g, e)| e.map(|e| (*g, e)))
        .unzip();
    fit_loglog(&g, &e)
}

/// `"<what> ∝ <gain>^<slope> (r² = …, n points)"`, or why there is no fit.
pub fn slope_finding(what: &str, gain: &str, fit: Option<LogLogFit>) -> String {
    match fit {
        Some(fit) => format!(
            "{what} ∝ {gain}^{:.3} (r² = {:.4}, {} points)",
            fit.slope, fit.r2, fit.points
        ),
        None => format!("{what}: too few finished runs to fit a slope"),
    }
}

/// A default scenario with the reference at its tight tolerance.
pub fn scenario(
    system: &str,
    initial_state: &[f64],
    input: Vec<Signal>,
    horizon: f64,
    engine: EngineSettings,
    tolerances: Tolerances,
) -> Scenario {
    Scenario {
        system: system.to_string(),
        variant: None,
        flavour: None,
        params: Vec::new(),
        model_params: Vec::new(),
        scene_params: Vec::new(),
        initial_state: initial_state.to_vec(),
        input,
        horizon,
        engine,
        tolerances,
        reference: Tolerance::TIGHT,
    }
}

/// A step of 1/240 s in one substep: Rapier's default substep, with the controller at every
/// substep. A motor closing `u = k(w − ẍ)` once per step realises the law exactly only then:
/// with `N` substeps it re-closes the loop at every substep against the speed at the step's
/// start, which raises the effective gain (at the default `k = 10·J` and 4 substeps, `ẍ`
/// reaches 99.3 % of `w` within a step instead of the model's `k/(J + k)` = 90.9 %; the gain
/// sweep shows both).
pub fn one_substep() -> EngineSettings {
    EngineSettings {
        substeps: 1,
        ..EngineSettings::with_dt(1.0 / 240.0)
    }
}

/// `θ = π`: the rod (or the segway's body) hangs below its pivot, the stable equilibrium.
pub const HANGING: f64 = std::f64::consts::PI;

/// The carriage's acceleration: a 2 m/s², 0.5 Hz sine.
pub fn shaking() -> Signal {
    Signal::Sine {
        amplitude: 2.0,
        frequency: 0.5,
        phase: 0.0,
        offset: 0.0,
    }
}

pub fn sine(amplitude: f64, frequency: f64, offset: f64) -> Signal {
    Signal::Sine {
        amplitude,
        frequency,
        phase: 0.0,
        offset,
    }
}

/// `amplitude·cos(2π·frequency·t)`: a rate whose integral swings symmetrically about zero.
pub fn cosine(amplitude: f64, frequency: f64) -> Signal {
    Signal::Sine {
        amplitude,
        frequency,
        phase: std::f64::consts::FRAC_PI_2,
        offset: 0.0,
    }
}

/// The inputs of both cars: steering `δ̇ = 0.3 cos(2π·0.1 t)` rad/s, so that
/// `δ = 0.48 sin(2π·0.1 t)` rad, and `u1 = 0.5 sin(2π·0.2 t)` m/s², the speed wavering by
/// ±0.4 m/s.
pub fn car_inputs() -> Vec<Signal> {
    vec![sine(0.5, 0.2, 0.0), cosine(0.3, 0.1)]
}

/// The settings of a formulation without an engine: `dt`, `substeps`; the rest unused.
pub fn stepping(dt: f64, substeps: usize) -> EngineSettings {
    EngineSettings {
        dt,
        substeps,
        ..Default::default()
    }
}

/// One event per tick: the settings of a discrete system.
pub fn events() -> EngineSettings {
    stepping(1.0, 1)
}

/// Refuses a tick that is not one event (a `dt` or `substeps` other than 1 would be ignored
/// silently otherwise).
pub fn one_event_per_tick(s: &EngineSettings) -> Result<(), SceneError> {
    s.validate()?;
    if s.dt != 1.0 {
        return Err(SceneError::Setting {
            field: "dt",
            value: analytic::Num(s.dt).to_string(),
            allowed: "must be 1 for a discrete-time system (a tick is one event)",
        });
    }
    if s.substeps != 1 {
        return Err(SceneError::Setting {
            field: "substeps",
            value: s.substeps.to_string(),
            allowed: "must be 1 for a discrete-time system (a tick is one event, not divided)",
        });
    }
    Ok(())
}
