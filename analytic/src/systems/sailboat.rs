//! The sailboat, seed exercise 1.13 (after Jaulin's model of [JAU 04]).
//!
//! State `(x, y, θ, δv, δg, v, ω)`: the centre of gravity `G` (where the drift is), the
//! heading, the sail and rudder angles, the speed of `G` and the angular velocity; inputs the
//! sail and rudder rates `u1 = δ̇v`, `u2 = δ̇g`. The book's equations:
//!
//! ```text
//! ẋ = v cos θ                                                   (i)
//! ẏ = v sin θ − βV                                              (ii)
//! θ̇ = ω                                                         (iii)
//! δ̇v = u1,  δ̇g = u2                                             (iv), (v)
//! v̇ = (f_v sin δv − f_g sin δg − α_f v²) / m                    (vi)
//! ω̇ = ((ℓ − r_v cos δv) f_v − r_g cos δg f_g − α_θ ω) / J       (vii)
//! f_v = α_v (V cos(θ + δv) − v sin δv)                          (viii)
//! f_g = α_g v sin δg                                            (ix)
//! ```
//!
//! `f_v` and `f_g` are algebraic helper quantities ([`Sailboat::forces`]), not states.
//!
//! **The geometry these equations imply** (checked by re-deriving each term; the scene is built
//! from it):
//! * The true wind is `W = (0, −V)`: it blows towards −y. With the sail along
//!   `s = (cos(θ + δv), sin(θ + δv))` and its normal `n_v = (sin(θ + δv), −cos(θ + δv))`, the
//!   normal component of the apparent wind `W − v·e_θ` is `V cos(θ + δv) − v sin δv`, which is
//!   (viii) divided by `α_v`; its sign fixes `n_v`, and then `⟨W, n_v⟩ = V cos(θ + δv)` holds
//!   only for `W = (0, −V)`. The drift `−βV` in (ii) is also towards −y: *in* the direction of
//!   the wind, as the text says. The text speaks of the drift "when the sail is released"; the
//!   equation applies it always, whatever the sail, and neither the apparent wind nor the
//!   water flow on the rudder sees it (nor the rotation `ω`).
//! * The sail force `f_v·n_v` projects on the axis as `f_v sin δv` (vi). Its moment about `G`
//!   is `(ℓ − r_v cos δv)·f_v` (vii) when the mast is `r_v` *ahead* of `G`, at `G + r_v e_θ`,
//!   and the centre of pressure `ℓ` behind the mast along the sail, at `mast − ℓ·s`.
//! * The rudder, at `G − r_g e_θ`, moves across its normal `n_g = (−sin(θ + δg), cos(θ + δg))`
//!   at `−v sin δg`; the water opposes with `f_g·n_g`, whose axial part is `−f_g sin δg` (vi)
//!   and whose moment about `G` is `−r_g cos δg·f_g` (vii).
//! * The keel's "perfect drift": no acceleration across the axis (the lateral forces are taken
//!   by the keel), so the velocity of `G` relative to the drifting water is `v·e_θ`.

use std::f64::consts::PI;

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, PlanarPath, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

type Vector7 = SVector<f64, 7>;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Sailboat, 7, 2>();

const fn param(
    name: &'static str,
    symbol: &'static str,
    unit: &'static str,
    default: f64,
    domain: Domain,
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        symbol,
        unit,
        default,
        domain,
        doc,
    }
}

/// Defaults: the textbook author's own simulation values (DESIGN.md).
const PARAMS: &[ParamSpec] = &[
    param(
        "V",
        "V",
        "m/s",
        2.0,
        Domain::NonNegative,
        "wind speed; the author's 2 m/s",
    ),
    param(
        "r_g",
        "r_g",
        "m",
        2.0,
        Domain::NonNegative,
        "distance from G to the rudder; the author's 2 m",
    ),
    param(
        "r_v",
        "r_v",
        "m",
        1.0,
        Domain::NonNegative,
        "distance from G to the mast; the author's 1 m",
    ),
    param(
        "alpha_g",
        "α_g",
        "kg/s",
        2000.0,
        Domain::NonNegative,
        "lift of the rudder; the author's 2000",
    ),
    param(
        "alpha_v",
        "α_v",
        "kg/s",
        1000.0,
        Domain::NonNegative,
        "lift of the sail; the author's 1000",
    ),
    param(
        "alpha_f",
        "α_f",
        "kg/m",
        1.0,
        Domain::NonNegative,
        "friction of the hull along its axis (α_f·v²); the author's 1",
    ),
    param(
        "alpha_theta",
        "α_θ",
        "kg*m^2/s",
        6000.0,
        Domain::NonNegative,
        "angular friction (−α_θ·ω); the author's 6000",
    ),
    param(
        "J",
        "J",
        "kg*m^2",
        10000.0,
        Domain::Positive,
        "moment of inertia of the boat; the author's 10000",
    ),
    param(
        "l",
        "ℓ",
        "m",
        1.0,
        Domain::NonNegative,
        "distance from the mast to the sail's centre of pressure; the author's 1 m",
    ),
    param(
        "beta",
        "β",
        "1",
        0.1,
        Domain::NonNegative,
        "drift coefficient (drift speed βV); the author's 0.1",
    ),
    param(
        "m",
        "m",
        "kg",
        300.0,
        Domain::Positive,
        "mass of the boat; the author's 300 kg",
    ),
];

/// The sailboat of exercise 1.13.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sailboat {
    pub wind: f64,
    pub r_g: f64,
    pub r_v: f64,
    pub alpha_g: f64,
    pub alpha_v: f64,
    pub alpha_f: f64,
    pub alpha_theta: f64,
    pub j: f64,
    pub l: f64,
    pub beta: f64,
    pub m: f64,
}

impl Sailboat {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        Sailboat {
            wind: p.get("V"),
            r_g: p.get("r_g"),
            r_v: p.get("r_v"),
            alpha_g: p.get("alpha_g"),
            alpha_v: p.get("alpha_v"),
            alpha_f: p.get("alpha_f"),
            alpha_theta: p.get("alpha_theta"),
            j: p.get("J"),
            l: p.get("l"),
            beta: p.get("beta"),
            m: p.get("m"),
        }
    }

    /// The helper quantities `(f_v, f_g)`: the wind's force on the sail (viii) and the water's
    /// on the rudder (ix), each along the normal of its surface, N.
    pub fn forces(&self, theta: f64, delta_v: f64, delta_g: f64, v: f64) -> (f64, f64) {
        let f_v = self.alpha_v * (self.wind * (theta + delta_v).cos() - v * delta_v.sin());
        let f_g = self.alpha_g * v * delta_g.sin();
        (f_v, f_g)
    }

    /// The drift velocity `(0, −βV)` of (ii), m/s.
    pub fn drift(&self) -> (f64, f64) {
        (0.0, -self.beta * self.wind)
    }
}

impl Model<7, 2> for Sailboat {
    const INFO: ModelInfo = ModelInfo {
        id: "sailboat",
        exercise: "1.13",
        title: "Sailboat",
        kind: Kind::Continuous,
        states: &[
            Var::new("x", "x", "m"),
            Var::new("y", "y", "m"),
            Var::new("theta", "θ", "rad"),
            Var::new("delta_v", "δv", "rad"),
            Var::new("delta_g", "δg", "rad"),
            Var::new("v", "v", "m/s"),
            Var::new("omega", "ω", "rad/s"),
        ],
        inputs: &[Var::new("u1", "u1", "rad/s"), Var::new("u2", "u2", "rad/s")],
        outputs: &[],
        params: PARAMS,
        variants: &[VariantSpec {
            name: "book",
            doc: "equations (i)–(ix) of the solution, as printed",
        }],
        positions: &[0, 1, 2, 3, 4],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    const PATH: Option<PlanarPath> = Some(PlanarPath { x: 0, y: 1 });

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector7, u: &Vector2<f64>) -> Vector7 {
        let (theta, delta_v, delta_g, v, omega) = (x[2], x[3], x[4], x[5], x[6]);
        let (f_v, f_g) = self.forces(theta, delta_v, delta_g, v);
        let vdot = (f_v * delta_v.sin() - f_g * delta_g.sin() - self.alpha_f * v * v) / self.m;
        let omegadot = ((self.l - self.r_v * delta_v.cos()) * f_v
            - self.r_g * delta_g.cos() * f_g
            - self.alpha_theta * omega)
            / self.j;
        Vector7::from([
            v * theta.cos(),
            v * theta.sin() - self.beta * self.wind,
            omega,
            u[0],
            u[1],
            vdot,
            omegadot,
        ])
    }

    fn output(&self, _x: &Vector7, _u: &Vector2<f64>, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![
                (-10.0, 10.0),
                (-10.0, 10.0),
                (-PI, PI),
                (-PI, PI),
                (-PI / 2.0, PI / 2.0),
                (0.0, 3.0),
                (-0.5, 0.5),
            ],
            inputs: vec![(-0.5, 0.5); 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn boat() -> Sailboat {
        Sailboat::from_params(&Params::defaults(&Sailboat::INFO))
    }

    #[test]
    fn f_by_hand_at_the_authors_parameters() {
        // θ = 0, δv = π/2 (sail across the boat), δg = π/6, v = 1, ω = 0.1:
        // f_v = 1000·(2·cos(π/2) − 1·1) = −1000, f_g = 2000·1·½ = 1000;
        // v̇ = (−1000·1 − 1000·½ − 1)/300 = −1501/300;
        // ω̇ = ((1 − 0)·(−1000) − 2·(√3/2)·1000 − 600)/10000.
        let x = Vector7::from([0.0, 0.0, 0.0, PI / 2.0, PI / 6.0, 1.0, 0.1]);
        let dx = boat().f(0.0, &x, &Vector2::new(0.3, -0.2));
        let want = [
            1.0,
            -0.2,
            0.1,
            0.3,
            -0.2,
            -1501.0 / 300.0,
            (-1000.0 - 3f64.sqrt() * 1000.0 - 600.0) / 10000.0,
        ];
        for i in 0..7 {
            assert_relative_eq!(dx[i], want[i], epsilon = 1e-12);
        }
    }

    #[test]
    fn sail_force_is_the_apparent_wind_across_the_sail() {
        // (viii) = α_v·⟨W − v·e_θ, n_v⟩ with W = (0, −V), n_v = (sin(θ+δv), −cos(θ+δv)).
        let b = boat();
        for k in 0..30 {
            let (theta, dv, v) = (-3.0 + 0.2 * k as f64, 1.3 - 0.09 * k as f64, 0.1 * k as f64);
            let n = ((theta + dv).sin(), -(theta + dv).cos());
            let apparent = (-v * theta.cos(), -b.wind - v * theta.sin());
            let (f_v, _) = b.forces(theta, dv, 0.0, v);
            assert_relative_eq!(
                f_v,
                b.alpha_v * (apparent.0 * n.0 + apparent.1 * n.1),
                epsilon = 1e-10
            );
        }
    }
}
