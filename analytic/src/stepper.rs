//! The one interface every side of a comparison implements: a harness integrator, the
//! converged reference, a Rapier scene, an independent formulation.

use nalgebra::SVector;

use crate::error::StepError;
use crate::model::Model;

/// Advances a book state by one tick of `dt`, with the input held over the tick.
///
/// The input is *zero-order held*: [`Stepper::step`] receives `u(t_k)` and keeps it for the
/// whole interval `[t_k, t_k + dt)`, as a controller drives an engine. Every side of a
/// comparison sees the same held values, and the reference is the exact solution of the model
/// under them.
///
/// # Panics
/// The slices are the book's state and input, of the model's lengths; a stepper may panic on
/// other lengths (the comparator resolves every scenario first, which checks them: see
/// `compare::Scenario::resolve`).
pub trait Stepper: Send {
    /// Puts the stepper at time `t` in book state `x` (positions *and* velocities).
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError>;

    /// Advances one tick with input `u` held.
    fn step(&mut self, u: &[f64]) -> Result<(), StepError>;

    /// Writes the current book state into `x`.
    fn state(&self, x: &mut [f64]);

    /// Current simulated time.
    fn time(&self) -> f64;

    /// Tick length.
    fn dt(&self) -> f64;

    /// Violation of a holonomic or non-holonomic constraint the formulation maintains itself
    /// (a joint's drift `| |r| − ℓ |`, a wheel's lateral slip), in the unit of
    /// [`Stepper::residual_unit`]. `None` when the formulation has no such constraint.
    fn constraint_residual(&self) -> Option<f64> {
        None
    }

    /// What [`Stepper::constraint_residual`] measures, with its unit.
    fn residual_unit(&self) -> &'static str {
        ""
    }

    /// Known traps seen while stepping (see [`AuditFlag`]); empty when nothing was seen.
    fn audit(&self) -> Vec<AuditFlag> {
        Vec::new()
    }
}

/// Simulated time of a stepper: the reset time plus whole ticks, `t0 + ticks·dt`, with no
/// round-off accumulated over the ticks. Every stepper of the workspace keeps its time in one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    t0: f64,
    ticks: u64,
    dt: f64,
}

impl Clock {
    /// At `t0`, ticking every `dt`.
    pub const fn new(t0: f64, dt: f64) -> Self {
        Clock { t0, ticks: 0, dt }
    }

    /// One tick more.
    pub fn tick(&mut self) {
        self.ticks += 1;
    }

    /// The current time, `t0 + ticks·dt`.
    pub fn time(&self) -> f64 {
        self.t0 + self.ticks as f64 * self.dt
    }

    /// The time one tick later, `t0 + (ticks + 1)·dt`.
    pub fn next(&self) -> f64 {
        self.t0 + (self.ticks + 1) as f64 * self.dt
    }

    /// The time of the last reset.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// Ticks since the last reset.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The tick length.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

impl Default for Clock {
    /// A discrete-time system's clock: one event per tick, from 0.
    fn default() -> Self {
        Clock::new(0.0, 1.0)
    }
}

/// A known engine trap the audit recognised, with the fix.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct AuditFlag {
    /// Short machine-readable code (`multibody-damping`, `angular-clamp`).
    pub code: &'static str,
    /// What was seen, with numbers.
    pub saw: String,
    /// What to do about it.
    pub fix: &'static str,
}

/// Checks that every component of `x` is finite; the error names the first one that is not.
pub fn check_finite(t: f64, x: &[f64], names: &[crate::info::Var]) -> Result<(), StepError> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(StepError::NonFinite {
            t,
            component: names
                .get(i)
                .map_or(format!("x[{i}]"), |v| v.name.to_string()),
            value: x[i],
        }),
    }
}

/// Checks a state a stepper reached at time `t`: finite ([`StepError::NonFinite`]), then inside
/// the model's domain ([`StepError::LeftDomain`], naming the component and what is allowed).
pub fn check_reached<T: Model<N, M>, const N: usize, const M: usize>(
    model: &T,
    t: f64,
    x: &SVector<f64, N>,
) -> Result<(), StepError> {
    check_finite(t, x.as_slice(), T::INFO.states)?;
    model.check_state(x).map_err(|v| StepError::LeftDomain {
        t,
        reason: format!("{} {}", T::INFO.states[v.component].name, v.allowed),
    })
}
