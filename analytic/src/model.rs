//! The typed model: a system written once against [`Model`] over `SVector<f64, N>`, so the
//! integrators monomorphise and inline `f`. The registry and the command line see it through
//! the erased [`DynModel`](crate::DynModel) (`erased.rs`); its description is a
//! [`ModelInfo`] (`info.rs`).

use nalgebra::SVector;

use crate::error::ModelError;
use crate::info::{ModelInfo, PlanarPath, SamplingBox, StateDomain};
use crate::params::Params;

/// A state model `ẋ = f(t, x, u)`, `y = g(x, u)` with `N` states and `M` inputs.
///
/// Implement this for each system of the chapter; register it with [`ModelSpec::of`](crate::ModelSpec::of).
/// Optional capabilities return `None` or do nothing by default.
pub trait Model<const N: usize, const M: usize>: Clone + Send + Sync + 'static {
    /// Names, symbols and parameters of the model.
    const INFO: ModelInfo;

    /// The state components that draw the model's path in the plane, for vehicles seen from
    /// above; `None` for the others.
    const PATH: Option<PlanarPath> = None;

    /// Builds the model from validated parameters (in [`ModelInfo::params`] order) and the
    /// index of a variant. Parameter *combinations* that make no sense are refused here.
    fn new(params: &Params, variant: usize) -> Result<Self, ModelError>;

    /// The vector field `ẋ = f(t, x, u)`, or the map `x(k+1)` of a discrete model.
    fn f(&self, t: f64, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;

    /// The output `y = g(x, u)`, one entry per [`ModelInfo::outputs`].
    fn output(&self, x: &SVector<f64, N>, u: &SVector<f64, M>, y: &mut [f64]);

    /// The energy named by [`ModelInfo::energy`].
    fn energy(&self, _x: &SVector<f64, N>) -> Option<f64> {
        None
    }

    /// The energy against which drift is measured (a characteristic energy of the system,
    /// independent of the state so that drifts of different runs compare).
    fn energy_scale(&self) -> f64 {
        1.0
    }

    /// Refuses states outside the model's domain (a non-positive chamber length, a negative
    /// height). Finite-ness is checked before this is called.
    fn check_state(&self, _x: &SVector<f64, N>) -> Result<(), StateDomain> {
        Ok(())
    }

    /// The box of states and inputs the formula checks sample from (superposition, variant
    /// agreement, one-step error): states in [−2, 2], inputs in [−1, 1] unless the model's
    /// domain or scales call for others.
    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(-2.0, 2.0); N],
            inputs: vec![(-1.0, 1.0); M],
        }
    }

    /// The states are counts (a rabbit farm's couples): samples are drawn as whole numbers.
    fn whole_states(&self) -> bool {
        false
    }
}
