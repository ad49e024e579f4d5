//! The omnidirectional robot, seed exercise 1.9, part 1.
//!
//! Three omni wheels of radius `r` turn at `ω = (ω1, ω2, ω3)`; each drives the velocity of its
//! contact point along its nominal direction `i_i` and lets its rollers slide across it. With
//! `r·ω_i = ⟨v_i, i_i⟩` and Varignon's formula `v_i = v − a·θ̇·i_i`, the book finds
//!
//! ```text
//! r·ω_i = ⟨v, i_i⟩ − a·θ̇,   i_1 = (−sin θ, cos θ), i_2 = (−sin(θ − π/3), cos(θ − π/3)),
//!                            i_3 = (−sin(θ + π/3), cos(θ + π/3))
//!
//!            ⎛ −sin θ         cos θ         −a ⎞
//! ω = (1/r)· ⎜ −sin(θ − π/3)  cos(θ − π/3)  −a ⎟ ·(ẋ, ẏ, θ̇)      (the relation)
//!            ⎝ −sin(θ + π/3)  cos(θ + π/3)  −a ⎠
//!                  A(θ)
//!
//! (ẋ, ẏ, θ̇) = A⁻¹(θ)·ω                                          (the state equations, as printed)
//! ```
//!
//! Solving the relation gives `(ẋ, ẏ, θ̇) = r·A⁻¹(θ)·ω`: the printed state equations drop the
//! wheel radius and hold only for `r = 1`. The default variant (`relation`) solves the relation
//! itself, `A(θ)·ẋ = r·ω`, by an LU factorisation; `as-printed` evaluates `A⁻¹(θ)·ω`. The
//! harness's derivation check reports their disagreement (a factor `r` on every component).
//!
//! `det A(θ) = (√3/2)·a` for every θ, so `A(θ)` is singular exactly when `a = 0`; `a ≤ 0` is
//! refused (and a subnormal `a` whose inverse overflows, naming `a`).
//!
//! **The wheel layout, reconstructed from A(θ)** (the figure is missing). Row `i` says that
//! wheel `i` drives along `i_i` and that its lever is `−a`: `⟨θ̇ ẑ × p_i, i_i⟩ = −a·θ̇`, i.e.
//! `p_i × i_i = −a` for the contact point `p_i` relative to the centre. At distance `a` from the
//! centre this puts wheel `i` at angle `θ + φ_i + π` with `φ = (0, −π/3, +π/3)`: at `θ + π`,
//! `θ + 2π/3` and `θ − 2π/3`, each driving along its clockwise tangent. These are 60° apart,
//! not the 120° of a symmetric three-wheel robot: a symmetric robot with the book's
//! `v_i = v − a·θ̇·i_i` would have `φ = (0, ±2π/3)` (for the drive directions at `θ ∓ π/3` the
//! lever of wheels 2 and 3 becomes `+a`). The model and its scene follow the printed `A(θ)`.

use std::f64::consts::FRAC_PI_3;

use nalgebra::{Matrix3, Vector3};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<OmniRobot, 3, 3>();

/// The angle offsets `φ_i` of the drive directions `i_i = (−sin(θ + φ_i), cos(θ + φ_i))`.
pub const DRIVE_OFFSETS: [f64; 3] = [0.0, -FRAC_PI_3, FRAC_PI_3];

/// Parameters of the omni robot, shared with its tank loop (exercise 1.9, part 2).
pub(crate) const OMNI_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "r",
        symbol: "r",
        unit: "m",
        default: 0.05,
        domain: Domain::Positive,
        doc: "radius of the omni wheels; 5 cm, a common hobby omni wheel (≠ 1 so that the \
              printed form's missing r shows)",
    },
    ParamSpec {
        name: "a",
        symbol: "a",
        unit: "m",
        default: 0.2,
        domain: Domain::Positive,
        doc: "distance from the centre to each wheel's contact point; 20 cm; A(θ) is singular \
              at a = 0 (det A = (√3/2)·a)",
    },
];

/// `A(θ)` of exercise 1.9: row `i` is `(−sin(θ + φ_i), cos(θ + φ_i), −a)`.
pub fn a_matrix(a: f64, theta: f64) -> Matrix3<f64> {
    let row = |phi: f64| {
        let (s, c) = (theta + phi).sin_cos();
        [-s, c, -a]
    };
    let [r1, r2, r3] = DRIVE_OFFSETS.map(row);
    Matrix3::new(
        r1[0], r1[1], r1[2], r2[0], r2[1], r2[2], r3[0], r3[1], r3[2],
    )
}

/// The omni robot's geometry, validated: `A(θ)` invertible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmniGeometry {
    /// Wheel radius, m.
    pub r: f64,
    /// Centre-to-wheel distance, m.
    pub a: f64,
}

impl OmniGeometry {
    /// From validated parameters; refuses an `a` for which `A(θ)` cannot be inverted in f64.
    pub fn from_params(p: &Params) -> Result<Self, ModelError> {
        let (r, a) = (p.get("r"), p.get("a"));
        // det A(θ) = (√3/2)·a for every θ; the inverse has entries ~1/a. A subnormal a passes
        // the domain check (> 0) and still overflows them.
        let invertible = a_matrix(a, 0.0)
            .try_inverse()
            .is_some_and(|inv| inv.iter().all(|v| v.is_finite()));
        if !invertible {
            return Err(ModelError::OutOfDomain {
                field: "parameter a".to_string(),
                value: a,
                allowed: "A(θ) is singular (det A = (√3/2)·a); a must be a normal number > 0"
                    .to_string(),
            });
        }
        Ok(OmniGeometry { r, a })
    }

    /// `(ẋ, ẏ, θ̇)` from the relation `(1/r)·A(θ)·ẋ = ω`, solved by LU.
    ///
    /// A(θ) is invertible for every checked `a` (det A = (√3/2)·a), but with entries near the
    /// largest f64 the elimination itself overflows: the result is then NaN, which the callers
    /// report as a state where the model is not defined (never a panic).
    pub fn velocity(&self, theta: f64, omega: &Vector3<f64>) -> Vector3<f64> {
        a_matrix(self.a, theta)
            .lu()
            .solve(&(omega * self.r))
            .unwrap_or_else(|| Vector3::repeat(f64::NAN))
    }

    /// `A⁻¹(θ)·ω`, the book's printed state equations (NaN where the inversion overflows, as
    /// for [`OmniGeometry::velocity`]).
    pub fn velocity_as_printed(&self, theta: f64, omega: &Vector3<f64>) -> Vector3<f64> {
        a_matrix(self.a, theta)
            .try_inverse()
            .map_or_else(|| Vector3::repeat(f64::NAN), |inv| inv * omega)
    }

    /// The wheel speeds `ω = (1/r)·A(θ)·(ẋ, ẏ, θ̇)`.
    pub fn wheel_speeds(&self, theta: f64, velocity: &Vector3<f64>) -> Vector3<f64> {
        a_matrix(self.a, theta) * velocity / self.r
    }
}

/// The omni robot of exercise 1.9, state `(x, y, θ)`, input wheel speeds `(ω1, ω2, ω3)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmniRobot {
    pub geometry: OmniGeometry,
    /// `A⁻¹(θ)·ω` instead of `r·A⁻¹(θ)·ω`.
    pub as_printed: bool,
}

impl Model<3, 3> for OmniRobot {
    const INFO: ModelInfo = ModelInfo {
        id: "omni-robot",
        exercise: "1.9",
        title: "Omnidirectional robot (three omni wheels)",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
        ],
        inputs: &[
            Var::new("omega1", "ω1", "rad/s"),
            Var::new("omega2", "ω2", "rad/s"),
            Var::new("omega3", "ω3", "rad/s"),
        ],
        outputs: &[],
        params: OMNI_PARAMS,
        variants: &[
            VariantSpec {
                name: "relation",
                doc: "solves the derived relation ω = (1/r)·A(θ)·(ẋ, ẏ, θ̇): ẋ = r·A⁻¹(θ)·ω",
            },
            VariantSpec {
                name: "as-printed",
                doc: "the printed state equations ẋ = A⁻¹(θ)·ω (drop r; right only for r = 1)",
            },
        ],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        Ok(OmniRobot {
            geometry: OmniGeometry::from_params(params)?,
            as_printed: variant == 1,
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector3<f64>, u: &Vector3<f64>) -> Vector3<f64> {
        if self.as_printed {
            self.geometry.velocity_as_printed(x[2], u)
        } else {
            self.geometry.velocity(x[2], u)
        }
    }

    fn output(&self, _x: &Vector3<f64>, _u: &Vector3<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        // Wheel speeds of a few turns per second; any heading.
        SamplingBox {
            states: vec![
                (-2.0, 2.0),
                (-2.0, 2.0),
                (-std::f64::consts::PI, std::f64::consts::PI),
            ],
            inputs: vec![(-20.0, 20.0); 3],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn robot(r: f64, a: f64, as_printed: bool) -> OmniRobot {
        OmniRobot {
            geometry: OmniGeometry { r, a },
            as_printed,
        }
    }

    #[test]
    fn pure_rotation_when_all_wheels_turn_alike() {
        // A(θ)·(0, 0, θ̇) = −a·θ̇·(1, 1, 1), so ω = (c, c, c) gives ẋ = ẏ = 0, θ̇ = −r·c/a.
        let (r, a, c) = (0.05, 0.2, 3.0);
        let dx = robot(r, a, false).f(0.0, &Vector3::new(0.0, 0.0, 0.7), &Vector3::repeat(c));
        assert!(dx[0].abs() < 1e-15 && dx[1].abs() < 1e-15, "{dx:?}");
        assert_relative_eq!(dx[2], -r * c / a, max_relative = 1e-14);
    }

    #[test]
    fn translation_along_i1_at_theta_zero() {
        // θ = 0, velocity (0, 1, 0): ⟨v, i_i⟩ = cos φ_i = (1, ½, ½), so r·ω = (1, ½, ½).
        let r = 0.05;
        let geometry = OmniGeometry { r, a: 0.2 };
        let omega = Vector3::new(1.0, 0.5, 0.5) / r;
        let dx = robot(r, 0.2, false).f(0.0, &Vector3::zeros(), &omega);
        assert_relative_eq!(dx, Vector3::new(0.0, 1.0, 0.0), epsilon = 1e-14);
        assert_relative_eq!(geometry.wheel_speeds(0.0, &dx), omega, max_relative = 1e-14);
    }

    #[test]
    fn the_printed_form_is_off_by_the_wheel_radius() {
        let (x, omega) = (Vector3::new(0.3, -1.0, 2.1), Vector3::new(4.0, -2.0, 7.0));
        let derived = robot(0.05, 0.2, false).f(0.0, &x, &omega);
        let printed = robot(0.05, 0.2, true).f(0.0, &x, &omega);
        assert_relative_eq!(derived, printed * 0.05, max_relative = 1e-13);
        // With r = 1 they agree.
        let derived = robot(1.0, 0.2, false).f(0.0, &x, &omega);
        let printed = robot(1.0, 0.2, true).f(0.0, &x, &omega);
        assert_relative_eq!(derived, printed, max_relative = 1e-13);
    }

    #[test]
    fn determinant_is_sqrt3_over_2_times_a() {
        for theta in [0.0, 0.4, -2.5] {
            assert_relative_eq!(
                a_matrix(0.3, theta).determinant(),
                3f64.sqrt() / 2.0 * 0.3,
                max_relative = 1e-14
            );
        }
    }

    #[test]
    fn subnormal_a_is_refused_naming_a() {
        // Refused by its physical range (10^±12 × the default) before the model sees it.
        let mut p = Params::defaults(&OmniRobot::INFO);
        let e = p.set("a", 1e-320).unwrap_err().to_string();
        assert!(
            e.contains("parameter a") && e.contains("physical range"),
            "{e}"
        );
        assert!(e.contains("singular"), "the parameter's doc says why: {e}");
    }
}
