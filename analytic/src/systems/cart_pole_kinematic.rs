//! The kinematic model of the inverted rod pendulum, seed exercise 1.6 (question 1).
//!
//! Taking the carriage's acceleration `a = ẍ` as the input instead of the force `u`: isolating
//! `u = m·sin θ·(ℓθ̇² − g·cos θ) + (M + m·sin²θ)·a` from the dynamic model (exercise 1.5) and
//! substituting it into its `θ̈` gives
//!
//! ```text
//! d/dt (x, θ, ẋ, θ̇) = (ẋ, θ̇, a, (g·sin θ + a·cos θ)/ℓ)
//! ```
//!
//! which no longer involves the masses `M` and `m` (the book: `ℓθ̈ = a·cos θ + g·sin θ`, the
//! carriage's acceleration that turns the rod plus the fall of the tip). The unit tests check the
//! substitution for several masses.

use nalgebra::{Vector1, Vector4};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Kind, ModelInfo, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::systems::cart_pole::{self, CartPoleParams};

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<CartPoleKinematic, 4, 1>();

/// The kinematic cart-pole of exercise 1.6, state `(x, θ, ẋ, θ̇)`, input `a = ẍ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartPoleKinematic {
    /// Length of the rod, m.
    pub l: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

impl CartPoleKinematic {
    /// `θ̈ = (g·sin θ + a·cos θ)/ℓ`.
    #[inline]
    pub fn thetaddot(&self, theta: f64, a: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        (self.g * s + a * c) / self.l
    }
}

impl Model<4, 1> for CartPoleKinematic {
    const INFO: ModelInfo = ModelInfo {
        id: "cart-pole-kinematic",
        exercise: "1.6",
        title: "Inverted rod pendulum (kinematic model)",
        kind: Kind::Continuous,
        states: cart_pole::STATES,
        inputs: &[Var::new("a", "a", "m/s^2")],
        outputs: &[],
        // ℓ and g only: the masses drop out.
        params: cart_pole::PARAMS.split_at(2).1,
        variants: &[VariantSpec {
            name: "as-printed",
            doc: "ẍ = a, θ̈ = g·sin θ/ℓ + cos θ·a/ℓ, as printed",
        }],
        positions: &[0, 1],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(CartPoleKinematic {
            l: params.get("l"),
            g: params.get("g"),
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, a: &Vector1<f64>) -> Vector4<f64> {
        Vector4::new(x[2], x[3], a[0], self.thetaddot(x[1], a[0]))
    }

    fn output(&self, _x: &Vector4<f64>, _a: &Vector1<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        let CartPoleKinematic { g, .. } = *self;
        CartPoleParams {
            M: 1.0,
            m: 1.0,
            l: self.l,
            g,
        }
        .sampling_box((-2.0 * g, 2.0 * g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn substituting_the_force_into_the_dynamic_model_gives_the_kinematic_one() {
        let kinematic = CartPoleKinematic { l: 0.8, g: 9.81 };
        for (big_m, m) in [(5.0, 1.0), (0.3, 7.0), (100.0, 0.01)] {
            let dynamic = CartPoleParams {
                M: big_m,
                m,
                l: 0.8,
                g: 9.81,
            };
            for (theta, thetadot, a) in [(0.3, -1.0, 2.0), (2.9, 4.0, -7.5), (-1.2, 0.0, 0.0)] {
                let (s, c) = f64::sin_cos(theta);
                let u = m * s * (dynamic.l * thetadot * thetadot - dynamic.g * c)
                    + (big_m + m * s * s) * a;
                let (xddot, thetaddot) = dynamic.closed_form(theta, thetadot, u);
                assert_relative_eq!(xddot, a, epsilon = 1e-12);
                assert_relative_eq!(thetaddot, kinematic.thetaddot(theta, a), epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn f_by_hand() {
        // θ = π/6, a = 2: θ̈ = (9.81·0.5 + 2·cos(π/6))/0.8
        let k = CartPoleKinematic { l: 0.8, g: 9.81 };
        let dx = k.f(
            0.0,
            &Vector4::new(1.0, std::f64::consts::FRAC_PI_6, -0.5, 0.25),
            &Vector1::new(2.0),
        );
        assert_eq!((dx[0], dx[1], dx[2]), (-0.5, 0.25, 2.0));
        let expected = (9.81 * 0.5 + 2.0 * 3f64.sqrt() / 2.0) / 0.8;
        assert_relative_eq!(dx[3], expected, max_relative = 1e-15);
    }
}
