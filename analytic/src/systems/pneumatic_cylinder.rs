//! The single-acting pneumatic cylinder with return spring, seed exercise 1.17.
//!
//! A piston of section `a` carrying a mass `m` closes a chamber of length `z` (vacuum in the
//! spring chamber; the spring of stiffness `k` is relaxed at `z = 0`) filled with air at
//! absolute pressure `p`, at the constant temperature `T₀`; the input is the volumetric flow
//! `u = (V/n)·ṅ` of air into the chamber. The fundamental principle of dynamics gives
//! `p·a − k·z = m·z̈`; the ideal gas law `p·z·a = n·R·T₀`, differentiated at constant
//! temperature, `a·(ṗ·z + p·ż) = R·ṅ·T₀ = p·u`. With `x = (z, ż, p)`:
//!
//! ```text
//! ẋ₁ = x₂
//! ẋ₂ = (a·x₃ − k·x₁)/m
//! ẋ₃ = −(x₃/x₁)·(x₂ − u/a)
//! ```
//!
//! The model lives on `z > 0` (a chamber of positive length) and `p ≥ 0` (an absolute
//! pressure). For `u = 0` the gas content is constant: `p·z` is invariant, and so is
//!
//! ```text
//! E = ½m·ż² + ½k·z² − p·a·z·ln(z / 1 m)
//! ```
//!
//! the mechanical energy plus the isothermal gas's free energy `−n·R·T₀·ln V` (up to a
//! constant): `dE/dt = ż·(p·a − k·z) + k·z·ż − p·a·ż = 0` when `d(p·z)/dt = 0`. The harness
//! tracks `E` as the model's energy, in joules (the model has no parameter-only energy: its
//! equilibrium depends on the gas content, a state).
//!
//! Co-simulated ([`CoSimulated`]): the piston slides in the engine under the held force
//! `p·a − k·z`; the pressure is advanced exactly along the piston's path by
//! [`PneumaticCylinder::pressure_after`], which keeps `p·z` for `u = 0` to round-off.

use nalgebra::{SVector, Vector1, Vector3};

use crate::cosim::{CoSimulated, Dof};
use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, StateDomain, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<PneumaticCylinder, 3, 1>();

/// The cylinder of exercise 1.17, state `(z, ż, p)`, input `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PneumaticCylinder {
    /// Spring stiffness `k`, N/m.
    pub k: f64,
    /// Piston section `a`, m².
    pub a: f64,
    /// Mass at the end of the piston `m`, kg.
    pub m: f64,
}

impl PneumaticCylinder {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        PneumaticCylinder {
            k: p.get("k"),
            a: p.get("a"),
            m: p.get("m"),
        }
    }

    /// `E = ½m·ż² + ½k·z² − p·a·z·ln(z / 1 m)`, conserved for `u = 0` (see the module doc).
    pub fn isothermal_energy(&self, z: f64, zdot: f64, p: f64) -> f64 {
        0.5 * self.m * zdot * zdot + 0.5 * self.k * z * z - p * self.a * z * z.ln()
    }

    /// The pressure after a step of `dt` from `(z0, p0)` to the chamber length `z1`, with the
    /// flow `u` held and `z` going linearly from `z0` to `z1`: the exact solution of
    /// `d ln(p·z)/dt = u/(a·z)`,
    ///
    /// ```text
    /// p₁ = p₀·(z₀/z₁)·exp((u/a)·dt·ln(z₁/z₀)/(z₁ − z₀))
    /// ```
    ///
    /// (`ln(z₁/z₀)/(z₁ − z₀)` is the mean of `1/z` along the path; `1/z₀` when `z₁ = z₀`).
    /// For `u = 0` it is `p₁·z₁ = p₀·z₀`. `p0` is returned unchanged when `z1 ≤ 0`: the step
    /// left the domain, which the domain check then reports.
    pub fn pressure_after(&self, z0: f64, p0: f64, z1: f64, u: f64, dt: f64) -> f64 {
        if z1 <= 0.0 {
            return p0;
        }
        let x = z1 / z0 - 1.0;
        let mean_inverse = if x == 0.0 {
            1.0 / z0
        } else {
            x.ln_1p() / (x * z0)
        };
        p0 * (z0 / z1) * (u / self.a * dt * mean_inverse).exp()
    }
}

impl Model<3, 1> for PneumaticCylinder {
    const INFO: ModelInfo = ModelInfo {
        id: "pneumatic-cylinder",
        exercise: "1.17",
        title: "Single-acting pneumatic cylinder with return spring",
        kind: Kind::Continuous,
        states: &[
            Var::new("z", "z", "m"),
            Var::new("zdot", "ż", "m/s"),
            Var::new("p", "p", "Pa"),
        ],
        inputs: &[Var::new("u", "u", "m^3/s")],
        outputs: &[],
        // A Ø36 mm cylinder (a = 10 cm²) with a 500 N/m return spring carrying 5 kg: at 1 bar
        // absolute the air pushes 100 N; the gas spring and the return spring oscillate the
        // mass at ~14 rad/s around z ≈ 0.14 m from z = 0.1 m, p = 1 bar.
        params: &[
            ParamSpec {
                name: "k",
                symbol: "k",
                unit: "N/m",
                default: 500.0,
                domain: Domain::Positive,
                doc: "stiffness of the return spring (relaxed at z = 0); 500 N/m",
            },
            ParamSpec {
                name: "a",
                symbol: "a",
                unit: "m^2",
                default: 1e-3,
                domain: Domain::Positive,
                doc: "section of the piston; 10 cm² (a Ø36 mm cylinder)",
            },
            ParamSpec {
                name: "m",
                symbol: "m",
                unit: "kg",
                default: 5.0,
                domain: Domain::Positive,
                doc: "mass at the end of the piston; 5 kg",
            },
        ],
        variants: &[VariantSpec {
            name: "book",
            doc: "ẋ₂ = (a·x₃ − k·x₁)/m, ẋ₃ = −(x₃/x₁)(x₂ − u/a), as printed",
        }],
        positions: &[0],
        separable: false,
        energy: Some("E"),
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector3<f64>, u: &Vector1<f64>) -> Vector3<f64> {
        let PneumaticCylinder { k, a, m } = *self;
        Vector3::new(
            x[1],
            (a * x[2] - k * x[0]) / m,
            -(x[2] / x[0]) * (x[1] - u[0] / a),
        )
    }

    fn output(&self, _x: &Vector3<f64>, _u: &Vector1<f64>, _y: &mut [f64]) {}

    fn energy(&self, x: &SVector<f64, 3>) -> Option<f64> {
        Some(self.isothermal_energy(x[0], x[1], x[2]))
    }

    fn check_state(&self, x: &Vector3<f64>) -> Result<(), StateDomain> {
        if x[0] <= 0.0 {
            Err(StateDomain {
                component: 0,
                allowed: "must be > 0 (the length of the air chamber)",
            })
        } else if x[2] < 0.0 {
            Err(StateDomain {
                component: 2,
                allowed: "must be >= 0 (an absolute pressure)",
            })
        } else {
            Ok(())
        }
    }

    /// z in [5, 300] mm, ż in ±1 m/s, p in [0, 3] bar, u in ±0.1 L/s.
    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(0.005, 0.3), (-1.0, 1.0), (0.0, 3e5)],
            inputs: vec![(-1e-4, 1e-4)],
        }
    }
}

impl CoSimulated<3, 1> for PneumaticCylinder {
    const DOF: Dof = Dof::Translation;
    const VELOCITY: usize = 1;
    const POSITION: Option<usize> = Some(0);

    fn inertia(&self) -> f64 {
        self.m
    }

    fn held_force(&self, x: &Vector3<f64>, _u: &Vector1<f64>) -> f64 {
        self.a * x[2] - self.k * x[0]
    }

    fn advance_rest(
        &self,
        start: &Vector3<f64>,
        end: &mut Vector3<f64>,
        u: &Vector1<f64>,
        dt: f64,
    ) {
        end[2] = self.pressure_after(start[0], start[2], end[0], u[0], dt);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::rk4_scalar;
    use approx::assert_relative_eq;

    fn cylinder() -> PneumaticCylinder {
        PneumaticCylinder {
            k: 500.0,
            a: 1e-3,
            m: 5.0,
        }
    }

    #[test]
    fn f_matches_the_book_at_a_hand_computed_state() {
        // z = 0.1 m, ż = 0.2 m/s, p = 1e5 Pa, u = 5e-5 m³/s:
        // z̈ = (1e-3·1e5 − 500·0.1)/5 = (100 − 50)/5 = 10 m/s²
        // ṗ = −(1e5/0.1)·(0.2 − 0.05) = −1.5e5 Pa/s
        let dx = cylinder().f(0.0, &Vector3::new(0.1, 0.2, 1e5), &Vector1::new(5e-5));
        assert_eq!(dx[0], 0.2);
        assert_relative_eq!(dx[1], 10.0, max_relative = 1e-14);
        assert_relative_eq!(dx[2], -1.5e5, max_relative = 1e-13);
    }

    #[test]
    fn without_flow_p_z_and_e_are_invariant_along_f() {
        // d(p·z)/dt = ṗ·z + p·ż and dE/dt = ∇E·f vanish for u = 0.
        let c = cylinder();
        for x in [Vector3::new(0.1, 0.2, 1e5), Vector3::new(0.03, -0.7, 2.5e5)] {
            let dx = c.f(0.0, &x, &Vector1::new(0.0));
            let dpz = dx[2] * x[0] + x[2] * dx[0];
            assert!(dpz.abs() < 1e-9 * x[2] * x[0], "d(pz)/dt = {dpz}");
            let (z, zd, p) = (x[0], x[1], x[2]);
            let grad = Vector3::new(
                c.k * z - p * c.a * (z.ln() + 1.0),
                c.m * zd,
                -c.a * z * z.ln(),
            );
            assert!(grad.dot(&dx).abs() < 1e-9, "dE/dt = {}", grad.dot(&dx));
        }
    }

    #[test]
    fn the_domain_is_z_positive_and_p_non_negative() {
        let c = cylinder();
        assert_eq!(
            c.check_state(&Vector3::new(0.0, 0.0, 1e5))
                .unwrap_err()
                .component,
            0
        );
        assert_eq!(
            c.check_state(&Vector3::new(0.1, 0.0, -1.0))
                .unwrap_err()
                .component,
            2
        );
        assert!(c.check_state(&Vector3::new(1e-6, -3.0, 0.0)).is_ok());
    }

    #[test]
    fn pressure_after_is_exact_along_a_linear_path() {
        // Against RK4 at 1e5 steps of ṗ = −(p/z)(ż − u/a) with z linear, ż constant.
        let c = cylinder();
        let (z0, z1, p0, u, dt) = (0.1, 0.13, 1.2e5, 8e-5, 0.05);
        let zdot = (z1 - z0) / dt;
        let rate = |t: f64, p: f64| -(p / (z0 + zdot * t)) * (zdot - u / c.a);
        let p = rk4_scalar(rate, p0, dt, 100_000);
        assert_relative_eq!(c.pressure_after(z0, p0, z1, u, dt), p, max_relative = 1e-12);
        // No flow: p·z kept; no motion: 1/z₀ as the mean.
        assert_relative_eq!(c.pressure_after(z0, p0, z1, 0.0, dt) * z1, p0 * z0);
        assert_relative_eq!(
            c.pressure_after(z0, p0, z0, u, dt),
            p0 * (u / c.a * dt / z0).exp()
        );
    }
}
