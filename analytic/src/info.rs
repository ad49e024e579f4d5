//! What a model is called and what its state, inputs, outputs and parameters are, in the
//! book's order and symbols: the descriptions ([`ModelInfo`], [`Var`], [`Domain`]) that do not
//! depend on parameter values, shared by the typed [`Model`](crate::Model) and its erased view
//! [`DynModel`](crate::DynModel).

use crate::error::ModelError;
use crate::num::Num;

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

/// A state component outside the model's domain, as found by [`Model::check_state`](crate::Model::check_state).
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
