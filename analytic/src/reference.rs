//! The converged reference: Dormand–Prince 8(5,3) (DOP853, from `differential-equations`)
//! at tight tolerances, landing exactly on every tick.
//!
//! Why not its dense output: in `differential-equations` 0.7.0 the DOP853 interpolant has the
//! `s` / `1 − s` alternation of its four higher-order terms inverted (Hairer's `CONTD8` reads
//! `CON4 + s·(CON5 + (1−s)·(CON6 + s·CON7))`), so between nodes it is only accurate to ~1e-8
//! at rtol = atol = 1e-12 while the nodes are at ~1e-13 (measured on the pendulum: energy
//! error 9.6e-9·mgℓ at s = 0.3 of a step, 2.7e-13 at the nodes, 1.0e-12 at s = 0.5, where the
//! two orders agree). Landing on the ticks costs a few more steps and is exact to tolerance.

use crate::stepper::Clock;
use differential_equations::methods::{DormandPrince, ExplicitRungeKutta, Ordinary};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use nalgebra::SVector;

use crate::error::StepError;
use crate::info::Kind;
use crate::model::Model;
use crate::num::Num;
use crate::stepper::{Stepper, check_finite, check_reached};

/// Relative and absolute tolerance of the reference integrator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    pub rtol: f64,
    pub atol: f64,
}

impl Tolerance {
    /// The tolerance of the reference unless a scenario asks otherwise: tight enough that the
    /// reference's own error sits orders of magnitude below any engine's.
    pub const TIGHT: Tolerance = Tolerance {
        rtol: 1e-12,
        atol: 1e-12,
    };
}

/// The most steps (accepted or rejected) the reference may take within one tick: a trajectory
/// the reference cannot follow at its tolerance — a state so fast, or a model so stiff, that
/// the step size collapses — ends the run as a failure of the reference, saying so, within a
/// second or two, instead of running for hours (or, once the step is below the rounding of
/// `t`, for ever). The most a registered study needs is over 10⁵ in a tick: the three-tanks
/// equilibrium study's 10 s ticks, where the levels approach their equilibrium along
/// `√|h_i − h_j|` and DOP853's step falls to 1e-4 s (measured by a cap of 10⁵ failing there,
/// at t = 659 s).
pub const MAX_STEPS_PER_TICK: usize = 1_000_000;

type Dop853<const N: usize> =
    ExplicitRungeKutta<Ordinary, DormandPrince, f64, SVector<f64, N>, 8, 12, 16>;

/// The model with its input held at `u`, as `differential-equations` sees it.
struct Held<'a, T, const M: usize> {
    model: &'a T,
    u: SVector<f64, M>,
}

impl<T: Model<N, M>, const N: usize, const M: usize> ODE<f64, SVector<f64, N>> for Held<'_, T, M> {
    fn diff(&self, t: f64, y: &SVector<f64, N>, dydt: &mut SVector<f64, N>) {
        *dydt = self.model.f(t, y, &self.u);
    }
}

/// The exact solution of the model under a zero-order-held input, to tolerance.
///
/// The integrator takes its own adaptive steps, shortened where needed to land on each tick;
/// while the held input stays the same it runs on, and when the input changes it restarts at
/// that tick (so no step uses a stale input). Discrete models are iterated exactly.
pub struct Reference<T, const N: usize, const M: usize> {
    model: T,
    tol: Tolerance,
    solver: Dop853<N>,
    /// Input of the current integration segment; `None` before the first tick after a reset.
    segment_input: Option<SVector<f64, M>>,
    dt: f64,
    clock: Clock,
    x: SVector<f64, N>,
}

impl<T: Model<N, M>, const N: usize, const M: usize> Reference<T, N, M> {
    /// A reference sampled every `dt`; call [`Stepper::reset`] before stepping.
    pub fn new(model: T, dt: f64, tol: Tolerance) -> Self {
        Reference {
            model,
            tol,
            solver: Self::solver(tol, 0.0),
            segment_input: None,
            dt,
            clock: Clock::new(0.0, dt),
            x: SVector::zeros(),
        }
    }

    fn solver(tol: Tolerance, h0: f64) -> Dop853<N> {
        let mut solver = Dop853::<N>::dop853()
            .rtol(tol.rtol)
            .atol(tol.atol)
            .h0(h0)
            // The step counter is not reset by `init`; a long run restarts many times.
            .max_steps(usize::MAX);
        // Stiffness detection aborts high-gain systems that DOP853 still solves, slowly.
        solver.max_rejects = 10_000;
        solver
    }

    fn integrator_error(&self, t: f64, what: impl std::fmt::Display) -> StepError {
        StepError::Integrator {
            t,
            reason: what.to_string(),
        }
    }

    /// Starts a new integration segment at the current tick with input `u`.
    fn restart(&mut self, u: SVector<f64, M>) -> Result<(), StepError> {
        let t = self.time();
        // Reuse the step size the previous segment had settled on (0: let DOP853 choose).
        let h0 = if self.segment_input.is_some() {
            self.solver.h().max(0.0)
        } else {
            0.0
        };
        self.solver = Self::solver(self.tol, h0);
        let held = Held {
            model: &self.model,
            u,
        };
        let t_end = t + self.dt.max(1.0) * 1e3;
        self.solver.init(&held, t, t_end, &self.x).map_err(|e| {
            // DOP853 scales its first step by |f|: a huge |f| underflows it to 0.
            let f = self.model.f(t, &self.x, &u);
            let fastest = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            self.integrator_error(
                t,
                format!("could not start (max |f| = {}): {e}", Num(fastest)),
            )
        })?;
        self.segment_input = Some(u);
        Ok(())
    }

    /// One tick, typed.
    pub fn advance(&mut self, u: &SVector<f64, M>) -> Result<(), StepError> {
        if T::INFO.kind == Kind::Discrete {
            self.x = self.model.f(self.time(), &self.x, u);
            self.clock.tick();
            return Ok(());
        }
        if self.segment_input.as_ref() != Some(u) {
            self.restart(*u)?;
        }
        let target = self.clock.next();
        let held = Held {
            model: &self.model,
            u: *u,
        };
        // Closer than this to the tick counts as on it (rounding of t + (target − t)).
        let landed = 1e-9 * self.dt;
        let mut steps = 0;
        while target - self.solver.t() > landed {
            let t = self.solver.t();
            let remaining = target - t;
            if self.solver.h() > remaining {
                self.solver.set_h(remaining);
            }
            steps += 1;
            let h = self.solver.h();
            if steps > MAX_STEPS_PER_TICK || t + h == t {
                return Err(self.integrator_error(
                    t,
                    format!(
                        "its step size fell to {} s ({steps} steps within one tick of {} s) at \
                         rtol = {}, atol = {}: the trajectory is too fast or too stiff here",
                        Num(h),
                        Num(self.dt),
                        Num(self.tol.rtol),
                        Num(self.tol.atol)
                    ),
                ));
            }
            if let Err(e) = self.solver.step(&held) {
                return Err(self.integrator_error(t, e));
            }
            check_finite(self.solver.t(), self.solver.y().as_slice(), T::INFO.states)?;
        }
        self.x = *self.solver.y();
        self.clock.tick();
        Ok(())
    }
}

impl<T: Model<N, M>, const N: usize, const M: usize> Stepper for Reference<T, N, M> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.dt);
        self.x = SVector::from_column_slice(x);
        self.segment_input = None;
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.advance(&SVector::from_column_slice(u))?;
        check_reached(&self.model, self.time(), &self.x)
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(self.x.as_slice());
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.dt
    }
}
