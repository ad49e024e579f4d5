//! Co-simulation: a model split into one mechanical degree of freedom, advanced by a physics
//! engine, and the rest of its state (an armature current, a gas pressure), advanced by the
//! harness in lockstep with it — and the analytic twin of that exchange, which measures how
//! much of a co-simulation's error the exchange itself causes.
//!
//! # The exchange pattern
//!
//! One engine step of length `dt` from the book state `x_n`:
//!
//! 1. the generalised force `F_n = F(x_n, u_n)` on the mechanical degree of freedom (the
//!    motor torque `K_phi·i − ρω − T_r`, the piston force `p·a − k·z`) is computed from the
//!    whole state at the start of the step and **held** for the whole step — an engine applies
//!    a user force for a whole step, over all its substeps;
//! 2. the engine advances the mechanical coordinates `(q, v)` under `F_n` (Rapier: `N`
//!    substeps of semi-implicit Euler, `v ← v + h·F_n/I`, `q ← q + h·v`, `h = dt/N`);
//! 3. the harness advances the other components over `[t_n, t_n + dt]` *exactly*, given the
//!    input held and the mechanical velocity (or position) going linearly from its start to its
//!    end value ([`CoSimulated::advance_rest`]).
//!
//! So every error of the exchange comes from holding `F` over the step (step 1): the engine's
//! own integration is that of its class, and the non-mechanical part is solved exactly along
//! the path the engine gives it.
//!
//! # Measuring the coupling error
//!
//! [`Lockstep`] runs the same exchange with the engine replaced by semi-implicit Euler at the
//! substep under the held force — what an ideal engine of Rapier's class does. Then
//!
//! * `scene − lockstep` is what the engine does beyond its class (joint softness, clamps);
//! * `lockstep − every substep` ([`Lockstep::every_substep`]: the same integrators, one
//!   exchange per substep) is the **coupling error**: the cost of exchanging once per engine
//!   step instead of as often as the engine integrates — zero with one substep;
//! * `every substep − reference` is the time-discretisation error of the split at the
//!   substep.

use crate::stepper::Clock;
use nalgebra::SVector;

use crate::error::StepError;
use crate::model::Model;
use crate::stepper::{Stepper, check_reached};

/// Which coordinate of a rigid body the mechanical degree of freedom is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dof {
    /// A rotor turning about a fixed axis (revolute joint); the force is a torque.
    Rotation,
    /// A body sliding along a fixed axis (prismatic joint); the force is a force.
    Translation,
}

/// A model whose state splits into one mechanical degree of freedom and the rest.
pub trait CoSimulated<const N: usize, const M: usize>: Model<N, M> {
    /// What the mechanical degree of freedom is.
    const DOF: Dof;
    /// Index of its velocity in the book state.
    const VELOCITY: usize;
    /// Index of its position in the book state, when the book's state has one (the DC motor's
    /// state `(i, ω)` has no rotor angle).
    const POSITION: Option<usize>;

    /// Mass or moment of inertia of the mechanical degree of freedom.
    fn inertia(&self) -> f64;

    /// The generalised force on the mechanical degree of freedom at the start of a step, held
    /// over the step.
    fn held_force(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> f64;

    /// Advances the non-mechanical components of `end` over a step of `dt`, from `start` (the
    /// state at the start of the step) with the mechanical components of `end` already at the
    /// end of the step.
    fn advance_rest(
        &self,
        start: &SVector<f64, N>,
        end: &mut SVector<f64, N>,
        u: &SVector<f64, M>,
        dt: f64,
    );
}

/// One exchange step (see the module doc): `mechanical(F)` advances the mechanical degree of
/// freedom under the held force `F` and returns its `(position, velocity)` at the end of the
/// step (the position is ignored when the book state has none).
pub fn exchange<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    model: &T,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    dt: f64,
    mechanical: impl FnOnce(f64) -> (f64, f64),
) -> SVector<f64, N> {
    let (q, v) = mechanical(model.held_force(x, u));
    let mut end = *x;
    end[T::VELOCITY] = v;
    if let Some(p) = T::POSITION {
        end[p] = q;
    }
    model.advance_rest(x, &mut end, u, dt);
    end
}

/// The analytic twin of a co-simulation: [`exchange`] with the engine replaced by `substeps`
/// steps of semi-implicit Euler under the held force (see the module doc).
#[derive(Debug, Clone)]
pub struct Lockstep<T, const N: usize, const M: usize> {
    model: T,
    dt: f64,
    /// Exchanges per tick.
    exchanges: usize,
    /// Semi-implicit Euler substeps per exchange.
    substeps: usize,
    clock: Clock,
    x: SVector<f64, N>,
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> Lockstep<T, N, M> {
    /// One exchange every `dt`, the mechanical part in `substeps` substeps: the scene's
    /// pattern.
    pub fn new(model: T, dt: f64, substeps: usize) -> Self {
        Lockstep {
            model,
            dt,
            exchanges: 1,
            substeps: substeps.max(1),
            clock: Clock::new(0.0, dt),
            x: SVector::zeros(),
        }
    }

    /// One exchange every substep `dt / substeps`: the same integrators, the force
    /// re-evaluated as often as the engine integrates. Against [`Lockstep::new`] it isolates
    /// the cost of exchanging only once per engine step.
    pub fn every_substep(model: T, dt: f64, substeps: usize) -> Self {
        Lockstep {
            exchanges: substeps.max(1),
            substeps: 1,
            ..Self::new(model, dt, 1)
        }
    }
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> Stepper for Lockstep<T, N, M> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.dt);
        self.x = SVector::from_column_slice(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let u = SVector::from_column_slice(u);
        let exchange_dt = self.dt / self.exchanges as f64;
        let h = exchange_dt / self.substeps as f64;
        let inertia = self.model.inertia();
        for _ in 0..self.exchanges {
            let start = self.x;
            let mut q = T::POSITION.map_or(0.0, |p| start[p]);
            let mut v = start[T::VELOCITY];
            self.x = exchange(&self.model, &start, &u, exchange_dt, |force| {
                for _ in 0..self.substeps {
                    v += h * force / inertia;
                    q += h * v;
                }
                (q, v)
            });
        }
        self.clock.tick();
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

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;

    use super::*;
    use crate::params::Params;
    use crate::systems::dc_motor::DcMotor;

    #[test]
    fn exchange_holds_the_start_force_and_advances_the_rest_along_the_engines_path() {
        let motor = DcMotor::from_params(&Params::defaults(&DcMotor::INFO));
        let (x, u, dt) = (Vector2::new(12.0, 80.0), Vector2::new(100.0, 5.0), 0.01);
        let mut seen = None;
        let end = exchange(&motor, &x, &u, dt, |force| {
            seen = Some(force);
            (0.0, 81.5)
        });
        assert_eq!(seen, Some(motor.held_force(&x, &u)));
        assert_eq!(end[1], 81.5);
        assert_eq!(end[0], motor.current_after(12.0, 80.0, 81.5, 100.0, dt));
    }

    #[test]
    fn lockstep_with_one_substep_is_semi_implicit_euler_on_the_mechanics() {
        // ω ← ω + dt·F/J with F from the start of the step.
        let motor = DcMotor::from_params(&Params::defaults(&DcMotor::INFO));
        let mut l = Lockstep::new(motor, 0.01, 1);
        l.reset(0.0, &[12.0, 80.0]).unwrap();
        l.step(&[100.0, 5.0]).unwrap();
        let mut x = [0.0; 2];
        l.state(&mut x);
        let force = motor.torque(12.0, 80.0, 5.0);
        assert_eq!(x[1], 80.0 + 0.01 * force / motor.j);
    }
}
