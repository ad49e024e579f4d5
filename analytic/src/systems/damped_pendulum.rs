//! The damped pendulum: the simple pendulum of seed exercise 1.4 with viscous friction at the
//! pivot. Not in the seed chapter; added by CONTRIBUTING.md's "adding a system" checklist.
//!
//! A point mass `m` on a massless rod of length `ℓ`, angle `q` from the downward vertical,
//! driven by a torque `u` and braked by a friction torque `−b·q̇` at the pivot (a linear
//! viscous damper, as in Strogatz, *Nonlinear Dynamics and Chaos*, §6.7, "the damped
//! pendulum", whose dimensionless form is `θ'' + b·θ' + sin θ = 0`). The moment equation about
//! the pivot, `mℓ²q̈ = −mgℓ·sin q − b·q̇ + u`, gives with `x = (q, q̇)`:
//!
//! ```text
//! d/dt (q, q̇) = (q̇, −(g/ℓ)·sin q − b·q̇/(mℓ²) + u/(mℓ²))
//! y = ℓ·sin q
//! dE_m/dt = u·q̇ − b·q̇²        (E_m = ½mℓ²q̇² + mgℓ(1 − cos q): dissipated, not conserved)
//! ```
//!
//! The model exposes no energy: the comparator's energy check and the run-level energy audit
//! measure the drift of a *conserved* energy (`|E − E(0)|`), which here is the friction's
//! work `∫ b·q̇² dt` itself, not an engine error. The power balance above is checked below.

use nalgebra::{Vector1, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::systems::pendulum::{PENDULUM_PARAMS, Pendulum};

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<DampedPendulum, 2, 1>();

/// The damped pendulum, state `(q, q̇)`, input torque `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedPendulum {
    /// The undamped pendulum's `m`, `ℓ`, `g`.
    pub pendulum: Pendulum,
    /// Viscous friction coefficient at the pivot, N·m·s/rad.
    pub b: f64,
}

impl DampedPendulum {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        DampedPendulum {
            pendulum: Pendulum::from_params(p),
            b: p.get("b"),
        }
    }
}

impl Model<2, 1> for DampedPendulum {
    const INFO: ModelInfo = ModelInfo {
        id: "damped-pendulum",
        exercise: "1.4+",
        title: "Damped pendulum (viscous friction at the pivot)",
        kind: Kind::Continuous,
        states: &[Var::new("q", "q", "rad"), Var::new("qdot", "q̇", "rad/s")],
        inputs: &[Var::new("u", "u", "N*m")],
        outputs: &[Var::new("y", "y", "m")],
        params: &[
            PENDULUM_PARAMS[0],
            PENDULUM_PARAMS[1],
            PENDULUM_PARAMS[2],
            ParamSpec {
                name: "b",
                symbol: "b",
                unit: "N*m*s/rad",
                default: 0.2,
                domain: Domain::NonNegative,
                doc: "viscous friction at the pivot; 0.2 N·m·s: the swing decays as \
                      exp(−b·t/(2mℓ²)), by e² over the default 20 s",
            },
        ],
        variants: &[VariantSpec {
            name: "strogatz",
            doc: "q̈ = −(g/ℓ)·sin q − b·q̇/(mℓ²) + u/(mℓ²)",
        }],
        positions: &[0],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        let Pendulum { m, l, g } = self.pendulum;
        let j = m * l * l;
        Vector2::new(x[1], -(g / l) * x[0].sin() - self.b * x[1] / j + u[0] / j)
    }

    fn output(&self, x: &Vector2<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = self.pendulum.l * x[0].sin();
    }

    fn energy_scale(&self) -> f64 {
        self.pendulum.energy_unit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn damped(b: f64) -> DampedPendulum {
        DampedPendulum {
            pendulum: Pendulum {
                m: 2.0,
                l: 1.5,
                g: 9.81,
            },
            b,
        }
    }

    #[test]
    fn f_matches_the_equation_at_a_hand_computed_state() {
        // m = 2, ℓ = 1.5, g = 9.81, b = 0.3, q = 1, q̇ = 0.5, u = 0.2, mℓ² = 4.5:
        // q̈ = −6.54·sin 1 − 0.3·0.5/4.5 + 0.2/4.5
        let dx = damped(0.3).f(0.0, &Vector2::new(1.0, 0.5), &Vector1::new(0.2));
        let expected = -6.54 * 0.841_470_984_807_896_5 - 0.15 / 4.5 + 0.2 / 4.5;
        assert_eq!(dx[0], 0.5);
        assert_relative_eq!(dx[1], expected, max_relative = 1e-14);
    }

    #[test]
    fn without_friction_it_is_the_pendulum() {
        let (x, u) = (Vector2::new(-2.0, 1.5), Vector1::new(0.7));
        let d = damped(0.0);
        assert_relative_eq!(
            d.f(0.0, &x, &u),
            d.pendulum.f(0.0, &x, &u),
            max_relative = 1e-15
        );
    }

    #[test]
    fn the_energy_changes_at_the_power_u_qdot_minus_b_qdot_squared() {
        // dE_m/dt = ∂E/∂q·q̇ + ∂E/∂q̇·q̈ = mgℓ·sin q·q̇ + mℓ²q̇·q̈.
        let d = damped(0.3);
        let Pendulum { m, l, g } = d.pendulum;
        for (q, qdot, u) in [(1.0, 0.5, 0.2), (-2.5, -3.0, 0.0), (0.1, 4.0, -1.0)] {
            let dx = d.f(0.0, &Vector2::new(q, qdot), &Vector1::new(u));
            let power = m * g * l * q.sin() * qdot + m * l * l * qdot * dx[1];
            assert_relative_eq!(
                power,
                u * qdot - d.b * qdot * qdot,
                epsilon = 1e-12,
                max_relative = 1e-12
            );
        }
    }
}
