//! The car (bicycle model), seed exercise 1.11.
//!
//! `(x, y)` is the middle of the rear axle, `θ` the heading, `δ` the angle of the front wheels
//! to the car's axis, `v` the speed of the middle of the front axle (both front wheels taken at
//! the same speed: one virtual wheel per axle). The inputs are the front wheels' acceleration
//! `u1 = v̇` and the steering rate `u2 = δ̇`. Varignon's formula between the front axle `A` and
//! the rear axle `M`, `v_A = v_M + AM ∧ ω`, in the car frame:
//!
//! ```text
//! (v cos δ, v sin δ, 0) = (v_M, 0, 0) + (−L, 0, 0) ∧ (0, 0, θ̇)  ⇒  v_M = v cos δ,  θ̇ = v sin δ / L
//!
//! ẋ = v cos δ cos θ,  ẏ = v cos δ sin θ,  θ̇ = v sin δ / L,  v̇ = u1,  δ̇ = u2
//! ```
//!
//! Both wheels roll without slipping sideways: the rear axle moves along `θ` (lateral velocity
//! `−ẋ sin θ + ẏ cos θ = 0`) and the front axle along `θ + δ`.

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

type Vector5 = SVector<f64, 5>;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Car, 5, 2>();

/// The wheelbase parameter, shared with the car-trailer.
pub(crate) const WHEELBASE: ParamSpec = ParamSpec {
    name: "L",
    symbol: "L",
    unit: "m",
    default: 2.5,
    domain: Domain::Positive,
    doc: "distance between the front and rear axles; 2.5 m, a compact car",
};

/// The car of exercise 1.11, state `(x, y, θ, v, δ)`, inputs `(u1, u2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    /// Wheelbase, m.
    pub l: f64,
}

impl Car {
    /// `(ẋ, ẏ, θ̇)` of the rear axle for heading `θ`, front-axle speed `v` and steering `δ`.
    pub fn pose_rate(&self, theta: f64, v: f64, delta: f64) -> [f64; 3] {
        let rear_speed = v * delta.cos();
        [
            rear_speed * theta.cos(),
            rear_speed * theta.sin(),
            v * delta.sin() / self.l,
        ]
    }
}

/// The sampling box of the car family: any heading and steering, speeds of a few m/s.
pub(crate) fn car_box(n: usize, angles: &[usize]) -> SamplingBox {
    let pi = std::f64::consts::PI;
    SamplingBox {
        states: (0..n)
            .map(|i| {
                if angles.contains(&i) {
                    (-pi, pi)
                } else {
                    (-5.0, 5.0)
                }
            })
            .collect(),
        inputs: vec![(-1.0, 1.0); 2],
    }
}

impl Model<5, 2> for Car {
    const INFO: ModelInfo = ModelInfo {
        id: "car",
        exercise: "1.11",
        title: "Car (bicycle model)",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
            Var::new("v", "v", "m/s"),
            Var::new("delta", "δ", "rad"),
        ],
        inputs: &[Var::new("u1", "u1", "m/s^2"), Var::new("u2", "u2", "rad/s")],
        outputs: &[],
        params: &[WHEELBASE],
        variants: &[VariantSpec {
            name: "book",
            doc: "ẋ = v cos δ cos θ, ẏ = v cos δ sin θ, θ̇ = v sin δ / L, v̇ = u1, δ̇ = u2, as printed",
        }],
        positions: &[0, 1, 2],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Car { l: params.get("L") })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector5, u: &Vector2<f64>) -> Vector5 {
        let [xd, yd, thetad] = self.pose_rate(x[2], x[3], x[4]);
        Vector5::from([xd, yd, thetad, u[0], u[1]])
    }

    fn output(&self, _x: &Vector5, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        car_box(5, &[2, 4])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::systems::tank::lateral_velocity;
    use approx::assert_relative_eq;

    #[test]
    fn f_by_hand() {
        // L = 2, θ = 0, v = 3, δ = π/6: ẋ = 3·(√3/2), ẏ = 0, θ̇ = 3·½/2 = 0.75.
        let car = Car { l: 2.0 };
        let x = Vector5::from([0.0, 0.0, 0.0, 3.0, std::f64::consts::FRAC_PI_6]);
        let dx = car.f(0.0, &x, &Vector2::new(0.5, -0.2));
        let want = [1.5 * 3f64.sqrt(), 0.0, 0.75, 0.5, -0.2];
        for i in 0..5 {
            assert_relative_eq!(dx[i], want[i], epsilon = 1e-15);
        }
    }

    #[test]
    fn both_axles_roll_without_slipping() {
        let car = Car { l: 2.5 };
        for k in 0..40 {
            let (theta, delta, v) = (-3.0 + 0.15 * k as f64, -1.2 + 0.06 * k as f64, 2.0);
            let [xd, yd, thetad] = car.pose_rate(theta, v, delta);
            assert!(lateral_velocity(theta, xd, yd).abs() < 1e-14);
            // Front axle = rear + L·(cos θ, sin θ): its velocity is (v cos(θ+δ), v sin(θ+δ)).
            let front = (
                xd - car.l * thetad * theta.sin(),
                yd + car.l * thetad * theta.cos(),
            );
            assert!(lateral_velocity(theta + delta, front.0, front.1).abs() < 1e-14);
            assert_relative_eq!(front.0.hypot(front.1), v, max_relative = 1e-14);
        }
    }
}
