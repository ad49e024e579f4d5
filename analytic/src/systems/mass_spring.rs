//! The mass-spring system, seed exercise 1.3.
//!
//! Two carriages on a horizontal rail: carriage 1 (mass `m₁`) is tied to the wall by spring
//! `k₁` and to carriage 2 (mass `m₂`) by spring `k₂`; each feels the viscous friction `−α·q̇ᵢ`;
//! the force `u` pushes carriage 2; `qᵢ` is the deviation of carriage `i` from its equilibrium.
//! The fundamental principle of dynamics gives
//!
//! ```text
//! −k₁q₁ − αq̇₁ + k₂(q₂ − q₁) = m₁q̈₁
//! u − αq̇₂ − k₂(q₂ − q₁)     = m₂q̈₂
//! ```
//!
//! so with `x = (q₁, q₂, q̇₁, q̇₂)` and output `q₁`:
//!
//! ```text
//!      ⎛    0          0       1      0   ⎞     ⎛ 0  ⎞
//! ẋ =  ⎜    0          0       0      1   ⎟ x + ⎜ 0  ⎟ u,    q₁ = (1 0 0 0) x
//!      ⎜−(k₁+k₂)/m₁  k₂/m₁  −α/m₁    0   ⎟     ⎜ 0  ⎟
//!      ⎝  k₂/m₂     −k₂/m₂    0    −α/m₂ ⎠     ⎝1/m₂⎠
//! ```
//!
//! The book's answer to "is it linear?" is yes; the harness's superposition test says the same.
//! Both printed forms (components, matrices) are variants. With `α = 0` and `u = 0` the energy
//! `E = ½m₁q̇₁² + ½m₂q̇₂² + ½k₁q₁² + ½k₂(q₂ − q₁)²` is constant; with friction the model
//! reports no energy.

use nalgebra::{Matrix4, SVector, Vector1, Vector4};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<MassSpring, 4, 1>();

/// The two carriages of exercise 1.3, state `(q₁, q₂, q̇₁, q̇₂)`, force `u` on carriage 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSpring {
    pub m1: f64,
    pub m2: f64,
    pub k1: f64,
    pub k2: f64,
    pub alpha: f64,
    /// The matrix form (`A·x + B·u`) instead of the component form.
    pub matrix_form: bool,
}

impl MassSpring {
    /// From validated parameters, component form.
    pub fn from_params(p: &Params) -> Self {
        MassSpring {
            m1: p.get("m1"),
            m2: p.get("m2"),
            k1: p.get("k1"),
            k2: p.get("k2"),
            alpha: p.get("alpha"),
            matrix_form: false,
        }
    }

    /// The book's `A`.
    pub fn a_matrix(&self) -> Matrix4<f64> {
        let MassSpring {
            m1,
            m2,
            k1,
            k2,
            alpha,
            ..
        } = *self;
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -(k1 + k2) / m1, k2 / m1, -alpha / m1, 0.0,
            k2 / m2, -k2 / m2, 0.0, -alpha / m2,
        );
        a
    }

    /// The book's `B`.
    pub fn b_matrix(&self) -> Vector4<f64> {
        Vector4::new(0.0, 0.0, 0.0, 1.0 / self.m2)
    }

    /// `E = ½m₁q̇₁² + ½m₂q̇₂² + ½k₁q₁² + ½k₂(q₂ − q₁)²`, whatever `α`.
    pub fn stored_energy(&self, x: &Vector4<f64>) -> f64 {
        let stretch = x[1] - x[0];
        0.5 * (self.m1 * x[2] * x[2]
            + self.m2 * x[3] * x[3]
            + self.k1 * x[0] * x[0]
            + self.k2 * stretch * stretch)
    }
}

const MASS: &str = "kg";
const STIFFNESS: &str = "N/m";

impl Model<4, 1> for MassSpring {
    const INFO: ModelInfo = ModelInfo {
        id: "mass-spring",
        exercise: "1.3",
        title: "Mass-spring system",
        kind: Kind::Continuous,
        states: &[
            Var::new("q1", "q₁", "m"),
            Var::new("q2", "q₂", "m"),
            Var::new("q1dot", "q̇₁", "m/s"),
            Var::new("q2dot", "q̇₂", "m/s"),
        ],
        inputs: &[Var::new("u", "u", "N")],
        outputs: &[Var::new("q1", "q₁", "m")],
        params: &[
            ParamSpec {
                name: "m1",
                symbol: "m₁",
                unit: MASS,
                default: 1.0,
                domain: Domain::Positive,
                doc: "mass of carriage 1; 1 kg, a lab-bench carriage",
            },
            ParamSpec {
                name: "m2",
                symbol: "m₂",
                unit: MASS,
                default: 0.5,
                domain: Domain::Positive,
                doc: "mass of carriage 2; 0.5 kg (unlike m₁, so that a swapped index shows)",
            },
            ParamSpec {
                name: "k1",
                symbol: "k₁",
                unit: STIFFNESS,
                default: 10.0,
                domain: Domain::Positive,
                doc: "stiffness of the wall spring; 10 N/m (normal modes at 2.2 and 4.5 rad/s)",
            },
            ParamSpec {
                name: "k2",
                symbol: "k₂",
                unit: STIFFNESS,
                default: 5.0,
                domain: Domain::Positive,
                doc: "stiffness of the spring between the carriages; 5 N/m",
            },
            ParamSpec {
                name: "alpha",
                symbol: "α",
                unit: "N*s/m",
                default: 0.2,
                domain: Domain::NonNegative,
                doc: "viscous friction of each carriage; 0.2 N·s/m, damping ratios of ~5 %",
            },
        ],
        variants: &[
            VariantSpec {
                name: "as-printed",
                doc: "q̈₁ = (−(k₁+k₂)q₁ + k₂q₂ − αq̇₁)/m₁, q̈₂ = (k₂q₁ − k₂q₂ − αq̇₂ + u)/m₂, as printed",
            },
            VariantSpec {
                name: "matrix",
                doc: "ẋ = A·x + B·u with the printed 4 × 4 A and B = (0, 0, 0, 1/m₂)",
            },
        ],
        positions: &[0, 1],
        separable: false,
        energy: Some("E"),
        linear_per_book: Some(true),
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(MassSpring {
            matrix_form: variant == 1,
            ..Self::from_params(params)
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, u: &Vector1<f64>) -> Vector4<f64> {
        if self.matrix_form {
            return self.a_matrix() * x + self.b_matrix() * u[0];
        }
        let MassSpring {
            m1,
            m2,
            k1,
            k2,
            alpha,
            ..
        } = *self;
        let (q1, q2, q1dot, q2dot) = (x[0], x[1], x[2], x[3]);
        Vector4::new(
            q1dot,
            q2dot,
            (-(k1 + k2) * q1 + k2 * q2 - alpha * q1dot) / m1,
            (k2 * q1 - k2 * q2 - alpha * q2dot + u[0]) / m2,
        )
    }

    fn output(&self, x: &Vector4<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = x[0];
    }

    fn energy(&self, x: &SVector<f64, 4>) -> Option<f64> {
        (self.alpha == 0.0).then(|| self.stored_energy(x))
    }

    /// `½k₁·(1 m)²`: the energy of a unit deflection of the wall spring.
    fn energy_scale(&self) -> f64 {
        0.5 * self.k1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn f_matches_the_equations_of_motion_by_hand() {
        // m₁ = 2, m₂ = 0.5, k₁ = 10, k₂ = 4, α = 0.3; q = (0.1, −0.2), q̇ = (0.5, −1), u = 1.5:
        // m₁q̈₁ = −10·0.1 − 0.3·0.5 + 4·(−0.3) = −1 − 0.15 − 1.2 = −2.35  → q̈₁ = −1.175
        // m₂q̈₂ = 1.5 + 0.3 − 4·(−0.3) = 1.5 + 0.3 + 1.2 = 3.0            → q̈₂ = 6.0
        for matrix_form in [false, true] {
            let model = MassSpring {
                m1: 2.0,
                m2: 0.5,
                k1: 10.0,
                k2: 4.0,
                alpha: 0.3,
                matrix_form,
            };
            let dx = model.f(0.0, &Vector4::new(0.1, -0.2, 0.5, -1.0), &Vector1::new(1.5));
            assert_eq!((dx[0], dx[1]), (0.5, -1.0));
            assert_relative_eq!(dx[2], -1.175, max_relative = 1e-14);
            assert_relative_eq!(dx[3], 6.0, max_relative = 1e-14);
        }
    }
}
