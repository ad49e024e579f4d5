//! Fixed-step integrators the harness owns: explicit Euler, semi-implicit Euler,
//! Störmer–Verlet and classic RK4, over the typed [`Model`]. Allocation-free and bit-stable:
//! the same inputs give the same bits.

use crate::stepper::Clock;
use nalgebra::SVector;

use crate::error::StepError;
use crate::info::Kind;
use crate::model::Model;
use crate::stepper::{Stepper, check_reached};

/// A fixed-step method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// `x ← x + h·f(t, x, u)`; order 1.
    ExplicitEuler,
    /// Velocities first, then positions with the new velocities (the split of
    /// [`ModelInfo::positions`](crate::ModelInfo::positions)); order 1, symplectic for separable
    /// Hamiltonians. The integrator of the same class as a physics engine's substep.
    SemiImplicitEuler,
    /// Störmer–Verlet (leapfrog, kick–drift–kick); order 2, symplectic. Only for models with
    /// [`ModelInfo::separable`](crate::ModelInfo::separable).
    StormerVerlet,
    /// Classic fourth-order Runge–Kutta.
    Rk4,
}

impl Method {
    /// Every method, in increasing order of accuracy.
    pub const ALL: [Method; 4] = [
        Method::ExplicitEuler,
        Method::SemiImplicitEuler,
        Method::StormerVerlet,
        Method::Rk4,
    ];

    /// Kebab-case name, as on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::ExplicitEuler => "explicit-euler",
            Method::SemiImplicitEuler => "semi-implicit-euler",
            Method::StormerVerlet => "stormer-verlet",
            Method::Rk4 => "rk4",
        }
    }

    /// Formal order of accuracy.
    pub fn order(self) -> u32 {
        match self {
            Method::ExplicitEuler | Method::SemiImplicitEuler => 1,
            Method::StormerVerlet => 2,
            Method::Rk4 => 4,
        }
    }

    /// Parses a kebab-case name.
    pub fn parse(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// One step of `method` of length `h` from `(t, x)` with input `u` held.
///
/// Semi-implicit Euler and Störmer–Verlet use the position/velocity split of the model's
/// [`ModelInfo::positions`](crate::ModelInfo::positions).
#[inline]
pub fn step<T: Model<N, M>, const N: usize, const M: usize>(
    model: &T,
    method: Method,
    t: f64,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    h: f64,
) -> SVector<f64, N> {
    match method {
        Method::ExplicitEuler => x + model.f(t, x, u) * h,
        Method::SemiImplicitEuler => {
            let positions = T::INFO.positions;
            let mut next = *x;
            let k = model.f(t, x, u);
            for i in 0..N {
                if !positions.contains(&i) {
                    next[i] += h * k[i];
                }
            }
            let k = model.f(t, &next, u);
            for &i in positions {
                next[i] += h * k[i];
            }
            next
        }
        Method::StormerVerlet => {
            let positions = T::INFO.positions;
            let mut next = *x;
            let kick = model.f(t, &next, u);
            for i in 0..N {
                if !positions.contains(&i) {
                    next[i] += 0.5 * h * kick[i];
                }
            }
            let drift = model.f(t + 0.5 * h, &next, u);
            for &i in positions {
                next[i] += h * drift[i];
            }
            let kick = model.f(t + h, &next, u);
            for i in 0..N {
                if !positions.contains(&i) {
                    next[i] += 0.5 * h * kick[i];
                }
            }
            next
        }
        Method::Rk4 => rk4(model, t, x, u, h),
    }
}

/// One classic RK4 step.
#[inline]
pub fn rk4<T: Model<N, M>, const N: usize, const M: usize>(
    model: &T,
    t: f64,
    x: &SVector<f64, N>,
    u: &SVector<f64, M>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = model.f(t, x, u);
    let k2 = model.f(t + 0.5 * h, &(x + k1 * (0.5 * h)), u);
    let k3 = model.f(t + 0.5 * h, &(x + k2 * (0.5 * h)), u);
    let k4 = model.f(t + h, &(x + k3 * h), u);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// A [`Stepper`] that takes `substeps` steps of `method` of length `dt / substeps` per tick.
///
/// Discrete models ignore the method: a tick applies the map once.
#[derive(Debug, Clone)]
pub struct FixedStep<T, const N: usize, const M: usize> {
    model: T,
    method: Method,
    dt: f64,
    substeps: usize,
    /// `dt / substeps`, divided once.
    h: f64,
    clock: Clock,
    x: SVector<f64, N>,
}

impl<T: Model<N, M>, const N: usize, const M: usize> FixedStep<T, N, M> {
    /// A stepper at `t = 0`, `x = 0`; call [`Stepper::reset`] before stepping.
    pub fn new(model: T, method: Method, dt: f64, substeps: usize) -> Self {
        let substeps = substeps.max(1);
        FixedStep {
            model,
            method,
            dt,
            substeps,
            h: dt / substeps as f64,
            clock: Clock::new(0.0, dt),
            x: SVector::zeros(),
        }
    }

    /// The current state, typed.
    pub fn x(&self) -> &SVector<f64, N> {
        &self.x
    }

    /// One tick, typed: the allocation-free hot path.
    #[inline]
    pub fn advance(&mut self, u: &SVector<f64, M>) {
        if T::INFO.kind == Kind::Discrete {
            self.x = self.model.f(self.time(), &self.x, u);
        } else {
            // One loop per method, each its own function: `f` is then called from a handful of
            // places and inlines, as in a hand-written integrator (one function holding every
            // method calls it from ten, and it did not inline: issue 8, `benches/rk4.rs`).
            match self.method {
                Method::ExplicitEuler => self.substeps(u, |m, t, x, u, h| {
                    step(m, Method::ExplicitEuler, t, x, u, h)
                }),
                Method::SemiImplicitEuler => self.substeps(u, |m, t, x, u, h| {
                    step(m, Method::SemiImplicitEuler, t, x, u, h)
                }),
                Method::StormerVerlet => self.substeps(u, |m, t, x, u, h| {
                    step(m, Method::StormerVerlet, t, x, u, h)
                }),
                Method::Rk4 => self.substeps(u, rk4),
            }
        }
        self.clock.tick();
    }

    /// `substeps` steps of `one` over the tick.
    #[inline(never)]
    fn substeps(
        &mut self,
        u: &SVector<f64, M>,
        one: impl Fn(&T, f64, &SVector<f64, N>, &SVector<f64, M>, f64) -> SVector<f64, N>,
    ) {
        let (t, h) = (self.time(), self.h);
        // One substep, the usual tick, as straight-line code: inside the loop LLVM's SLP
        // vectoriser packed the RK4 pendulum's second- and third-stage divisions into one,
        // which made stage 2 wait for stage 3 (issue 8, `benches/rk4.rs`: 65 → 50 ns a tick).
        if self.substeps == 1 {
            self.x = one(&self.model, t, &self.x, u, h);
            return;
        }
        for j in 0..self.substeps {
            self.x = one(&self.model, t + j as f64 * h, &self.x, u, h);
        }
    }
}

impl<T: Model<N, M>, const N: usize, const M: usize> Stepper for FixedStep<T, N, M> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.dt);
        self.x = SVector::from_column_slice(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.advance(&SVector::from_column_slice(u));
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

/// `y(dt)` of `ẏ = rate(t, y)` from `y(0) = y0` by `n` classic RK4 steps: the fine solution
/// the models' tests check their exact step updates against.
#[cfg(test)]
pub(crate) fn rk4_scalar(rate: impl Fn(f64, f64) -> f64, y0: f64, dt: f64, n: usize) -> f64 {
    let h = dt / n as f64;
    (0..n).fold(y0, |y, k| {
        let t = k as f64 * h;
        let k1 = rate(t, y);
        let k2 = rate(t + h / 2.0, y + h / 2.0 * k1);
        let k3 = rate(t + h / 2.0, y + h / 2.0 * k2);
        let k4 = rate(t + h, y + h * k3);
        y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    })
}
