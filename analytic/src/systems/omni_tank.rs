//! The omni robot looped into a tank, seed exercise 1.9, part 2.
//!
//! The book asks for a loop that makes the omni robot behave as the tank model
//!
//! ```text
//! ẋ = v·cos θ,  ẏ = v·sin θ,  θ̇ = u1,  v̇ = u2
//! ```
//!
//! and proposes the controller (its state `v`, its inputs the desired turn rate `u1` and
//! acceleration `u2`)
//!
//! ```text
//! v̇ = u2,   ω = A(θ)·(v·cos θ, v·sin θ, u1)        (as printed)
//! ```
//!
//! which, fed to the printed robot `ẋ = A⁻¹(θ)·ω`, gives the tank model exactly. Fed to the
//! robot as derived, `ẋ = r·A⁻¹(θ)·ω` (see [`omni_robot`](super::omni_robot)), it gives
//! `(ẋ, ẏ, θ̇) = r·(v·cos θ, v·sin θ, u1)`: the loop inherits the printed form's missing `r`.
//! The controller that makes the derived robot a tank is `ω = (1/r)·A(θ)·(v·cos θ, v·sin θ, u1)`.
//!
//! Variants (each computes the looped system through the robot's matrices, so their agreement
//! with the tank model is checked in floating point by the harness, not assumed):
//! * `tank` — the tank model, as printed (the default);
//! * `loop` — the derived robot under `ω = (1/r)·A(θ)·(…)`: equals `tank`;
//! * `loop-as-printed` — the derived robot under the printed `ω = A(θ)·(…)`: off by `r`;
//! * `printed-robot-loop` — the printed robot under the printed controller: equals `tank`.

use nalgebra::{Vector2, Vector3, Vector4};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Kind, ModelInfo, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::systems::omni_robot::{OMNI_PARAMS, OmniGeometry, a_matrix};

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<OmniTank, 4, 2>();

/// Which formula of the looped system `f` evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loop {
    /// The tank model of the book.
    Tank,
    /// Derived robot, controller with `1/r`.
    Derived,
    /// Derived robot, controller as printed.
    PrintedController,
    /// Printed robot, controller as printed.
    PrintedBoth,
}

/// The omni robot looped into a tank, state `(x, y, θ, v)`, inputs `(u1, u2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmniTank {
    pub geometry: OmniGeometry,
    pub formula: Loop,
}

impl OmniTank {
    /// The wheel speeds the loop commands: `ω = (1/r)·A(θ)·(v·cos θ, v·sin θ, u1)`, the
    /// controller that makes the derived robot follow the tank model, or, for the formulas
    /// with the printed controller, `ω = A(θ)·(v·cos θ, v·sin θ, u1)`.
    pub fn controller(&self, theta: f64, v: f64, u1: f64) -> Vector3<f64> {
        let wanted = tank_velocity(theta, v, u1);
        match self.formula {
            Loop::Tank | Loop::Derived => self.geometry.wheel_speeds(theta, &wanted),
            Loop::PrintedController | Loop::PrintedBoth => {
                a_matrix(self.geometry.a, theta) * wanted
            }
        }
    }
}

/// `(v·cos θ, v·sin θ, u1)`, the velocity the loop asks for.
fn tank_velocity(theta: f64, v: f64, u1: f64) -> Vector3<f64> {
    Vector3::new(v * theta.cos(), v * theta.sin(), u1)
}

impl Model<4, 2> for OmniTank {
    const INFO: ModelInfo = ModelInfo {
        id: "omni-tank",
        exercise: "1.9",
        title: "Omni robot looped into a tank",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
            Var::new("v", "v", "m/s"),
        ],
        inputs: &[Var::new("u1", "u1", "rad/s"), Var::new("u2", "u2", "m/s^2")],
        outputs: &[],
        params: OMNI_PARAMS,
        variants: &[
            VariantSpec {
                name: "tank",
                doc: "the tank model ẋ = v cos θ, ẏ = v sin θ, θ̇ = u1, v̇ = u2, as printed",
            },
            VariantSpec {
                name: "loop",
                doc: "derived robot ẋ = r·A⁻¹(θ)·ω under ω = (1/r)·A(θ)·(v cos θ, v sin θ, u1)",
            },
            VariantSpec {
                name: "loop-as-printed",
                doc: "derived robot under the printed controller ω = A(θ)·(v cos θ, v sin θ, u1)",
            },
            VariantSpec {
                name: "printed-robot-loop",
                doc: "printed robot ẋ = A⁻¹(θ)·ω under the printed controller",
            },
        ],
        positions: &[0, 1, 2],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        let formula = match variant {
            0 => Loop::Tank,
            1 => Loop::Derived,
            2 => Loop::PrintedController,
            _ => Loop::PrintedBoth,
        };
        Ok(OmniTank {
            geometry: OmniGeometry::from_params(params)?,
            formula,
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector4<f64>, u: &Vector2<f64>) -> Vector4<f64> {
        let (theta, v) = (x[2], x[3]);
        let wanted = tank_velocity(theta, v, u[0]);
        let printed_controller = || a_matrix(self.geometry.a, theta) * wanted;
        let pose_rate = match self.formula {
            Loop::Tank => wanted,
            Loop::Derived => self
                .geometry
                .velocity(theta, &self.controller(theta, v, u[0])),
            Loop::PrintedController => self.geometry.velocity(theta, &printed_controller()),
            Loop::PrintedBoth => self
                .geometry
                .velocity_as_printed(theta, &printed_controller()),
        };
        Vector4::new(pose_rate[0], pose_rate[1], pose_rate[2], u[1])
    }

    fn output(&self, _x: &Vector4<f64>, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        let pi = std::f64::consts::PI;
        SamplingBox {
            states: vec![(-2.0, 2.0), (-2.0, 2.0), (-pi, pi), (-2.0, 2.0)],
            inputs: vec![(-1.0, 1.0); 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn tank(formula: Loop) -> OmniTank {
        OmniTank {
            geometry: OmniGeometry { r: 0.05, a: 0.2 },
            formula,
        }
    }

    #[test]
    fn tank_model_by_hand() {
        // θ = π/6, v = 2: ẋ = 2·cos(π/6) = √3, ẏ = 2·sin(π/6) = 1.
        let x = Vector4::new(0.0, 0.0, std::f64::consts::FRAC_PI_6, 2.0);
        let dx = tank(Loop::Tank).f(0.0, &x, &Vector2::new(0.3, -0.4));
        assert_relative_eq!(
            dx,
            Vector4::new(3f64.sqrt(), 1.0, 0.3, -0.4),
            epsilon = 1e-15
        );
    }

    #[test]
    fn the_loop_is_the_tank_and_the_printed_controller_is_off_by_r() {
        let x = Vector4::new(0.4, -1.0, 2.2, 1.3);
        let u = Vector2::new(-0.7, 0.2);
        let want = tank(Loop::Tank).f(0.0, &x, &u);
        assert_relative_eq!(tank(Loop::Derived).f(0.0, &x, &u), want, epsilon = 1e-13);
        assert_relative_eq!(
            tank(Loop::PrintedBoth).f(0.0, &x, &u),
            want,
            epsilon = 1e-13
        );
        let off = tank(Loop::PrintedController).f(0.0, &x, &u);
        for i in 0..3 {
            assert_relative_eq!(off[i], 0.05 * want[i], max_relative = 1e-12);
        }
        assert_eq!(off[3], want[3]);
    }
}
