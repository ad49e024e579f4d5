//! The erased view of a typed [`Model`]: slices in, slices out, for the registry and the command
//! line; and [`ModelSpec`], a model's description with how to build it.

use nalgebra::SVector;

use crate::error::ModelError;
use crate::info::{ModelInfo, PlanarPath, SamplingBox};
use crate::integrate::{FixedStep, Method};
use crate::model::Model;
use crate::params::Params;
use crate::reference::{Reference, Tolerance};
use crate::stepper::Stepper;

/// The erased view of a [`Model`]: slices in, slices out, for the registry and the CLI.
///
/// The integrators it hands out ([`DynModel::integrator`], [`DynModel::reference`]) are the
/// typed ones, so only one virtual call per step is paid, not one per evaluation of `f`.
///
/// # Panics
/// [`DynModel::f`], [`DynModel::output`] and [`DynModel::energy`] panic when a slice does not
/// have the model's length, as `copy_from_slice` does: a caller checks user input first
/// ([`DynModel::check_state`], [`ModelInfo::check_input_vector`], or [`crate::evaluate()`],
/// which checks everything and returns errors).
pub trait DynModel: Send + Sync {
    fn info(&self) -> &'static ModelInfo;
    /// `dx = f(t, x, u)`. Lengths must match the model (see [`ModelInfo::check_state_vector`]).
    fn f(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]);
    /// `y = g(x, u)`, lengths as for [`DynModel::f`].
    fn output(&self, x: &[f64], u: &[f64], y: &mut [f64]);
    /// The energy at `x` (of the model's length), when the model has one.
    fn energy(&self, x: &[f64]) -> Option<f64>;
    fn energy_scale(&self) -> f64;
    /// Refuses states outside the model's domain (lengths and finite-ness included).
    fn check_state(&self, x: &[f64]) -> Result<(), ModelError>;
    /// Bounds of the states and inputs formula checks sample from (see [`Model::sampling_box`]).
    fn sampling_box(&self) -> SamplingBox;
    /// Sampled states are whole numbers (see [`Model::whole_states`]).
    fn whole_states(&self) -> bool;
    /// A fixed-step harness integrator taking `substeps` steps of `dt / substeps` per tick.
    fn integrator(&self, method: Method, dt: f64, substeps: usize) -> Box<dyn Stepper>;
    /// The converged reference, sampled every `dt` (dense output).
    fn reference(&self, dt: f64, tol: Tolerance) -> Box<dyn Stepper>;
    fn clone_box(&self) -> Box<dyn DynModel>;
}

/// Wraps a typed [`Model`] as a [`DynModel`].
#[derive(Clone)]
pub struct Erased<T, const N: usize, const M: usize>(pub T);

impl<T: Model<N, M>, const N: usize, const M: usize> DynModel for Erased<T, N, M> {
    fn info(&self) -> &'static ModelInfo {
        const { &T::INFO }
    }

    fn f(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let fx = self.0.f(
            t,
            &SVector::from_column_slice(x),
            &SVector::from_column_slice(u),
        );
        dx.copy_from_slice(fx.as_slice());
    }

    fn output(&self, x: &[f64], u: &[f64], y: &mut [f64]) {
        self.0.output(
            &SVector::from_column_slice(x),
            &SVector::from_column_slice(u),
            y,
        );
    }

    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.0.energy(&SVector::from_column_slice(x))
    }

    fn energy_scale(&self) -> f64 {
        self.0.energy_scale()
    }

    fn check_state(&self, x: &[f64]) -> Result<(), ModelError> {
        let info = const { &T::INFO };
        info.check_state_vector(x)?;
        self.0
            .check_state(&SVector::from_column_slice(x))
            .map_err(|v| ModelError::OutOfDomain {
                field: format!("state {}", info.states[v.component].name),
                value: x[v.component],
                allowed: v.allowed.to_string(),
            })
    }

    fn sampling_box(&self) -> SamplingBox {
        self.0.sampling_box()
    }

    fn whole_states(&self) -> bool {
        self.0.whole_states()
    }

    fn integrator(&self, method: Method, dt: f64, substeps: usize) -> Box<dyn Stepper> {
        Box::new(FixedStep::new(self.0.clone(), method, dt, substeps))
    }

    fn reference(&self, dt: f64, tol: Tolerance) -> Box<dyn Stepper> {
        Box::new(Reference::new(self.0.clone(), dt, tol))
    }

    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }
}

/// Builds a model from validated parameters and a variant index.
type Build = fn(&Params, usize) -> Result<Box<dyn DynModel>, ModelError>;

/// A registered model: its static description and how to build it.
#[derive(Clone, Copy)]
pub struct ModelSpec {
    pub info: &'static ModelInfo,
    /// [`Model::PATH`] of the model.
    pub path: Option<PlanarPath>,
    build: Build,
}

impl ModelSpec {
    /// The spec of a typed model.
    pub const fn of<T: Model<N, M>, const N: usize, const M: usize>() -> Self {
        ModelSpec {
            info: const { &T::INFO },
            path: T::PATH,
            build: |p, v| Ok(Box::new(Erased::<T, N, M>(T::new(p, v)?))),
        }
    }

    /// Builds the model from validated parameters and a variant index.
    pub fn build(&self, params: &Params, variant: usize) -> Result<Box<dyn DynModel>, ModelError> {
        (self.build)(params, variant)
    }
}
