//! The inverted rod pendulum under the high-gain loop `u = K(a − ẍ)`, seed exercise 1.6
//! (question 2).
//!
//! The dynamic model of exercise 1.5 driven by the proportional control `u = K(a − ẍ)`, `ẍ`
//! measured by an accelerometer, `a` the new input: "if `K` is sufficiently large, … `ẍ = a`",
//! and the loop behaves like the kinematic model. The loop is algebraic (`u` depends on `ẍ`,
//! which depends on `u`); solving `(M + m·sin²θ)ẍ = u − m·sin θ(ℓθ̇² − g·cos θ)` with
//! `u = K(a − ẍ)` gives
//!
//! ```text
//! ẍ = (K·a − m·sin θ·(ℓθ̇² − g·cos θ)) / (M + m·sin²θ + K)
//! u = K(a − ẍ)                          (the output: the force the loop applies)
//! θ̈ = (sin θ·((M + m)g − mℓθ̇²·cos θ) + cos θ·u) / (ℓ(M + m·sin²θ))     (exercise 1.5)
//! ```
//!
//! so `ẍ − a = −(M + m·sin²θ)·a/(M + m·sin²θ + K) + O(1/K)`: the divergence from the kinematic
//! model falls as `1/K`. The variant `newton-euler` appends the control law to the book's
//! Newton–Euler system of exercise 1.5 and solves the 5 × 5 system for `(ẍ, θ̈, R_x, R_y, u)`.

use nalgebra::{Matrix5, SVector, Vector1, Vector4, Vector5};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::systems::cart_pole::{self, CartPoleParams};

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<CartPoleHighGain, 4, 1>();

/// The cart-pole of exercise 1.5 in the loop `u = K(a − ẍ)`, state `(x, θ, ẋ, θ̇)`, input `a`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)] // the book's K
pub struct CartPoleHighGain {
    pub params: CartPoleParams,
    /// Loop gain, N per m/s².
    pub K: f64,
    /// Solve the 5 × 5 Newton–Euler system instead of the closed form.
    pub newton_euler: bool,
}

const PARAMS: &[ParamSpec] = &[
    cart_pole::PARAMS[0],
    cart_pole::PARAMS[1],
    cart_pole::PARAMS[2],
    cart_pole::PARAMS[3],
    ParamSpec {
        name: "K",
        symbol: "K",
        unit: "N*s^2/m",
        default: 1000.0,
        domain: Domain::Positive,
        doc: "loop gain; 1000 N per m/s², about 170·(M + m): \"very large\" as the book asks",
    },
];

impl CartPoleHighGain {
    /// `(ẍ, θ̈, u)` of the closed loop.
    #[inline]
    pub fn closed_loop(&self, theta: f64, thetadot: f64, a: f64) -> (f64, f64, f64) {
        let CartPoleParams { M, m, l, g } = self.params;
        let s = theta.sin();
        let c = theta.cos();
        let xddot =
            (self.K * a - m * s * (l * thetadot * thetadot - g * c)) / (M + m * s * s + self.K);
        let u = self.K * (a - xddot);
        let (_, thetaddot) = self.params.closed_form(theta, thetadot, u);
        (xddot, thetaddot, u)
    }

    /// `(ẍ, θ̈, u)` from the 5 × 5 Newton–Euler system.
    fn newton_euler(&self, theta: f64, thetadot: f64, a: f64) -> (f64, f64, f64) {
        // Exercise 1.5's system with u moved to the left (unknown) and the row u + Kẍ = Ka.
        let (a4, b4) = self.params.newton_euler_system(theta, thetadot, 0.0);
        let mut m5 = Matrix5::zeros();
        m5.fixed_view_mut::<4, 4>(0, 0).copy_from(&a4);
        m5[(0, 4)] = -1.0;
        m5[(4, 0)] = self.K;
        m5[(4, 4)] = 1.0;
        let b5 = Vector5::new(b4[0], b4[1], b4[2], b4[3], self.K * a);
        // Nonsingular for positive M, m, ℓ, K; a non-finite result is caught as divergence.
        let sol = m5.lu().solve(&b5).unwrap_or(Vector5::repeat(f64::NAN));
        (sol[0], sol[1], sol[4])
    }

    fn evaluate(&self, x: &Vector4<f64>, a: f64) -> (f64, f64, f64) {
        if self.newton_euler {
            self.newton_euler(x[1], x[3], a)
        } else {
            self.closed_loop(x[1], x[3], a)
        }
    }
}

impl Model<4, 1> for CartPoleHighGain {
    const INFO: ModelInfo = ModelInfo {
        id: "cart-pole-high-gain",
        exercise: "1.6",
        title: "Inverted rod pendulum in the high-gain loop u = K(a − ẍ)",
        kind: Kind::Continuous,
        states: cart_pole::STATES,
        inputs: &[Var::new("a", "a", "m/s^2")],
        outputs: &[Var::new("u", "u", "N")],
        params: PARAMS,
        variants: &[
            VariantSpec {
                name: "solved-loop",
                doc: "ẍ = (Ka − m·sin θ(ℓθ̇² − g·cos θ))/(M + m·sin²θ + K), u = K(a − ẍ) into 1.5",
            },
            VariantSpec {
                name: "newton-euler",
                doc: "1.5's Newton–Euler system plus the row u + Kẍ = Ka, 5 × 5, solved by LU",
            },
        ],
        positions: &[0, 1],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(CartPoleHighGain {
            params: CartPoleParams::from_params(params),
            K: params.get("K"),
            newton_euler: variant == 1,
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, a: &Vector1<f64>) -> Vector4<f64> {
        let (xddot, thetaddot, _) = self.evaluate(x, a[0]);
        Vector4::new(x[2], x[3], xddot, thetaddot)
    }

    fn output(&self, x: &SVector<f64, 4>, a: &Vector1<f64>, y: &mut [f64]) {
        y[0] = self.evaluate(x, a[0]).2;
    }

    fn sampling_box(&self) -> SamplingBox {
        let g = self.params.g;
        self.params.sampling_box((-2.0 * g, 2.0 * g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn model(k: f64) -> CartPoleHighGain {
        CartPoleHighGain {
            params: CartPoleParams {
                M: 5.0,
                m: 1.0,
                l: 1.0,
                g: 9.81,
            },
            K: k,
            newton_euler: false,
        }
    }

    #[test]
    fn the_loop_holds_and_xddot_tends_to_a() {
        let (theta, thetadot, a) = (0.4, 1.5, 2.0);
        let mut previous = f64::INFINITY;
        for k in [10.0, 100.0, 1000.0, 10000.0] {
            let hg = model(k);
            let (xddot, thetaddot, u) = hg.closed_loop(theta, thetadot, a);
            assert_relative_eq!(u, k * (a - xddot), max_relative = 1e-14);
            // The dynamic model driven by that u reproduces ẍ, and θ̈ = (g·sin θ + ẍ·cos θ)/ℓ.
            let (xd, td) = hg.params.closed_form(theta, thetadot, u);
            assert_relative_eq!(xd, xddot, max_relative = 1e-12);
            assert_relative_eq!(td, thetaddot, max_relative = 1e-12);
            assert_relative_eq!(
                thetaddot,
                (9.81 * theta.sin() + xddot * theta.cos()) / 1.0,
                max_relative = 1e-12
            );
            let gap = (xddot - a).abs();
            assert!(gap < previous / 5.0, "K = {k}: |ẍ − a| = {gap}");
            previous = gap;
        }
    }

    #[test]
    fn newton_euler_variant_agrees() {
        let closed = model(300.0);
        let ne = CartPoleHighGain {
            newton_euler: true,
            ..closed
        };
        let x = Vector4::new(0.0, -2.2, 0.3, 0.7);
        let a = Vector1::new(-1.5);
        let (fc, fn_) = (closed.f(0.0, &x, &a), ne.f(0.0, &x, &a));
        for i in 0..4 {
            assert_relative_eq!(fc[i], fn_[i], max_relative = 1e-12);
        }
    }
}
