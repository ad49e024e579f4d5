//! The inverted rod pendulum on a carriage (cart-pole), seed exercise 1.5.
//!
//! A carriage of mass `M` at `x` on a horizontal rail, pushed by the force `u`; a massless rod of
//! length `ℓ` hinged on it at `A`, at the angle `θ` from the upward vertical, with a point mass `m`
//! at its tip `B = (x − ℓ·sin θ, ℓ·cos θ)`; `R` is the force of the carriage on the rod. With
//! `v̇_B = (ẍ − ℓθ̈cos θ + ℓθ̇²sin θ, −ℓθ̈sin θ − ℓθ̇²cos θ)` the fundamental principle of
//! dynamics gives (i) `Mẍ = u − R_x`, (ii) `R_x = m(ẍ − ℓθ̈cos θ + ℓθ̇²sin θ)`,
//! (iii) `R_y − mg = −m(ℓθ̈sin θ + ℓθ̇²cos θ)`, (iv) `R_x cos θ + R_y sin θ = 0` (the rod has no
//! inertia), which the book writes as the linear system
//!
//! ```text
//! ⎛ M     0        1     0   ⎞ ⎛ ẍ  ⎞   ⎛ u              ⎞
//! ⎜−m   mℓ·cos θ   1     0   ⎟ ⎜ θ̈  ⎟ = ⎜ mℓθ̇²·sin θ     ⎟
//! ⎜ 0   mℓ·sin θ   0     1   ⎟ ⎜ R_x ⎟   ⎜ mg − mℓθ̇²·cos θ ⎟
//! ⎝ 0     0      cos θ sin θ ⎠ ⎝ R_y ⎠   ⎝ 0              ⎠
//! ```
//!
//! and solves in closed form (printed twice, in `(x, θ, ẋ, θ̇)` and in `x₁…x₄`, identically):
//!
//! ```text
//! ẍ = (−m·sin θ·(ℓθ̇² − g·cos θ) + u) / (M + m·sin²θ)
//! θ̈ = (sin θ·((M + m)g − mℓθ̇²·cos θ) + cos θ·u) / (ℓ(M + m·sin²θ))
//! ```
//!
//! The variant `newton-euler` solves the 4 × 4 system numerically at each evaluation (its
//! determinant is `−mℓ(M + m·sin²θ) ≠ 0`); the harness finds it equal to the closed form, which
//! is therefore the default, as printed. With `u = 0` the energy
//! `E = ½(M + m)ẋ² − mℓẋθ̇·cos θ + ½mℓ²θ̇² + mgℓ·cos θ` and the horizontal momentum
//! `p = (M + m)ẋ − mℓθ̇·cos θ` are constant.

use nalgebra::{Matrix4, SVector, Vector1, Vector4};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<CartPole, 4, 1>();

/// The mechanical parameters of the cart-pole (exercises 1.5 and 1.6).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)] // the book's symbols: M (carriage) is not m (tip mass)
pub struct CartPoleParams {
    /// Mass of the carriage, kg.
    pub M: f64,
    /// Point mass at the tip of the rod, kg.
    pub m: f64,
    /// Length of the rod, m.
    pub l: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
}

/// The state components of every cart-pole model, in the book's order.
pub const STATES: &[Var] = &[
    Var::new("x", "x", "m"),
    Var::new("theta", "θ", "rad"),
    Var::new("xdot", "ẋ", "m/s"),
    Var::new("thetadot", "θ̇", "rad/s"),
];

/// `M`, `m`, `ℓ`, `g`: the author's simulation scripts use M = 5, m = 1, ℓ = 1, g = 9.81.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "M",
        symbol: "M",
        unit: "kg",
        default: 5.0,
        domain: Domain::Positive,
        doc: "mass of the carriage; 5 kg, as in the author's scripts",
    },
    ParamSpec {
        name: "m",
        symbol: "m",
        unit: "kg",
        default: 1.0,
        domain: Domain::Positive,
        doc: "point mass at the tip of the rod; 1 kg, as in the author's scripts",
    },
    ParamSpec {
        name: "l",
        symbol: "ℓ",
        unit: "m",
        default: 1.0,
        domain: Domain::Positive,
        doc: "length of the massless rod; 1 m, as in the author's scripts",
    },
    ParamSpec {
        name: "g",
        symbol: "g",
        unit: "m/s^2",
        default: 9.81,
        domain: Domain::Positive,
        doc: "gravitational acceleration; 9.81 m/s², as in the author's scripts",
    },
];

impl CartPoleParams {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        CartPoleParams {
            M: p.get("M"),
            m: p.get("m"),
            l: p.get("l"),
            g: p.get("g"),
        }
    }

    /// `(ẍ, θ̈)` in the book's closed form.
    #[inline]
    pub fn closed_form(&self, theta: f64, thetadot: f64, u: f64) -> (f64, f64) {
        let CartPoleParams { M, m, l, g } = *self;
        let (s, c) = theta.sin_cos();
        let den = M + m * s * s;
        let xddot = (-m * s * (l * thetadot * thetadot - g * c) + u) / den;
        let thetaddot = (s * ((M + m) * g - m * l * thetadot * thetadot * c) + c * u) / (l * den);
        (xddot, thetaddot)
    }

    /// `(ẍ, θ̈)` from the Newton–Euler system, solved by LU. Out of line, so that `f` of the
    /// closed form stays small enough to inline into the integrators (issue 8: it made the
    /// generic RK4 2× a hand-written one).
    #[inline(never)]
    pub fn newton_euler(&self, theta: f64, thetadot: f64, u: f64) -> (f64, f64) {
        let (a, b) = self.newton_euler_system(theta, thetadot, u);
        // Nonsingular for positive M, m, ℓ; a non-finite result is caught as divergence.
        let sol = a.lu().solve(&b).unwrap_or(Vector4::repeat(f64::NAN));
        (sol[0], sol[1])
    }

    /// The book's Newton–Euler matrix and right-hand side, unknowns `(ẍ, θ̈, R_x, R_y)`.
    pub fn newton_euler_system(
        &self,
        theta: f64,
        thetadot: f64,
        u: f64,
    ) -> (Matrix4<f64>, Vector4<f64>) {
        let CartPoleParams { M, m, l, g } = *self;
        let (s, c) = theta.sin_cos();
        #[rustfmt::skip]
        let a = Matrix4::new(
            M, 0.0, 1.0, 0.0,
            -m, m * l * c, 1.0, 0.0,
            0.0, m * l * s, 0.0, 1.0,
            0.0, 0.0, c, s,
        );
        let b = Vector4::new(
            u,
            m * l * thetadot * thetadot * s,
            m * g - m * l * thetadot * thetadot * c,
            0.0,
        );
        (a, b)
    }

    /// `E = ½(M + m)ẋ² − mℓẋθ̇·cos θ + ½mℓ²θ̇² + mgℓ·cos θ`.
    pub fn energy(&self, x: &Vector4<f64>) -> f64 {
        let CartPoleParams { M, m, l, g } = *self;
        let (theta, xdot, thetadot) = (x[1], x[2], x[3]);
        0.5 * (M + m) * xdot * xdot - m * l * xdot * thetadot * theta.cos()
            + 0.5 * m * l * l * thetadot * thetadot
            + m * g * l * theta.cos()
    }

    /// `p = (M + m)ẋ − mℓθ̇·cos θ`, the horizontal momentum of carriage and tip.
    pub fn horizontal_momentum(&self, x: &[f64]) -> f64 {
        let CartPoleParams { M, m, l, .. } = *self;
        (M + m) * x[2] - m * l * x[3] * x[1].cos()
    }

    /// The box the formula checks sample from: every angle, brisk rates, forces of the order
    /// of the weights.
    pub fn sampling_box(&self, inputs: (f64, f64)) -> SamplingBox {
        use std::f64::consts::PI;
        SamplingBox {
            states: vec![(-2.0, 2.0), (-PI, PI), (-3.0, 3.0), (-4.0, 4.0)],
            inputs: vec![inputs],
        }
    }
}

/// The cart-pole of exercise 1.5, state `(x, θ, ẋ, θ̇)`, force `u` on the carriage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartPole {
    pub params: CartPoleParams,
    /// Solve the Newton–Euler system instead of the closed form.
    pub newton_euler: bool,
}

impl Model<4, 1> for CartPole {
    const INFO: ModelInfo = ModelInfo {
        id: "cart-pole",
        exercise: "1.5",
        title: "Inverted rod pendulum (dynamic model)",
        kind: Kind::Continuous,
        states: STATES,
        inputs: &[Var::new("u", "u", "N")],
        outputs: &[],
        params: PARAMS,
        variants: &[
            VariantSpec {
                name: "as-printed",
                doc: "the closed form printed for (x, θ, ẋ, θ̇) and again for x₁…x₄",
            },
            VariantSpec {
                name: "newton-euler",
                doc: "the book's 4 × 4 Newton–Euler system for (ẍ, θ̈, R_x, R_y), solved by LU",
            },
        ],
        positions: &[0, 1],
        separable: false,
        energy: Some("E"),
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(CartPole {
            params: CartPoleParams::from_params(params),
            newton_euler: variant == 1,
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, u: &Vector1<f64>) -> Vector4<f64> {
        let (theta, thetadot) = (x[1], x[3]);
        let (xddot, thetaddot) = if self.newton_euler {
            self.params.newton_euler(theta, thetadot, u[0])
        } else {
            self.params.closed_form(theta, thetadot, u[0])
        };
        Vector4::new(x[2], thetadot, xddot, thetaddot)
    }

    fn output(&self, _x: &Vector4<f64>, _u: &Vector1<f64>, _y: &mut [f64]) {}

    fn energy(&self, x: &SVector<f64, 4>) -> Option<f64> {
        Some(self.params.energy(x))
    }

    /// `mgℓ`: the tip's potential energy upright, relative to the level of the hinge.
    fn energy_scale(&self) -> f64 {
        let CartPoleParams { m, l, g, .. } = self.params;
        m * g * l
    }

    fn sampling_box(&self) -> SamplingBox {
        let weight = (self.params.M + self.params.m) * self.params.g.max(1.0);
        self.params.sampling_box((-weight, weight))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const P: CartPoleParams = CartPoleParams {
        M: 5.0,
        m: 1.0,
        l: 1.0,
        g: 9.81,
    };

    #[test]
    fn closed_form_by_hand_at_theta_a_half_pi() {
        // θ = π/2 (rod horizontal, tip at x − ℓ), θ̇ = 2, u = 3: sin = 1, cos = 0,
        // ẍ = (−1·(4 − 0) + 3)/(5 + 1) = −1/6; θ̈ = ((6·9.81 − 0) + 0)/(1·6) = 9.81.
        let (xddot, thetaddot) = P.closed_form(std::f64::consts::FRAC_PI_2, 2.0, 3.0);
        assert_relative_eq!(xddot, -1.0 / 6.0, epsilon = 1e-15);
        assert_relative_eq!(thetaddot, 9.81, epsilon = 1e-14);
    }

    #[test]
    fn newton_euler_solution_satisfies_the_four_equations() {
        let model = CartPole {
            params: P,
            newton_euler: true,
        };
        let (theta, thetadot, u) = (0.7, -1.3, 4.0);
        let dx = model.f(
            0.0,
            &Vector4::new(0.0, theta, 0.5, thetadot),
            &Vector1::new(u),
        );
        let (xdd, tdd) = (dx[2], dx[3]);
        let (s, c) = f64::sin_cos(theta);
        let CartPoleParams { M, m, l, g } = P;
        let rx = m * (xdd - l * tdd * c + l * thetadot * thetadot * s);
        let ry = m * g - m * (l * tdd * s + l * thetadot * thetadot * c);
        assert_relative_eq!(M * xdd, u - rx, epsilon = 1e-12); // (i)
        assert_relative_eq!(rx * c + ry * s, 0.0, epsilon = 1e-12); // (iv)
        let (cf_x, cf_t) = P.closed_form(theta, thetadot, u);
        assert_relative_eq!(xdd, cf_x, max_relative = 1e-13);
        assert_relative_eq!(tdd, cf_t, max_relative = 1e-13);
    }

    #[test]
    fn energy_and_momentum_are_constant_along_f() {
        // dE/dt = ∇E·f = 0 and dp/dt = ∇p·f = 0 with u = 0, checked by central differences.
        let model = CartPole {
            params: P,
            newton_euler: false,
        };
        let x = Vector4::new(0.3, 1.1, -0.4, 0.9);
        let f = model.f(0.0, &x, &Vector1::new(0.0));
        let h = 1e-6;
        let de = (P.energy(&(x + f * h)) - P.energy(&(x - f * h))) / (2.0 * h);
        let p = |v: Vector4<f64>| P.horizontal_momentum(v.as_slice());
        let dp = (p(x + f * h) - p(x - f * h)) / (2.0 * h);
        assert!(de.abs() < 1e-7, "dE/dt = {de}");
        assert!(dp.abs() < 1e-8, "dp/dt = {dp}");
    }
}
