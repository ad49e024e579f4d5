//! The car with a trailer, seed exercise 1.12.
//!
//! The trailer is hitched at the middle of the car's rear axle, `(x, y)`, and its own axle is
//! `L_r` behind the hitch, at heading `θ_r`. The hitch moves at the car's rear-axle speed
//! `v_r = v cos δ` along `θ`; the trailer's axle cannot slip sideways, so seen from the trailer
//! the hitch turns it like the front wheel of a car steered by `δ_r = θ − θ_r`:
//!
//! ```text
//! θ̇_r = v_r sin δ_r / L_r = v cos δ sin(θ − θ_r) / L_r
//!
//! ẋ = v cos δ cos θ,  ẏ = v cos δ sin θ,  θ̇ = v sin δ / L,
//! θ̇_r = v cos δ sin(θ − θ_r) / L_r,  v̇ = u1,  δ̇ = u2
//! ```

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;
use crate::systems::car::{Car, WHEELBASE, car_box};

type Vector6 = SVector<f64, 6>;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<CarTrailer, 6, 2>();

/// The car-trailer of exercise 1.12, state `(x, y, θ, θ_r, v, δ)`, inputs `(u1, u2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarTrailer {
    pub car: Car,
    /// Distance from the hitch to the middle of the trailer's axle, m.
    pub l_r: f64,
}

impl Model<6, 2> for CarTrailer {
    const INFO: ModelInfo = ModelInfo {
        id: "car-trailer",
        exercise: "1.12",
        title: "Car with a trailer",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
            Var::new("theta_r", "θr", "rad"),
            Var::new("v", "v", "m/s"),
            Var::new("delta", "δ", "rad"),
        ],
        inputs: &[Var::new("u1", "u1", "m/s^2"), Var::new("u2", "u2", "rad/s")],
        outputs: &[],
        params: &[
            WHEELBASE,
            ParamSpec {
                name: "L_r",
                symbol: "L_r",
                unit: "m",
                default: 2.0,
                domain: Domain::Positive,
                doc: "distance from the hitch to the middle of the trailer's axle; 2 m, a \
                      small luggage trailer",
            },
        ],
        variants: &[VariantSpec {
            name: "book",
            doc: "the car's equations and θ̇r = v cos δ sin(θ − θr)/L_r, as printed",
        }],
        positions: &[0, 1, 2, 3],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(CarTrailer {
            car: Car { l: params.get("L") },
            l_r: params.get("L_r"),
        })
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector6, u: &Vector2<f64>) -> Vector6 {
        let (theta, theta_r, v, delta) = (x[2], x[3], x[4], x[5]);
        let [xd, yd, thetad] = self.car.pose_rate(theta, v, delta);
        let trailer = v * delta.cos() * (theta - theta_r).sin() / self.l_r;
        Vector6::from([xd, yd, thetad, trailer, u[0], u[1]])
    }

    fn output(&self, _x: &Vector6, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        car_box(6, &[2, 3, 5])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::systems::tank::lateral_velocity;
    use approx::assert_relative_eq;

    #[test]
    fn f_by_hand() {
        // L = 2.5, L_r = 2, θ = π/2, θr = π/3, v = 2, δ = 0:
        // ẋ = 0, ẏ = 2, θ̇ = 0, θ̇r = 2·sin(π/6)/2 = 0.5.
        let ct = CarTrailer {
            car: Car { l: 2.5 },
            l_r: 2.0,
        };
        let pi = std::f64::consts::PI;
        let x = Vector6::from([1.0, 1.0, pi / 2.0, pi / 3.0, 2.0, 0.0]);
        let dx = ct.f(0.0, &x, &Vector2::new(0.1, 0.2));
        let want = [0.0, 2.0, 0.0, 0.5, 0.1, 0.2];
        for i in 0..6 {
            assert_relative_eq!(dx[i], want[i], epsilon = 1e-15);
        }
    }

    #[test]
    fn the_trailer_axle_does_not_slip_sideways() {
        // Trailer axle = hitch − L_r·(cos θr, sin θr); its velocity must lie along θr.
        let ct = CarTrailer {
            car: Car { l: 2.5 },
            l_r: 1.7,
        };
        for k in 0..40 {
            let x = Vector6::from([0.0, 0.0, -2.0 + 0.1 * k as f64, 0.3 * k as f64, 1.5, 0.4]);
            let dx = ct.f(0.0, &x, &Vector2::zeros());
            let (tr, trd) = (x[3], dx[3]);
            let axle = (
                dx[0] + ct.l_r * trd * tr.sin(),
                dx[1] - ct.l_r * trd * tr.cos(),
            );
            assert!(lateral_velocity(tr, axle.0, axle.1).abs() < 1e-14);
        }
        assert_relative_eq!(ct.l_r, 1.7);
    }
}
