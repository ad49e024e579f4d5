//! The second-order system, seed exercise 1.2.
//!
//! `ÿ + a₁ẏ + a₀y = bu`. With `x = (y, ẏ)` the book gives, component by component and then in
//! matrix form,
//!
//! ```text
//! ẋ₁ = x₂                          ẋ = ⎛ 0    1  ⎞ x + ⎛0⎞ u,   y = (1 0) x
//! ẋ₂ = −a₁x₂ − a₀x₁ + bu               ⎝−a₀  −a₁ ⎠     ⎝b⎠
//! ```
//!
//! Both printed forms are variants, so the harness checks that they agree. The harness reads
//! `y` in metres and `u` as a dimensionless command (`b` carries the unit m/s²): the Rapier
//! scene is a unit mass on a rail with the spring `a₀`, the damper `a₁` and the force `bu`.
//!
//! With `a₁ = 0` and `u = 0` the energy per unit mass `E = ½ẏ² + ½a₀y²` is constant; with
//! damping there is no invariant and the model reports no energy.

use nalgebra::{Matrix2, SVector, Vector1, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<SecondOrder, 2, 1>();

/// `ÿ + a₁ẏ + a₀y = bu` of exercise 1.2, state `(y, ẏ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrder {
    /// Stiffness per unit mass, 1/s².
    pub a0: f64,
    /// Damping per unit mass, 1/s.
    pub a1: f64,
    /// Input gain, m/s².
    pub b: f64,
    /// The matrix form (`A·x + B·u`) instead of the component form.
    pub matrix_form: bool,
}

impl SecondOrder {
    /// From validated parameters, component form.
    pub fn from_params(p: &Params) -> Self {
        SecondOrder {
            a0: p.get("a0"),
            a1: p.get("a1"),
            b: p.get("b"),
            matrix_form: false,
        }
    }

    /// The book's `A`.
    pub fn a_matrix(&self) -> Matrix2<f64> {
        Matrix2::new(0.0, 1.0, -self.a0, -self.a1)
    }

    /// The book's `B`.
    pub fn b_matrix(&self) -> Vector2<f64> {
        Vector2::new(0.0, self.b)
    }

    /// `E = ½ẏ² + ½a₀y²` per unit mass, an invariant when `a₁ = 0` and `u = 0`.
    pub fn oscillator_energy(&self, y: f64, ydot: f64) -> f64 {
        0.5 * ydot * ydot + 0.5 * self.a0 * y * y
    }

    /// True when `E` is an invariant and an energy: no damping, a restoring spring.
    pub fn is_conservative(&self) -> bool {
        self.a1 == 0.0 && self.a0 > 0.0
    }
}

impl Model<2, 1> for SecondOrder {
    const INFO: ModelInfo = ModelInfo {
        id: "second-order",
        exercise: "1.2",
        title: "Second-order system",
        kind: Kind::Continuous,
        states: &[Var::new("y", "y", "m"), Var::new("ydot", "ẏ", "m/s")],
        inputs: &[Var::new("u", "u", "1")],
        outputs: &[Var::new("y", "y", "m")],
        params: &[
            ParamSpec {
                name: "a0",
                symbol: "a₀",
                unit: "1/s^2",
                default: 4.0,
                domain: Domain::Any,
                doc: "stiffness per unit mass; 4 s⁻², a natural frequency of 2 rad/s (period π s)",
            },
            ParamSpec {
                name: "a1",
                symbol: "a₁",
                unit: "1/s",
                default: 0.4,
                domain: Domain::Any,
                doc: "damping per unit mass; 0.4 s⁻¹, a damping ratio a₁/(2√a₀) = 0.1",
            },
            ParamSpec {
                name: "b",
                symbol: "b",
                unit: "m/s^2",
                default: 4.0,
                domain: Domain::Any,
                doc: "input gain; 4 m/s², a static gain b/a₀ of 1 m per unit input",
            },
        ],
        variants: &[
            VariantSpec {
                name: "as-printed",
                doc: "ẋ₁ = x₂, ẋ₂ = −a₁x₂ − a₀x₁ + bu, as printed",
            },
            VariantSpec {
                name: "matrix",
                doc: "ẋ = A·x + B·u with the printed A = (0 1; −a₀ −a₁), B = (0; b)",
            },
        ],
        positions: &[0],
        separable: false,
        energy: Some("E"),
        linear_per_book: Some(true),
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(SecondOrder {
            matrix_form: variant == 1,
            ..Self::from_params(params)
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        if self.matrix_form {
            self.a_matrix() * x + self.b_matrix() * u[0]
        } else {
            Vector2::new(x[1], -self.a1 * x[1] - self.a0 * x[0] + self.b * u[0])
        }
    }

    fn output(&self, x: &Vector2<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = x[0];
    }

    fn energy(&self, x: &SVector<f64, 2>) -> Option<f64> {
        self.is_conservative()
            .then(|| self.oscillator_energy(x[0], x[1]))
    }

    /// `½a₀·(1 m)²`: the energy of a unit displacement (the default state starts there). Used
    /// only where [`SecondOrder::energy`] exists, so `a₀ > 0`.
    fn energy_scale(&self) -> f64 {
        0.5 * self.a0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn model(matrix_form: bool) -> SecondOrder {
        SecondOrder {
            a0: 4.0,
            a1: 0.4,
            b: 2.5,
            matrix_form,
        }
    }

    #[test]
    fn f_matches_the_book_by_hand() {
        // y = 0.5, ẏ = −1, u = 2: ÿ = −0.4·(−1) − 4·0.5 + 2.5·2 = 0.4 − 2 + 5 = 3.4
        for matrix_form in [false, true] {
            let dx = model(matrix_form).f(0.0, &Vector2::new(0.5, -1.0), &Vector1::new(2.0));
            assert_eq!(dx[0], -1.0);
            assert_relative_eq!(dx[1], 3.4, max_relative = 1e-15);
        }
    }

    #[test]
    fn energy_only_without_damping() {
        assert_eq!(model(false).energy(&Vector2::new(1.0, 0.0)), None);
        let undamped = SecondOrder {
            a1: 0.0,
            ..model(false)
        };
        assert_eq!(undamped.energy(&Vector2::new(1.0, 2.0)), Some(2.0 + 2.0));
    }
}
