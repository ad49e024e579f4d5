//! The harness's integrators and reference for a file model, whose sizes are known only at
//! run time.
//!
//! The fixed-step methods are those of [`analytic::integrate`] (same formulas, same order of
//! operations, the position/velocity split of the file's `positions`) over stack arrays of
//! [`MAX_STATES`], so a tick allocates nothing. The reference is `analytic`'s own
//! [`analytic::Reference`] (DOP853 at tight tolerances, landing on every tick): a file model
//! of `n` states is dispatched to the typed reference of `n` states, with the inputs padded to
//! [`MAX_INPUTS`] (extra inputs are zero and never read).

use analytic::Model;
use analytic::error::StepError;
use analytic::info::{Kind, ModelInfo};
use analytic::stepper::check_finite;
use analytic::{DynModel, Method, ModelError, Params, Reference, Stepper, Tolerance};
use nalgebra::SVector;

use crate::model::FileModel;

/// The most states a system file may declare.
pub const MAX_STATES: usize = 12;
/// The most inputs a system file may declare.
pub const MAX_INPUTS: usize = 6;

/// A fixed-step integrator over a file model (see [`analytic::FixedStep`]).
pub struct FileStep {
    model: FileModel,
    method: Method,
    dt: f64,
    h: f64,
    substeps: usize,
    t0: f64,
    ticks: u64,
    n: usize,
    x: [f64; MAX_STATES],
    positions: &'static [usize],
}

impl FileStep {
    /// A stepper at `t = 0`, `x = 0`; call [`Stepper::reset`] before stepping.
    pub fn new(model: FileModel, method: Method, dt: f64, substeps: usize) -> Self {
        let substeps = substeps.max(1);
        let info = model.info();
        FileStep {
            n: info.n(),
            positions: info.positions,
            model,
            method,
            dt,
            h: dt / substeps as f64,
            substeps,
            t0: 0.0,
            ticks: 0,
            x: [0.0; MAX_STATES],
        }
    }

    fn one(&self, t: f64, x: &mut [f64], u: &[f64], h: f64) {
        let n = self.n;
        let f = |t: f64, x: &[f64], k: &mut [f64]| self.model.eval_f(t, x, u, k);
        let mut k = [0.0; MAX_STATES];
        let is_pos = |i: usize| self.positions.contains(&i);
        match self.method {
            Method::ExplicitEuler => {
                f(t, x, &mut k[..n]);
                for i in 0..n {
                    x[i] += h * k[i];
                }
            }
            Method::SemiImplicitEuler => {
                f(t, x, &mut k[..n]);
                for i in (0..n).filter(|&i| !is_pos(i)) {
                    x[i] += h * k[i];
                }
                f(t, x, &mut k[..n]);
                for &i in self.positions {
                    x[i] += h * k[i];
                }
            }
            Method::StormerVerlet => {
                f(t, x, &mut k[..n]);
                for i in (0..n).filter(|&i| !is_pos(i)) {
                    x[i] += 0.5 * h * k[i];
                }
                f(t + 0.5 * h, x, &mut k[..n]);
                for &i in self.positions {
                    x[i] += h * k[i];
                }
                f(t + h, x, &mut k[..n]);
                for i in (0..n).filter(|&i| !is_pos(i)) {
                    x[i] += 0.5 * h * k[i];
                }
            }
            Method::Rk4 => {
                let (mut k2, mut k3, mut k4, mut y) = (
                    [0.0; MAX_STATES],
                    [0.0; MAX_STATES],
                    [0.0; MAX_STATES],
                    [0.0; MAX_STATES],
                );
                f(t, x, &mut k[..n]);
                for i in 0..n {
                    y[i] = x[i] + k[i] * (0.5 * h);
                }
                f(t + 0.5 * h, &y[..n], &mut k2[..n]);
                for i in 0..n {
                    y[i] = x[i] + k2[i] * (0.5 * h);
                }
                f(t + 0.5 * h, &y[..n], &mut k3[..n]);
                for i in 0..n {
                    y[i] = x[i] + k3[i] * h;
                }
                f(t + h, &y[..n], &mut k4[..n]);
                for i in 0..n {
                    x[i] += (k[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0);
                }
            }
        }
    }
}

impl Stepper for FileStep {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.t0 = t;
        self.ticks = 0;
        self.x[..self.n].copy_from_slice(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let t = self.time();
        let mut x = self.x;
        for j in 0..self.substeps {
            self.one(t + j as f64 * self.h, &mut x[..self.n], u, self.h);
        }
        self.x = x;
        self.ticks += 1;
        check_finite(self.time(), &self.x[..self.n], self.model.info().states)
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x[..self.n]);
    }

    fn time(&self) -> f64 {
        self.t0 + self.ticks as f64 * self.dt
    }

    fn dt(&self) -> f64 {
        self.dt
    }
}

/// A file model seen as a typed model of `N` states and [`MAX_INPUTS`] inputs, for
/// [`analytic::Reference`].
#[derive(Clone)]
struct Typed<const N: usize>(FileModel);

impl<const N: usize> Model<N, MAX_INPUTS> for Typed<N> {
    // Names are the file's, known only at run time: the wrapper below puts them back in errors.
    const INFO: ModelInfo = ModelInfo {
        id: "system-file",
        exercise: "system file",
        title: "system file",
        kind: Kind::Continuous,
        states: &[],
        inputs: &[],
        outputs: &[],
        params: &[],
        variants: &[],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(_params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Err(ModelError::UnknownSystem {
            id: "system-file".into(),
            suggestion: String::new(),
            known: "a file model is built by sysfile::SystemFile::build".into(),
        })
    }

    #[inline]
    fn f(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, MAX_INPUTS>) -> SVector<f64, N> {
        let mut dx = SVector::<f64, N>::zeros();
        let m = self.0.info().m();
        self.0
            .eval_f(t, x.as_slice(), &u.as_slice()[..m], dx.as_mut_slice());
        dx
    }

    fn output(&self, _x: &SVector<f64, N>, _u: &SVector<f64, MAX_INPUTS>, _y: &mut [f64]) {}
}

/// [`analytic::Reference`] of a file model: inputs padded, state names put back into errors.
struct PaddedReference<const N: usize> {
    inner: Reference<Typed<N>, N, MAX_INPUTS>,
    info: &'static ModelInfo,
}

impl<const N: usize> Stepper for PaddedReference<N> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.inner.reset(t, x)
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let mut padded = [0.0; MAX_INPUTS];
        padded[..u.len()].copy_from_slice(u);
        self.inner.step(&padded).map_err(|e| match e {
            StepError::NonFinite {
                t,
                component,
                value,
            } => StepError::NonFinite {
                t,
                component: component
                    .strip_prefix("x[")
                    .and_then(|s| s.strip_suffix(']'))
                    .and_then(|i| i.parse::<usize>().ok())
                    .and_then(|i| self.info.states.get(i))
                    .map_or(component.clone(), |v| v.name.to_string()),
                value,
            },
            e => e,
        })
    }

    fn state(&self, x: &mut [f64]) {
        self.inner.state(x);
    }

    fn time(&self) -> f64 {
        self.inner.time()
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }
}

/// The converged reference of `model`, sampled every `dt`.
pub(crate) fn padded_reference(model: FileModel, dt: f64, tol: Tolerance) -> Box<dyn Stepper> {
    let info = model.info();
    macro_rules! dispatch {
        ($($n:literal)*) => {
            match info.n() {
                $($n => Box::new(PaddedReference::<$n> { inner: Reference::new(Typed::<$n>(model), dt, tol), info }),)*
                n => unreachable!("a system file has 1 to {MAX_STATES} states (checked on load), not {n}"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}
