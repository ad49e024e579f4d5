//! The simple pendulum, seed exercise 1.4.
//!
//! A point mass `m` on a massless rod of length `ℓ`, angle `q` from the downward vertical,
//! driven by a torque `u` about its axis. The fundamental principle of dynamics gives
//! `−ℓmg·sin q + u = J·q̈` with `J = mℓ²`, so with `x = (q, q̇)`:
//!
//! ```text
//! d/dt (q, q̇) = (q̇, (u − ℓmg·sin q) / (mℓ²))
//! y = ℓ·sin q                      (algebraic distance of the mass to the vertical axis)
//! E_m = ½mℓ²q̇² + mgℓ(1 − cos q)    (constant when u = 0)
//! ```

use nalgebra::{SVector, Vector1, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Pendulum, 2, 1>();

/// The simple pendulum of exercise 1.4, state `(q, q̇)`, input torque `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Mass of the bob, kg.
    pub m: f64,
    /// Length of the rod, m.
    pub l: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

/// Parameters shared by the two pendulum models (exercises 1.4 and 1.8).
pub(crate) const PENDULUM_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "m",
        symbol: "m",
        unit: "kg",
        default: 1.0,
        domain: Domain::Positive,
        doc: "mass of the bob; 1 kg, a unit pendulum",
    },
    ParamSpec {
        name: "l",
        symbol: "ℓ",
        unit: "m",
        default: 1.0,
        domain: Domain::Positive,
        doc: "length of the massless rod; 1 m (period ≈ 2 s)",
    },
    ParamSpec {
        name: "g",
        symbol: "g",
        unit: "m/s^2",
        default: 9.81,
        domain: Domain::Positive,
        doc: "gravitational acceleration; standard 9.81 m/s²",
    },
];

impl Pendulum {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        Pendulum {
            m: p.get("m"),
            l: p.get("l"),
            g: p.get("g"),
        }
    }

    /// `E_m = ½mℓ²q̇² + mgℓ(1 − cos q)`.
    pub fn mechanical_energy(&self, q: f64, qdot: f64) -> f64 {
        let Pendulum { m, l, g } = *self;
        0.5 * m * l * l * qdot * qdot + m * g * l * (1.0 - q.cos())
    }

    /// `mgℓ`, the energy scale of both pendulum models: the potential energy at q = π/2.
    pub fn energy_unit(&self) -> f64 {
        self.m * self.g * self.l
    }
}

impl Model<2, 1> for Pendulum {
    const INFO: ModelInfo = ModelInfo {
        id: "pendulum",
        exercise: "1.4",
        title: "Simple pendulum",
        kind: Kind::Continuous,
        states: &[Var::new("q", "q", "rad"), Var::new("qdot", "q̇", "rad/s")],
        inputs: &[Var::new("u", "u", "N*m")],
        outputs: &[Var::new("y", "y", "m")],
        params: PENDULUM_PARAMS,
        variants: &[VariantSpec {
            name: "book",
            doc: "q̈ = (u − ℓmg·sin q)/(mℓ²), as printed",
        }],
        positions: &[0],
        separable: true,
        energy: Some("E_m"),
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        let Pendulum { m, l, g } = *self;
        Vector2::new(x[1], (u[0] - l * m * g * x[0].sin()) / (m * l * l))
    }

    fn output(&self, x: &Vector2<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = self.l * x[0].sin();
    }

    fn energy(&self, x: &SVector<f64, 2>) -> Option<f64> {
        Some(self.mechanical_energy(x[0], x[1]))
    }

    fn energy_scale(&self) -> f64 {
        self.energy_unit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn f_matches_the_book_at_a_hand_computed_state() {
        // m = 2, ℓ = 1.5, g = 9.81, q = 1, q̇ = 0.5, u = 0.2:
        // q̈ = (0.2 − 1.5·2·9.81·sin 1)/(2·2.25) = (0.2 − 24.764637...)/4.5
        let p = Pendulum {
            m: 2.0,
            l: 1.5,
            g: 9.81,
        };
        let dx = p.f(0.0, &Vector2::new(1.0, 0.5), &Vector1::new(0.2));
        let expected = (0.2 - 1.5 * 2.0 * 9.81 * 0.841_470_984_807_896_5) / 4.5;
        assert_eq!(dx[0], 0.5);
        assert_relative_eq!(dx[1], expected, max_relative = 1e-15);
    }

    #[test]
    fn energy_is_zero_at_rest_at_the_bottom() {
        let p = Pendulum {
            m: 1.0,
            l: 1.0,
            g: 9.81,
        };
        assert_eq!(p.mechanical_energy(0.0, 0.0), 0.0);
        assert_relative_eq!(p.mechanical_energy(std::f64::consts::PI, 0.0), 2.0 * 9.81);
    }
}
