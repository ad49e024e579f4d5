//! The system abstraction: what a model is called, what its state, inputs, outputs and
//! parameters are (in the book's order and symbols), and its vector field.
//!
//! A model is written once against the typed trait [`Model`] over `SVector<f64, N>` (so the
//! integrators monomorphise and inline `f`), and seen by the registry and the command line
//! through the erased trait [`DynModel`] over slices.

use nalgebra::SVector;

use crate::error::ModelError;
use crate::integrate::{FixedStep, Method};
use crate::num::Num;
use crate::params::Params;
use crate::reference::{Reference, Tolerance};
use crate::stepper::Stepper;

/// Continuous time (`ẋ = f(t, x, u)`) or discrete time (`x(k+1) = f(k, x(k), u(k))`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Continuous,
    Discrete,
}

/// One named component of a state, input or output vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Var {
    /// ASCII name used on the command line and in JSON (`q`, `qdot`, `theta`).
    pub name: &'static str,
    /// The book's symbol (`q̇`, `θ`).
    pub symbol: &'static str,
    /// SI unit (`rad`, `m/s`, `1` for dimensionless).
    pub unit: &'static str,
    /// The component's natural size, in [`Var::unit`], where the book gives one: the scale
    /// the accuracy verdict divides this component's error by. `None`: the scale is taken from
    /// the reference trajectory (its range over the run).
    pub scale: Option<f64>,
}

impl Var {
    /// A component with its ASCII name, the book's symbol and its SI unit.
    pub const fn new(name: &'static str, symbol: &'static str, unit: &'static str) -> Self {
        Var {
            name,
            symbol,
            unit,
            scale: None,
        }
    }

    /// The same component with a declared scale (in its unit), for the accuracy verdict.
    pub const fn with_scale(self, scale: f64) -> Self {
        Var {
            scale: Some(scale),
            ..self
        }
    }
}

/// The values a parameter may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Domain {
    /// Strictly positive (masses, lengths, inertias, resistances).
    Positive,
    /// Zero or positive (friction coefficients, gravity).
    NonNegative,
    /// Any finite number.
    Any,
    /// Any finite number or −∞: an entry of a max-plus matrix, where −∞ is the neutral
    /// element ε of ⊕ = max (no arc; exercise 1.19).
    MaxPlus,
}

impl Domain {
    /// `Ok` when `value` lies in the domain, else what is allowed, in words.
    pub fn check(self, value: f64) -> Result<(), &'static str> {
        match self {
            Domain::Positive if value <= 0.0 => Err("must be > 0"),
            Domain::NonNegative if value < 0.0 => Err("must be >= 0"),
            Domain::MaxPlus if !(value.is_finite() || self.admits_non_finite(value)) => {
                Err("must be a finite number or -inf (the max-plus ε)")
            }
            _ => Ok(()),
        }
    }

    /// Whether a non-finite `value` belongs to the domain: only −∞, and only for
    /// [`Domain::MaxPlus`]. Every other parameter must be finite.
    pub fn admits_non_finite(self, value: f64) -> bool {
        self == Domain::MaxPlus && value == f64::NEG_INFINITY
    }
}

/// A parameter in the book's symbol, with its default and the reason for that default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// ASCII name (`m`, `l` for ℓ, `J_M`, `K_phi`); case matters.
    pub name: &'static str,
    /// The book's symbol.
    pub symbol: &'static str,
    pub unit: &'static str,
    pub default: f64,
    pub domain: Domain,
    /// What it is and where the default comes from.
    pub doc: &'static str,
}

/// How far a parameter may lie from its default, as a factor either way: 10¹². Wide enough for
/// the scenarios built to blow up (`tests/blow-ups`, a mass of 10⁻¹² × its default), narrow
/// enough to refuse a subnormal mass (`m = 1e-320` froze the engine for 60 s) or a length of
/// 10²⁰⁰ (NaN).
pub const PARAM_SPAN: f64 = 1e12;

impl ParamSpec {
    /// The magnitudes a value may take, `(lo, hi)`: within [`PARAM_SPAN`] of the default either
    /// way (of 1 when the default is 0); zero where the domain admits it is always allowed, and
    /// −∞ in a max-plus matrix.
    pub fn range(&self) -> (f64, f64) {
        let scale = if self.default == 0.0 || !self.default.is_finite() {
            1.0
        } else {
            self.default.abs()
        };
        (scale / PARAM_SPAN, scale * PARAM_SPAN)
    }

    /// `Ok` when the magnitude of a finite, in-domain `value` is within [`ParamSpec::range`].
    pub fn check_range(&self, value: f64) -> Result<(), String> {
        let (lo, hi) = self.range();
        let m = value.abs();
        if value == 0.0 || !value.is_finite() || (lo..=hi).contains(&m) {
            return Ok(());
        }
        let sign = match self.domain {
            Domain::Positive | Domain::NonNegative => "",
            Domain::Any | Domain::MaxPlus => "±",
        };
        Err(format!(
            "outside the physical range {sign}{lo:e} … {sign}{hi:e} (10^±12 × the default {}{})",
            Num(self.default),
            if self.unit.is_empty() || self.unit == "1" {
                String::new()
            } else {
                format!(" {}", self.unit)
            }
        ))
    }
}

/// An alternative way of computing `f`: the formula as printed, an independent derivation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VariantSpec {
    pub name: &'static str,
    pub doc: &'static str,
}

/// Everything about a model that does not depend on its parameter values.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// Kebab-case id (`pendulum`, `cart-pole`).
    pub id: &'static str,
    /// Seed exercise number (`1.4`) or section (`§1.3`).
    pub exercise: &'static str,
    pub title: &'static str,
    pub kind: Kind,
    pub states: &'static [Var],
    pub inputs: &'static [Var],
    pub outputs: &'static [Var],
    pub params: &'static [ParamSpec],
    /// Ways to compute `f`; the first is the default one.
    pub variants: &'static [VariantSpec],
    /// Indices of the state components that semi-implicit Euler updates *after* the others,
    /// with the freshly updated ones (the positions of a mechanical system, updated with the new
    /// velocities, as a physics engine does). Empty: semi-implicit Euler is explicit Euler.
    pub positions: &'static [usize],
    /// `f` of the positions depends only on the other components and `f` of the others only
    /// on the positions (a separable Hamiltonian system): Störmer–Verlet applies.
    pub separable: bool,
    /// Name of the energy the model exposes (`E_m`, `H`), if any.
    pub energy: Option<&'static str>,
    /// What the book says of linearity, where it says anything (exercises 1.3, 1.14, 1.15);
    /// the harness's superposition test is reported beside it.
    pub linear_per_book: Option<bool>,
}

impl ModelInfo {
    /// Number of state components.
    pub fn n(&self) -> usize {
        self.states.len()
    }

    /// Number of inputs.
    pub fn m(&self) -> usize {
        self.inputs.len()
    }

    /// Index of a variant by name.
    pub fn variant(&self, name: &str) -> Result<usize, ModelError> {
        self.variants
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| ModelError::UnknownVariant {
                system: self.id,
                name: name.to_string(),
                allowed: names(self.variants.iter().map(|v| v.name)),
            })
    }

    /// Checks that `x` has one entry per state component and that every entry is finite.
    pub fn check_state_vector(&self, x: &[f64]) -> Result<(), ModelError> {
        check_vector(self.id, "state", self.states, x)
    }

    /// Checks that `u` has one entry per input and that every entry is finite.
    pub fn check_input_vector(&self, u: &[f64]) -> Result<(), ModelError> {
        check_vector(self.id, "input", self.inputs, u)
    }
}

fn check_vector(
    system: &'static str,
    field: &'static str,
    vars: &[Var],
    v: &[f64],
) -> Result<(), ModelError> {
    if v.len() != vars.len() {
        return Err(ModelError::WrongLength {
            system,
            field,
            expected: vars.len(),
            got: v.len(),
            names: names(vars.iter().map(|v| v.name)),
        });
    }
    for (var, &value) in vars.iter().zip(v) {
        if !value.is_finite() {
            return Err(ModelError::NonFinite {
                field: format!("{field} {}", var.name),
                value,
            });
        }
    }
    Ok(())
}

/// Comma-separated list, for error messages.
pub(crate) fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.collect::<Vec<_>>().join(", ")
}

/// Bounds `(lo, hi)` per state component and per input, for sampling.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplingBox {
    pub states: Vec<(f64, f64)>,
    pub inputs: Vec<(f64, f64)>,
}

/// A state component outside the model's domain, as found by [`Model::check_state`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateDomain {
    /// Index of the offending state component.
    pub component: usize,
    /// What is allowed, in words (`"must be > 0"`).
    pub allowed: &'static str,
}

/// The two state components that are a position in the plane (a vehicle's `x`, `y` seen from
/// above), so that a report can draw the path of both sides of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct PlanarPath {
    /// Index of the abscissa in the state vector.
    pub x: usize,
    /// Index of the ordinate in the state vector.
    pub y: usize,
}

/// A state model `ẋ = f(t, x, u)`, `y = g(x, u)` with `N` states and `M` inputs.
///
/// Implement this for each system of the chapter; register it with [`ModelSpec::of`].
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
