//! The tank (a differential-drive robot), seed exercise 1.10.
//!
//! Two parallel crawlers (or wheels) `ℓ` apart, their centre velocities `v1`, `v2` along the
//! tank's axis, their accelerations controlled by two motors: `v̇_i = R·u_i` (`u_i` the angular
//! acceleration of motor `i`, `R` the radius that turns it into a track acceleration). With
//! `(x, y)` the centre of the axle and `θ` the heading, the book chooses the state
//! `(x, y, θ, v1, v2)` — every value of it is a physically possible situation, unlike
//! `(x, y, θ, ẋ, ẏ, θ̇)`, which the non-holonomic constraint `ẏ = ẋ·tan θ` restricts — and finds
//!
//! ```text
//! ẋ = (v1 + v2)/2·cos θ
//! ẏ = (v1 + v2)/2·sin θ
//! θ̇ = (v2 − v1)/ℓ          (Varignon: v2 = v1 + C2C1 ∧ ω, C2C1 = (0, ℓ, 0) in the tank frame)
//! v̇1 = R·u1,  v̇2 = R·u2
//! ```
//!
//! So crawler 1 is on the left (`+ℓ/2` across the axis) and crawler 2 on the right: the tank
//! turns left (`θ̇ > 0`) when the right crawler is faster. The constraint is written here, free
//! of the singularity of `tan θ` at `θ = ±π/2`, as the lateral velocity
//! `−ẋ·sin θ + ẏ·cos θ = 0` ([`lateral_velocity`]).

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

type Vector5 = SVector<f64, 5>;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Tank, 5, 2>();

/// Velocity across a heading `θ`: `−ẋ·sin θ + ẏ·cos θ`, the residual of the non-holonomic
/// constraint `ẏ = ẋ·tan θ` of a wheel that cannot slip sideways, m/s.
pub fn lateral_velocity(theta: f64, xdot: f64, ydot: f64) -> f64 {
    -xdot * theta.sin() + ydot * theta.cos()
}

/// The tank of exercise 1.10, state `(x, y, θ, v1, v2)`, inputs `(u1, u2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tank {
    /// Distance between the two crawlers, m.
    pub l: f64,
    /// Radius turning a motor's angular acceleration into its crawler's acceleration, m.
    pub r: f64,
}

impl Tank {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        Tank {
            l: p.get("l"),
            r: p.get("R"),
        }
    }
}

impl Model<5, 2> for Tank {
    const INFO: ModelInfo = ModelInfo {
        id: "tank",
        exercise: "1.10",
        title: "Tank (two crawlers, differential drive)",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
            Var::new("v1", "v1", "m/s"),
            Var::new("v2", "v2", "m/s"),
        ],
        inputs: &[
            Var::new("u1", "u1", "rad/s^2"),
            Var::new("u2", "u2", "rad/s^2"),
        ],
        outputs: &[],
        params: &[
            ParamSpec {
                name: "l",
                symbol: "ℓ",
                unit: "m",
                default: 0.5,
                domain: Domain::Positive,
                doc: "distance between the two crawlers; 0.5 m, a small tracked robot",
            },
            ParamSpec {
                name: "R",
                symbol: "R",
                unit: "m",
                default: 0.1,
                domain: Domain::Positive,
                doc: "radius of the drive sprockets (v̇_i = R·u_i); 0.1 m",
            },
        ],
        variants: &[VariantSpec {
            name: "book",
            doc: "ẋ = (v1+v2)/2·cos θ, ẏ = (v1+v2)/2·sin θ, θ̇ = (v2−v1)/ℓ, v̇_i = R·u_i, as printed",
        }],
        positions: &[0, 1, 2],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector5, u: &Vector2<f64>) -> Vector5 {
        let (theta, v1, v2) = (x[2], x[3], x[4]);
        let v = 0.5 * (v1 + v2);
        Vector5::from([
            v * theta.cos(),
            v * theta.sin(),
            (v2 - v1) / self.l,
            self.r * u[0],
            self.r * u[1],
        ])
    }

    fn output(&self, _x: &Vector5, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        let pi = std::f64::consts::PI;
        SamplingBox {
            states: vec![
                (-2.0, 2.0),
                (-2.0, 2.0),
                (-pi, pi),
                (-2.0, 2.0),
                (-2.0, 2.0),
            ],
            inputs: vec![(-10.0, 10.0); 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn f_by_hand() {
        // ℓ = 0.5, R = 0.1, θ = π/3, v1 = 1, v2 = 2, u = (3, −4):
        // ẋ = 1.5·½ = 0.75, ẏ = 1.5·√3/2, θ̇ = 1/0.5 = 2, v̇ = (0.3, −0.4).
        let tank = Tank { l: 0.5, r: 0.1 };
        let x = Vector5::from([0.0, 0.0, std::f64::consts::FRAC_PI_3, 1.0, 2.0]);
        let dx = tank.f(0.0, &x, &Vector2::new(3.0, -4.0));
        let want = [0.75, 0.75 * 3f64.sqrt(), 2.0, 0.3, -0.4];
        for i in 0..5 {
            assert_relative_eq!(dx[i], want[i], epsilon = 1e-15);
        }
    }

    #[test]
    fn the_tank_never_moves_sideways() {
        let tank = Tank { l: 0.7, r: 0.2 };
        for k in 0..50 {
            let theta = -3.0 + 0.123 * k as f64;
            let x = Vector5::from([1.0, 2.0, theta, 0.3 * k as f64, -1.0]);
            let dx = tank.f(0.0, &x, &Vector2::new(1.0, 1.0));
            assert!(lateral_velocity(theta, dx[0], dx[1]).abs() < 1e-14);
        }
    }
}
