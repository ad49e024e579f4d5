//! The RLC circuit of exercise 1.15 as the equations the book starts from, not as the state
//! equations it derives from them.
//!
//! Unknowns `w = (dv/dt, di/dt, i₁)` — the two derivatives and the algebraic current in `R₁` —
//! and the three Kirchhoff equations as they stand, rearranged only to put the unknowns left:
//!
//! ```text
//!                  R₁·i₁ = u − v          u(t) − v(t) − R₁·i₁(t) = 0     (mesh)
//!     L·di/dt    − R₁·i₁ = −R₂·i          L·di/dt + R₂·i(t) − R₁·i₁(t) = 0 (mesh)
//!     C·dv/dt    −    i₁ = i              i(t) + i₁(t) − C·dv/dt = 0     (node)
//! ```
//!
//! solved by an LU decomposition with partial pivoting at every evaluation of `f` (the matrix
//! has determinant `−R₁·L·C`, never 0 for positive parameters). Nothing of the book's
//! elimination of `i₁` is used, so a slip in that elimination would show as a disagreement.

use nalgebra::{Matrix3, Vector1, Vector2, Vector3};

use crate::error::ModelError;
use crate::info::{ModelInfo, SamplingBox};
use crate::model::Model;
use crate::params::Params;
use crate::systems::rlc::Rlc;

/// The circuit's raw Kirchhoff equations, as a vector field over the book's state `(v, i)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KirchhoffRlc(pub Rlc);

impl KirchhoffRlc {
    /// Solves the three equations for `(dv/dt, di/dt, i₁)` at state `(v, i)` and input `u`.
    pub fn solve(&self, v: f64, i: f64, u: f64) -> Vector3<f64> {
        let Rlc { r1, r2, l, c } = self.0;
        #[rustfmt::skip]
        let m = Matrix3::new(
            0.0, 0.0,  r1,
            0.0, l,   -r1,
            c,   0.0, -1.0,
        );
        m.lu()
            .solve(&Vector3::new(u - v, -r2 * i, i))
            .expect("det = −R₁·L·C ≠ 0: the parameters are positive")
    }
}

impl Model<2, 1> for KirchhoffRlc {
    const INFO: ModelInfo = <Rlc as Model<2, 1>>::INFO;

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(KirchhoffRlc(Rlc::from_params(params)))
    }

    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        let w = self.solve(x[0], x[1], u[0]);
        Vector2::new(w[0], w[1])
    }

    fn output(&self, x: &Vector2<f64>, u: &Vector1<f64>, y: &mut [f64]) {
        self.0.output(x, u, y);
    }

    fn sampling_box(&self) -> SamplingBox {
        self.0.sampling_box()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::SplitMix64;

    #[test]
    fn agrees_with_the_book_elimination_at_sampled_states() {
        // Also at parameters far from the defaults (stiff and loose circuits).
        let mut rng = SplitMix64::new(15);
        for (r1, r2, l, c) in [(1e3, 100.0, 1.0, 1e-4), (2.0, 1e4, 1e-3, 1e-9)] {
            let book = Rlc { r1, r2, l, c };
            let raw = KirchhoffRlc(book);
            for _ in 0..200 {
                let x = Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-0.02, 0.02));
                let u = Vector1::new(rng.uniform(-1.0, 1.0));
                let (a, b) = (book.f(0.0, &x, &u), raw.f(0.0, &x, &u));
                for k in 0..2 {
                    let scale = 1.0 + a[k].abs().max(b[k].abs());
                    assert!((a[k] - b[k]).abs() <= 1e-13 * scale, "{a} vs {b} at {x}");
                }
            }
        }
    }

    #[test]
    fn the_algebraic_current_satisfies_all_three_equations() {
        let rlc = Rlc {
            r1: 1e3,
            r2: 100.0,
            l: 1.0,
            c: 1e-4,
        };
        let (v, i, u) = (0.4, -0.003, 0.9);
        let w = KirchhoffRlc(rlc).solve(v, i, u);
        let (vdot, idot, i1) = (w[0], w[1], w[2]);
        assert!((u - v - rlc.r1 * i1).abs() < 1e-15);
        assert!((rlc.l * idot + rlc.r2 * i - rlc.r1 * i1).abs() < 1e-15);
        assert!((i + i1 - rlc.c * vdot).abs() < 1e-15);
    }
}
