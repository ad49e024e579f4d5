//! What the studies of the mechanical systems share: building one side of a system (the
//! reference or a flavour) for chosen parameters and settings, stepping it under the held input
//! while watching a quantity, and fitting an error against a gain on log–log axes.

use analytic::{Method, Stepper};

use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::scenario::{BLOW_UP, Scenario};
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
