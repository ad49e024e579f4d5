//! The three containers, seed exercise 1.16 (part 2).
//!
//! Three containers of cross-section 1 m² (the book's simplification: a volume of water *is* a
//! height) with water heights `h₁, h₂, h₃`; canals of section `a` join 1–2 and 2–3, and 1 and 3
//! also drain to the outside; `u₁`, `u₂` are the volumetric inflows into 1 and 3. Torricelli's
//! law (part 1, from Bernoulli's relation) gives the flows
//!
//! ```text
//! Q_1ext = a·√(2g·h₁)       Q_3ext = a·√(2g·h₃)
//! Q_ij   = a·sign(h_i − h_j)·√(2g·|h_i − h_j|)
//! ```
//!
//! and the volume balance of each container the state equations
//!
//! ```text
//! ḣ₁ = −Q_1ext − Q_12 + u₁
//! ḣ₂ =  Q_12 − Q_23
//! ḣ₃ = −Q_3ext + Q_23 + u₂
//! ```
//!
//! The total volume obeys `d/dt(h₁ + h₂ + h₃) = u₁ + u₂ − Q_1ext − Q_3ext` (the canals cancel).
//! The domain is `h ≥ 0` (to [`EMPTY`]); an outlet of an empty container gives nothing
//! (outside the domain — at an integrator's stage below 0 — it stays shut instead of taking
//! `√` of a negative number). The flows are not Lipschitz where a height is 0 or two heights are equal
//! (`d√|Δ|/dΔ → ∞`), which costs the integrators their order there (see the study in
//! `compare`).
//!
//! Equilibria under constant inputs: [`ThreeTanks::equilibrium`] solves `f(h) = 0` by Newton's
//! method, [`ThreeTanks::equilibrium_closed_form`] by the reduction to one scalar equation.
//! The independent formulation is a container network described as data
//! ([`ContainerNetwork`](crate::formulations::container_network::ContainerNetwork)).

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, StateDomain, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<ThreeTanks, 3, 2>();

/// How far below 0 a height may be and still count as an empty container, m: 1 nm of water,
/// far below anything physical and far above where the converged reference lands when a
/// container empties (the exact solution touches 0 with zero slope; DOP853 at
/// rtol = atol = 1e-12 steps across to −1.3e-11 m, measured draining from (0.3, 0.05, 0)).
/// An explicit integrator's overshoot, up to ~(a·√(2g)·dt)² (2e-5 m for explicit Euler at
/// dt = 0.1 s), is still refused.
pub const EMPTY: f64 = 1e-9;

/// Torricelli's flow `a·sign(Δ)·√(2g·|Δ|)` through a canal of section `a` between two water
/// levels `Δ` apart (positive from the higher to the lower).
#[inline]
pub fn torricelli(a: f64, g: f64, delta: f64) -> f64 {
    a * delta.signum() * (2.0 * g * delta.abs()).sqrt()
}

/// The flow `a·√(2g·h)` out of a container holding a height `h` of water, 0 when it is empty
/// (and, outside the domain, when `h < 0`).
#[inline]
pub fn outlet(a: f64, g: f64, h: f64) -> f64 {
    a * (2.0 * g * h.max(0.0)).sqrt()
}

/// The three containers of exercise 1.16, state `(h₁, h₂, h₃)`, inputs `(u₁, u₂)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeTanks {
    /// Section of every canal and outlet `a`, m².
    pub a: f64,
    /// Gravitational acceleration `g`, m/s².
    pub g: f64,
}

/// The outcome of [`ThreeTanks::equilibrium`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newton {
    /// The last iterate.
    pub h: [f64; 3],
    /// Iterations taken.
    pub iterations: usize,
    /// `max_i |f_i(h)|` at the last iterate, m/s.
    pub residual: f64,
    /// Whether the residual fell below the requested tolerance.
    pub converged: bool,
}

impl ThreeTanks {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        ThreeTanks {
            a: p.get("a"),
            g: p.get("g"),
        }
    }

    /// `a·√(2g)`: the flow through a canal or outlet under a head of 1 m, m³/s.
    pub fn conductance(&self) -> f64 {
        self.a * (2.0 * self.g).sqrt()
    }

    /// `(Q_1ext, Q_12, Q_23, Q_3ext)`, m³/s.
    pub fn flows(&self, h: &Vector3<f64>) -> [f64; 4] {
        let ThreeTanks { a, g } = *self;
        [
            outlet(a, g, h[0]),
            torricelli(a, g, h[0] - h[1]),
            torricelli(a, g, h[1] - h[2]),
            outlet(a, g, h[2]),
        ]
    }

    /// The Jacobian `∂f/∂h` where it exists (no empty container, no two equal heights).
    pub fn jacobian(&self, h: &Vector3<f64>) -> Matrix3<f64> {
        let c = self.conductance();
        // d/dΔ of c·sign(Δ)·√|Δ| is c/(2√|Δ|) on both sides; ∞ at Δ = 0.
        let slope = |delta: f64| c / (2.0 * delta.abs().sqrt());
        let (o1, o3) = (slope(h[0]), slope(h[2]));
        let (s12, s23) = (slope(h[0] - h[1]), slope(h[1] - h[2]));
        Matrix3::new(
            -o1 - s12,
            s12,
            0.0,
            s12,
            -s12 - s23,
            s23,
            0.0,
            s23,
            -o3 - s23,
        )
    }

    /// An equilibrium for the constant inputs `u`, by Newton's method on `f(h) = 0` from `h0`,
    /// each step halved until the heights stay ≥ 0 and the residual decreases; stops when
    /// `max|f| ≤ tol` or after `max_iterations`.
    ///
    /// Newton's step is undefined where the Jacobian is (an empty container, two equal
    /// heights); there it stops with `converged == false` — which is what happens at the
    /// equilibrium of equal inflows, where all three heights are equal: `f` behaves like
    /// `−sign(Δ)·√|Δ|`, for which a Newton step from `Δ` lands on `−Δ`.
    pub fn equilibrium(
        &self,
        u: [f64; 2],
        h0: [f64; 3],
        tol: f64,
        max_iterations: usize,
    ) -> Newton {
        let u = Vector2::from(u);
        let mut h = Vector3::from(h0);
        let residual = |h: &Vector3<f64>| self.f(0.0, h, &u).amax();
        let mut r = residual(&h);
        let mut iterations = 0;
        while r > tol && iterations < max_iterations {
            let Some(step) = self.jacobian(&h).lu().solve(&-self.f(0.0, &h, &u)) else {
                break;
            };
            if !step.iter().all(|s| s.is_finite()) {
                break;
            }
            let mut lambda = 1.0;
            let mut accepted = false;
            while lambda > 1e-12 {
                let trial = h + step * lambda;
                if trial.iter().all(|&x| x >= 0.0) && residual(&trial) < r {
                    h = trial;
                    r = residual(&h);
                    accepted = true;
                    break;
                }
                lambda *= 0.5;
            }
            iterations += 1;
            if !accepted {
                break;
            }
        }
        Newton {
            h: h.into(),
            iterations,
            residual: r,
            converged: r <= tol,
        }
    }

    /// The equilibrium for the constant inputs `u ≥ 0`, in closed form.
    ///
    /// At equilibrium `ḣ₂ = 0` makes the two canal flows equal, `c·d` with `c = a·√(2g)` and
    /// `d = sign(h₁ − h₂)·√|h₁ − h₂| = sign(h₂ − h₃)·√|h₂ − h₃|`; then `√h₁ = p − d` and
    /// `√h₃ = q + d` with `p = u₁/c`, `q = u₂/c`, and `h₁ − h₃ = 2d·|d|` leaves the scalar
    /// equation `2d·|d| + 2(p + q)·d = p² − q²`, increasing in `d`: one root, found in closed
    /// form on the side of 0 given by the sign of `p² − q²`. `None` for a negative inflow.
    pub fn equilibrium_closed_form(&self, u: [f64; 2]) -> Option<[f64; 3]> {
        if u[0] < 0.0 || u[1] < 0.0 {
            return None;
        }
        let c = self.conductance();
        let (p, q) = (u[0] / c, u[1] / c);
        let (sum, rhs) = (p + q, p * p - q * q);
        let d = if rhs >= 0.0 {
            (-sum + (sum * sum + 2.0 * rhs).sqrt()) / 2.0
        } else {
            (sum - (sum * sum - 2.0 * rhs).sqrt()) / 2.0
        };
        let h1 = (p - d).powi(2);
        let h3 = (q + d).powi(2);
        Some([h1, h1 - d * d.abs(), h3])
    }
}

impl Model<3, 2> for ThreeTanks {
    const INFO: ModelInfo = ModelInfo {
        id: "three-tanks",
        exercise: "1.16",
        title: "Three containers connected by canals (Torricelli's law)",
        kind: Kind::Continuous,
        states: &[
            Var::new("h1", "h₁", "m"),
            Var::new("h2", "h₂", "m"),
            Var::new("h3", "h₃", "m"),
        ],
        inputs: &[Var::new("u1", "u₁", "m^3/s"), Var::new("u2", "u₂", "m^3/s")],
        outputs: &[],
        params: &[
            ParamSpec {
                name: "a",
                symbol: "a",
                unit: "m^2",
                default: 0.01,
                domain: Domain::Positive,
                doc: "section of the canals and outlets; 0.01 m² (a 10 cm square pipe: 1 m of \
                      water drains from a 1 m² container in ~45 s)",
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
        variants: &[VariantSpec {
            name: "book",
            doc: "ḣ₁ = −Q_1ext − Q_12 + u₁, ḣ₂ = Q_12 − Q_23, ḣ₃ = −Q_3ext + Q_23 + u₂, as printed",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector3<f64>, u: &Vector2<f64>) -> Vector3<f64> {
        let [q1ext, q12, q23, q3ext] = self.flows(x);
        Vector3::new(-q1ext - q12 + u[0], q12 - q23, -q3ext + q23 + u[1])
    }

    fn output(&self, _x: &Vector3<f64>, _u: &Vector2<f64>, _y: &mut [f64]) {}

    /// `h ≥ 0`, with [`EMPTY`] of round-off taken as empty.
    fn check_state(&self, x: &Vector3<f64>) -> Result<(), StateDomain> {
        match x.iter().position(|&h| h < -EMPTY) {
            Some(component) => Err(StateDomain {
                component,
                allowed: "must be >= 0 (a height of water; down to -1e-9 m counts as empty)",
            }),
            None => Ok(()),
        }
    }

    /// Heights in [0, 2] m, inflows in [0, 0.1] m³/s: around the default scenario's.
    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(0.0, 2.0); 3],
            inputs: vec![(0.0, 0.1); 2],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn tanks() -> ThreeTanks {
        ThreeTanks { a: 0.01, g: 9.81 }
    }

    #[test]
    fn f_matches_the_book_at_a_hand_computed_state() {
        // h = (1, 0.5, 0.5), u = (0.05, 0.02), a = 0.01, g = 9.81, c = 0.01·√19.62:
        // Q_1ext = c, Q_12 = c·√0.5, Q_23 = 0, Q_3ext = c·√0.5.
        let c = 0.01 * 19.62f64.sqrt();
        let dx = tanks().f(0.0, &Vector3::new(1.0, 0.5, 0.5), &Vector2::new(0.05, 0.02));
        let s = 0.5f64.sqrt();
        assert_relative_eq!(dx[0], -c - c * s + 0.05, max_relative = 1e-14);
        assert_relative_eq!(dx[1], c * s, max_relative = 1e-14);
        assert_relative_eq!(dx[2], -c * s + 0.02, max_relative = 1e-14);
    }

    #[test]
    fn total_volume_changes_by_inflow_minus_outflow() {
        let t = tanks();
        let (h, u) = (Vector3::new(0.3, 1.7, 0.9), Vector2::new(0.04, 0.01));
        let [q1ext, _, _, q3ext] = t.flows(&h);
        assert_relative_eq!(
            t.f(0.0, &h, &u).sum(),
            u.sum() - q1ext - q3ext,
            max_relative = 1e-14
        );
    }

    #[test]
    fn an_empty_container_gives_nothing_and_stays_finite() {
        let t = tanks();
        let dx = t.f(0.0, &Vector3::new(0.0, 0.0, 0.0), &Vector2::zeros());
        assert_eq!(dx, Vector3::zeros());
        // Outside the domain (an integrator's stage) the outlet stays shut: no NaN.
        let dx = t.f(0.0, &Vector3::new(-1e-3, 0.0, 0.2), &Vector2::zeros());
        assert!(dx.iter().all(|v| v.is_finite()));
        assert_eq!(
            t.check_state(&Vector3::new(0.1, -2e-9, 0.0)),
            Err(StateDomain {
                component: 1,
                allowed: "must be >= 0 (a height of water; down to -1e-9 m counts as empty)"
            })
        );
        assert!(t.check_state(&Vector3::new(-1e-11, 0.0, 0.0)).is_ok());
    }

    #[test]
    fn jacobian_matches_finite_differences_away_from_equal_heights() {
        let t = tanks();
        let (h, u) = (Vector3::new(0.8, 0.5, 0.2), Vector2::new(0.03, 0.01));
        let j = t.jacobian(&h);
        for col in 0..3 {
            let eps = 1e-7;
            let mut hp = h;
            let mut hm = h;
            hp[col] += eps;
            hm[col] -= eps;
            let fd = (t.f(0.0, &hp, &u) - t.f(0.0, &hm, &u)) / (2.0 * eps);
            for row in 0..3 {
                assert_relative_eq!(j[(row, col)], fd[row], max_relative = 1e-7);
            }
        }
    }

    #[test]
    fn newton_and_the_closed_form_agree_and_zero_f() {
        let t = tanks();
        let u = [0.05, 0.02];
        let exact = t.equilibrium_closed_form(u).unwrap();
        let f = t.f(0.0, &Vector3::from(exact), &Vector2::from(u));
        assert!(f.amax() < 1e-15, "closed form residual {}", f.amax());
        let newton = t.equilibrium(u, [1.0, 0.5, 0.2], 1e-14, 50);
        assert!(newton.converged, "{newton:?}");
        for (h, e) in newton.h.iter().zip(&exact) {
            assert_relative_eq!(h, e, max_relative = 1e-12);
        }
        // Inflow into 3 only: the levels fall from 3 to 1 (d < 0).
        let exact = t.equilibrium_closed_form([0.0, 0.03]).unwrap();
        assert!(exact[2] > exact[1] && exact[1] > exact[0]);
        let f = t.f(0.0, &Vector3::from(exact), &Vector2::new(0.0, 0.03));
        assert!(f.amax() < 1e-15);
    }

    #[test]
    fn equal_inflows_give_equal_heights_where_newton_stalls() {
        // u₁ = u₂: h₁ = h₂ = h₃ = (u/c)², on the non-Lipschitz set.
        let t = tanks();
        let u = 0.03;
        let level = (u / t.conductance()).powi(2);
        let exact = t.equilibrium_closed_form([u, u]).unwrap();
        for h in exact {
            assert_relative_eq!(h, level, max_relative = 1e-14);
        }
        let newton = t.equilibrium([u, u], [0.8, 0.5, 0.2], 1e-12, 200);
        assert!(!newton.converged, "{newton:?}");
    }
}
