//! The segway (planar unicycle), seed exercise 1.7.
//!
//! A wheel (disk of mass `M`, radius `a`, inertia `J_M`, centre `A`) rolls without slipping on
//! horizontal ground; a body (mass `m`, inertia `J_p` about its centre of gravity `B`, at the
//! distance `ℓ` from `A`) is pinned at `A`; the motor applies the torque `u` to the wheel and `−u`
//! to the body. `α` is the angle of a point `C` of the disk from the horizontal, `θ` the body's
//! angle from the vertical, so `OA = (−aα, a)` and `OB = (−aα − ℓ·sin θ, ℓ·cos θ + a)`. With
//! `R` the force of the wheel on the body and `F_x` the ground's friction on the wheel, the book
//! writes the Newton–Euler equations of wheel and body as
//!
//! ```text
//! ⎛ Ma     0       −1      0     1 ⎞ ⎛ α̈  ⎞   ⎛ 0               ⎞
//! ⎜ J_M    0        0      0    −a ⎟ ⎜ θ̈  ⎟   ⎜ u               ⎟
//! ⎜ ma   mℓ·cos θ   1      0     0 ⎟ ⎜ R_x ⎟ = ⎜ mℓθ̇²·sin θ      ⎟
//! ⎜ 0    mℓ·sin θ   0      1     0 ⎟ ⎜ R_y ⎟   ⎜ mg − mℓθ̇²·cos θ ⎟
//! ⎝ 0    −J_p     ℓ·cos θ ℓ·sin θ 0 ⎠ ⎝ F_x ⎠   ⎝ u               ⎠
//! ```
//!
//! and solves it, with `μ₁ = J_M + a²(m + M)`, `μ₂ = J_p + mℓ²`, `μ₃ = amℓ`, `μ_g = gℓm`, as
//!
//! ```text
//! α̈ = (μ₃(μ₂θ̇² − μ_g·cos θ)·sin θ + (μ₂ + μ₃·cos θ)·u) / (μ₁μ₂ − μ₃²cos²θ)
//! θ̈ = ((μ₁μ_g − μ₃²θ̇²·cos θ)·sin θ − (μ₁ + μ₃·cos θ)·u) / (μ₁μ₂ − μ₃²cos²θ)
//! ```
//!
//! **Two printed forms, one typo.** The book prints these closed forms twice: in `(α, θ)`
//! notation (above) and again with `x = (x₁, x₂, x₃, x₄) = (α, θ, α̇, θ̇)`. In the second, the
//! `α̈` numerator reads `μ₃(μ₂²x₄ − μ_g·cos x₂)·sin x₂`: `μ₂²x₄` where the first form — and the
//! Newton–Euler system — have `μ₂θ̇² = μ₂x₄²`. The `θ̈` component of both forms is right. The
//! harness solves the 5 × 5 system numerically (variant `newton-euler`) and finds the `(α, θ)`
//! form equal to it at every sampled state, and the `x₁…x₄` form wrong in `α̈` whenever
//! `x₄ sin x₂ ≠ 0`. Default: the `(α, θ)` form, as printed; `as-printed-x` reproduces the typo.
//!
//! **Well-posedness.** `μ₁μ₂ − μ₃²cos²θ = J_M·J_p + J_M·mℓ² + (J_p + mℓ²)·Ma² + J_p·ma²
//! + m²a²ℓ²·sin²θ ≥ M·a²·mℓ² > 0` (expanded by hand and by a computer-algebra check of the 5 × 5
//! determinant, which is its negative): it cannot vanish once `M`, `a`, `m`, `ℓ` are positive
//! and `J_M`, `J_p` non-negative, which is exactly what the parameter domains enforce.
//!
//! With `u = 0` the energy `E = ½μ₁α̇² + μ₃·cos θ·α̇θ̇ + ½μ₂θ̇² + μ_g·cos θ` (potential relative
//! to the axle) is constant: rolling without slipping does no work.

use nalgebra::{Matrix5, SVector, Vector1, Vector4, Vector5};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Segway, 4, 1>();

/// How `f` is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegwayForm {
    /// The closed form printed in `(α, θ)` notation.
    AlphaTheta,
    /// The 5 × 5 Newton–Euler system, solved by LU.
    NewtonEuler,
    /// The closed form printed in `x₁…x₄` notation, with its `μ₂²x₄` typo.
    PrintedX,
}

/// The segway of exercise 1.7, state `(α, θ, α̇, θ̇)`, torque `u` between wheel and body.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)] // the book's symbols: M ≠ m, J_M, J_p
pub struct Segway {
    /// Mass of the wheel, kg.
    pub M: f64,
    /// Radius of the wheel, m.
    pub a: f64,
    /// Inertia of the wheel about its axle, kg·m².
    pub J_M: f64,
    /// Mass of the body, kg.
    pub m: f64,
    /// Inertia of the body about its centre of gravity, kg·m².
    pub J_p: f64,
    /// Distance from the axle to the body's centre of gravity, m.
    pub l: f64,
    /// Gravitational acceleration, m/s².
    pub g: f64,
    pub form: SegwayForm,
}

/// The book's grouped coefficients `μ₁, μ₂, μ₃, μ_g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mu {
    pub mu1: f64,
    pub mu2: f64,
    pub mu3: f64,
    pub mug: f64,
}

impl Segway {
    /// From validated parameters, with the `(α, θ)` closed form.
    pub fn from_params(p: &Params) -> Self {
        Segway {
            M: p.get("M"),
            a: p.get("a"),
            J_M: p.get("J_M"),
            m: p.get("m"),
            J_p: p.get("J_p"),
            l: p.get("l"),
            g: p.get("g"),
            form: SegwayForm::AlphaTheta,
        }
    }

    /// `μ₁ = J_M + a²(m + M)`, `μ₂ = J_p + mℓ²`, `μ₃ = amℓ`, `μ_g = gℓm`.
    pub fn mu(&self) -> Mu {
        let Segway {
            M,
            a,
            J_M,
            m,
            J_p,
            l,
            g,
            ..
        } = *self;
        Mu {
            mu1: J_M + a * a * (m + M),
            mu2: J_p + m * l * l,
            mu3: a * m * l,
            mug: g * l * m,
        }
    }

    /// `(α̈, θ̈)` in one of the printed closed forms.
    #[inline]
    fn closed_form(&self, theta: f64, thetadot: f64, u: f64, typo: bool) -> (f64, f64) {
        let Mu { mu1, mu2, mu3, mug } = self.mu();
        let (s, c) = theta.sin_cos();
        let det = mu1 * mu2 - mu3 * mu3 * c * c;
        // The x-form prints μ₂²x₄ where the (α, θ) form has μ₂θ̇².
        let rate_term = if typo {
            mu2 * mu2 * thetadot
        } else {
            mu2 * thetadot * thetadot
        };
        let alphaddot = (mu3 * (rate_term - mug * c) * s + (mu2 + mu3 * c) * u) / det;
        let thetaddot =
            ((mu1 * mug - mu3 * mu3 * thetadot * thetadot * c) * s - (mu1 + mu3 * c) * u) / det;
        (alphaddot, thetaddot)
    }

    /// The book's 5 × 5 system for `(α̈, θ̈, R_x, R_y, F_x)`.
    pub fn newton_euler_system(
        &self,
        theta: f64,
        thetadot: f64,
        u: f64,
    ) -> (Matrix5<f64>, Vector5<f64>) {
        let Segway {
            M,
            a,
            J_M,
            m,
            J_p,
            l,
            g,
            ..
        } = *self;
        let (s, c) = theta.sin_cos();
        #[rustfmt::skip]
        let mat = Matrix5::new(
            M * a, 0.0, -1.0, 0.0, 1.0,
            J_M, 0.0, 0.0, 0.0, -a,
            m * a, m * l * c, 1.0, 0.0, 0.0,
            0.0, m * l * s, 0.0, 1.0, 0.0,
            0.0, -J_p, l * c, l * s, 0.0,
        );
        let rhs = Vector5::new(
            0.0,
            u,
            m * l * thetadot * thetadot * s,
            m * g - m * l * thetadot * thetadot * c,
            u,
        );
        (mat, rhs)
    }

    /// `(α̈, θ̈)` from the Newton–Euler system. Out of line, so that `f` of the closed forms
    /// stays small enough to inline into the integrators (issue 8: it made the generic RK4 2× a
    /// hand-written one).
    #[inline(never)]
    fn newton_euler(&self, theta: f64, thetadot: f64, u: f64) -> (f64, f64) {
        let (mat, rhs) = self.newton_euler_system(theta, thetadot, u);
        // Nonsingular (see the module doc); a non-finite result is caught as divergence.
        let sol = mat.lu().solve(&rhs).unwrap_or(Vector5::repeat(f64::NAN));
        (sol[0], sol[1])
    }

    /// `E = ½μ₁α̇² + μ₃·cos θ·α̇θ̇ + ½μ₂θ̇² + μ_g·cos θ`.
    pub fn mechanical_energy(&self, x: &Vector4<f64>) -> f64 {
        let Mu { mu1, mu2, mu3, mug } = self.mu();
        let (theta, alphadot, thetadot) = (x[1], x[2], x[3]);
        0.5 * mu1 * alphadot * alphadot
            + mu3 * theta.cos() * alphadot * thetadot
            + 0.5 * mu2 * thetadot * thetadot
            + mug * theta.cos()
    }
}

const KG: &str = "kg";
const INERTIA: &str = "kg*m^2";

impl Model<4, 1> for Segway {
    const INFO: ModelInfo = ModelInfo {
        id: "segway",
        exercise: "1.7",
        title: "Segway (planar unicycle)",
        kind: Kind::Continuous,
        states: &[
            Var::new("alpha", "α", "rad"),
            Var::new("theta", "θ", "rad"),
            Var::new("alphadot", "α̇", "rad/s"),
            Var::new("thetadot", "θ̇", "rad/s"),
        ],
        inputs: &[Var::new("u", "u", "N*m")],
        outputs: &[],
        // A personal transporter with its rider; the planar model lumps the two wheels into one.
        params: &[
            ParamSpec {
                name: "M",
                symbol: "M",
                unit: KG,
                default: 10.0,
                domain: Domain::Positive,
                doc: "mass of the wheel; 10 kg, two 5 kg wheels of a personal transporter",
            },
            ParamSpec {
                name: "a",
                symbol: "a",
                unit: "m",
                default: 0.24,
                domain: Domain::Positive,
                doc: "radius of the wheel; 0.24 m, a 48 cm tyre",
            },
            ParamSpec {
                name: "J_M",
                symbol: "J_M",
                unit: INERTIA,
                default: 0.288,
                domain: Domain::NonNegative,
                doc: "inertia of the wheel; 0.288 kg·m² = ½Ma², uniform disks",
            },
            ParamSpec {
                name: "m",
                symbol: "m",
                unit: KG,
                default: 70.0,
                domain: Domain::Positive,
                doc: "mass of the body; 70 kg, rider and chassis",
            },
            ParamSpec {
                name: "J_p",
                symbol: "J_p",
                unit: INERTIA,
                default: 18.9,
                domain: Domain::NonNegative,
                doc: "inertia of the body about its centre; 18.9 kg·m² = m·(1.8 m)²/12, a 1.8 m rod",
            },
            ParamSpec {
                name: "l",
                symbol: "ℓ",
                unit: "m",
                default: 0.9,
                domain: Domain::Positive,
                doc: "axle to the body's centre of gravity; 0.9 m, half the 1.8 m body",
            },
            ParamSpec {
                name: "g",
                symbol: "g",
                unit: "m/s^2",
                default: 9.81,
                domain: Domain::Positive,
                doc: "gravitational acceleration; standard 9.81 m/s²",
            },
        ],
        variants: &[
            VariantSpec {
                name: "as-printed-alpha-theta",
                doc: "the closed form printed in (α, θ) notation (agrees with Newton–Euler)",
            },
            VariantSpec {
                name: "newton-euler",
                doc: "the book's 5 × 5 system for (α̈, θ̈, R_x, R_y, F_x), solved by LU",
            },
            VariantSpec {
                name: "as-printed-x",
                doc: "the closed form printed in x₁…x₄ notation, with μ₂²x₄ for μ₂x₄² in α̈",
            },
        ],
        positions: &[0, 1],
        separable: false,
        energy: Some("E"),
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        let form = match variant {
            0 => SegwayForm::AlphaTheta,
            1 => SegwayForm::NewtonEuler,
            _ => SegwayForm::PrintedX,
        };
        Ok(Segway {
            form,
            ..Self::from_params(params)
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, u: &Vector1<f64>) -> Vector4<f64> {
        let (theta, thetadot) = (x[1], x[3]);
        let (alphaddot, thetaddot) = match self.form {
            SegwayForm::NewtonEuler => self.newton_euler(theta, thetadot, u[0]),
            // One copy of the closed form for both printed forms: a smaller `f` inlines.
            form => self.closed_form(theta, thetadot, u[0], form == SegwayForm::PrintedX),
        };
        Vector4::new(x[2], thetadot, alphaddot, thetaddot)
    }

    fn output(&self, _x: &Vector4<f64>, _u: &Vector1<f64>, _y: &mut [f64]) {}

    fn energy(&self, x: &SVector<f64, 4>) -> Option<f64> {
        Some(self.mechanical_energy(x))
    }

    /// `μ_g = mgℓ`: the body's potential energy upright, relative to the axle.
    fn energy_scale(&self) -> f64 {
        self.mu().mug
    }

    /// Every body angle, wheel rates up to 5 rad/s, torques up to a sixth of `μ_g`.
    fn sampling_box(&self) -> SamplingBox {
        use std::f64::consts::PI;
        let torque = self.mu().mug / 6.0;
        SamplingBox {
            states: vec![(-2.0, 2.0), (-PI, PI), (-5.0, 5.0), (-3.0, 3.0)],
            inputs: vec![(-torque, torque)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn segway(form: SegwayForm) -> Segway {
        Segway {
            M: 2.0,
            a: 0.3,
            J_M: 0.05,
            m: 6.0,
            J_p: 0.4,
            l: 0.7,
            g: 9.81,
            form,
        }
    }

    #[test]
    fn newton_euler_solution_satisfies_the_five_equations() {
        let s = segway(SegwayForm::NewtonEuler);
        let (theta, thetadot, u) = (0.6, -1.4, 2.5);
        let dx = s.f(
            0.0,
            &Vector4::new(0.0, theta, 0.3, thetadot),
            &Vector1::new(u),
        );
        let (add, tdd) = (dx[2], dx[3]);
        let (sn, c) = theta.sin_cos();
        let Segway {
            M,
            a,
            J_M,
            m,
            J_p,
            l,
            g,
            ..
        } = s;
        let rx = m * (-a * add - l * tdd * c + l * thetadot * thetadot * sn);
        let ry = m * g - m * (l * tdd * sn + l * thetadot * thetadot * c);
        let fx = (J_M * add - u) / a; // wheel in rotation
        assert_relative_eq!(-rx + fx, -M * a * add, epsilon = 1e-12); // wheel in translation
        assert_relative_eq!(rx * l * c + ry * l * sn - u, J_p * tdd, epsilon = 1e-12); // body
        let (cf_a, cf_t) = s.closed_form(theta, thetadot, u, false);
        assert_relative_eq!(add, cf_a, max_relative = 1e-12);
        assert_relative_eq!(tdd, cf_t, max_relative = 1e-12);
    }

    #[test]
    fn printed_x_form_differs_in_alphaddot_only_and_only_with_motion() {
        let good = segway(SegwayForm::AlphaTheta);
        let typo = segway(SegwayForm::PrintedX);
        let u = Vector1::new(1.0);
        let moving = Vector4::new(0.0, 0.5, 0.0, 1.3);
        let (fg, ft) = (good.f(0.0, &moving, &u), typo.f(0.0, &moving, &u));
        assert!((fg[2] - ft[2]).abs() > 1e-3);
        assert_eq!(fg[3], ft[3]);
        // At θ̇ = 0 both print μ₂·0 = μ₂²·0: they agree.
        let still = Vector4::new(0.0, 0.5, 2.0, 0.0);
        assert_eq!(good.f(0.0, &still, &u), typo.f(0.0, &still, &u));
    }

    #[test]
    fn energy_is_constant_along_f_and_the_determinant_positive() {
        let s = segway(SegwayForm::AlphaTheta);
        let x = Vector4::new(0.2, 2.0, -1.0, 0.8);
        let f = s.f(0.0, &x, &Vector1::new(0.0));
        let h = 1e-6;
        let de =
            (s.mechanical_energy(&(x + f * h)) - s.mechanical_energy(&(x - f * h))) / (2.0 * h);
        assert!(de.abs() < 1e-7, "dE/dt = {de}");
        // μ₁μ₂ − μ₃²cos²θ ≥ Ma²·mℓ² even with massless-inertia wheel and body, upright.
        let bare = Segway {
            J_M: 0.0,
            J_p: 0.0,
            ..s
        };
        let Mu { mu1, mu2, mu3, .. } = bare.mu();
        let lower = bare.M * bare.a * bare.a * bare.m * bare.l * bare.l;
        assert_relative_eq!(mu1 * mu2 - mu3 * mu3, lower, max_relative = 1e-12);
    }
}
