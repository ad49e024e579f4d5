//! The Lagrangian as a third opinion: from `L(q, q̇)` and the generalised forces `Q(q, q̇, u)`,
//! the equations of motion `d/dt ∂L/∂q̇ − ∂L/∂q = Q`, i.e. `M(q, q̇)·q̈ = b` with
//!
//! ```text
//! M_ij = ∂²L/∂q̇_i∂q̇_j,   b_i = Q_i + ∂L/∂q_i − Σ_k ∂²L/∂q̇_i∂q_k · q̇_k
//! ```
//!
//! Every derivative is exact: `L` is evaluated over hyper-dual numbers ([`HyperDual`]) along
//! two chosen directions, which gives first and mixed second derivatives to rounding (no
//! finite differences). `q̈` is then solved by Gaussian elimination with partial pivoting.

use crate::dual::{HyperDual, Scalar};
use crate::expr::Compiled;
use crate::integrate::MAX_STATES;

/// The most coordinates a Lagrangian may have.
pub const MAX_DOF: usize = MAX_STATES / 2;

/// A compiled Lagrangian with its forces and the state layout.
#[derive(Debug, Clone)]
pub struct LagrangianField {
    pub(crate) l: Compiled,
    pub(crate) q: Vec<Compiled>,
    pub(crate) coords: Vec<usize>,
    pub(crate) vels: Vec<usize>,
}

impl LagrangianField {
    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.coords.len()
    }

    /// `M` and `b` at `(x, u, t)`, written into the first `dof` rows and columns.
    pub fn system(
        &self,
        t: f64,
        x: &[f64],
        u: &[f64],
        m: &mut [[f64; MAX_DOF]; MAX_DOF],
        b: &mut [f64; MAX_DOF],
    ) {
        let n = self.dof();
        let mut hx = [HyperDual::constant(0.0); MAX_STATES];
        for (h, &v) in hx.iter_mut().zip(x) {
            *h = HyperDual::constant(v);
        }
        let ht = HyperDual::constant(t);
        let none: [HyperDual; 0] = [];
        let reset = |hx: &mut [HyperDual; MAX_STATES]| {
            for h in hx.iter_mut() {
                h.e1 = 0.0;
                h.e2 = 0.0;
            }
        };
        for i in 0..n {
            for j in i..n {
                reset(&mut hx);
                hx[self.vels[i]].e1 = 1.0;
                hx[self.vels[j]].e2 = 1.0;
                let v = self.l.eval(&hx[..x.len()], &none, ht).e12;
                m[i][j] = v;
                m[j][i] = v;
            }
        }
        for i in 0..n {
            // e1 along q̇_i, e2 along (q̇ in the q slots): e12 = Σ_k ∂²L/∂q̇_i∂q_k·q̇_k.
            reset(&mut hx);
            hx[self.vels[i]].e1 = 1.0;
            for k in 0..n {
                hx[self.coords[k]].e2 = x[self.vels[k]];
            }
            let mixed = self.l.eval(&hx[..x.len()], &none, ht).e12;
            reset(&mut hx);
            hx[self.coords[i]].e1 = 1.0;
            let dl_dq = self.l.eval(&hx[..x.len()], &none, ht).e1;
            b[i] = self.q[i].eval(x, u, t) + dl_dq - mixed;
        }
    }

    /// `dx = (q̇, q̈)` in the file's state layout. `q̈` is NaN where `M` is singular.
    pub fn field(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let mut m = [[0.0; MAX_DOF]; MAX_DOF];
        let mut b = [0.0; MAX_DOF];
        self.system(t, x, u, &mut m, &mut b);
        let n = self.dof();
        let ok = solve(&mut m, &mut b, n);
        for k in 0..n {
            dx[self.coords[k]] = x[self.vels[k]];
            dx[self.vels[k]] = if ok { b[k] } else { f64::NAN };
        }
    }

    /// [`LagrangianField::field`] at `x`, refusing a singular or non-finite `M` in words.
    pub fn field_checked(&self, x: &[f64], u: &[f64]) -> Result<(), String> {
        let mut m = [[0.0; MAX_DOF]; MAX_DOF];
        let mut b = [0.0; MAX_DOF];
        self.system(0.0, x, u, &mut m, &mut b);
        let n = self.dof();
        if m[..n].iter().any(|r| r[..n].iter().any(|v| !v.is_finite()))
            || b[..n].iter().any(|v| !v.is_finite())
        {
            return Err("the equations of motion are not finite at the initial state".into());
        }
        if !solve(&mut m, &mut b, n) {
            return Err(
                "the mass matrix ∂²L/∂q̇² is singular at the initial state: L must hold a kinetic \
                 energy positive in every velocity"
                    .into(),
            );
        }
        Ok(())
    }
}

/// Solves `m·a = b` in place (`a` into `b`) by Gaussian elimination with partial pivoting;
/// false when a pivot is zero relative to the matrix's size (singular).
fn solve(m: &mut [[f64; MAX_DOF]; MAX_DOF], b: &mut [f64; MAX_DOF], n: usize) -> bool {
    let scale = m[..n]
        .iter()
        .flat_map(|r| r[..n].iter())
        .fold(0.0f64, |s, v| s.max(v.abs()));
    if scale.is_nan() || scale <= 0.0 {
        return false;
    }
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap_or(c);
        if m[p][c].abs() <= 1e-14 * scale {
            return false;
        }
        m.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let k = m[r][c] / m[c][c];
            let pivot_row = m[c];
            for (v, p) in m[r][c..n].iter_mut().zip(&pivot_row[c..n]) {
                *v -= k * p;
            }
            b[r] -= k * b[c];
        }
    }
    for c in (0..n).rev() {
        let mut s = b[c];
        for j in c + 1..n {
            s -= m[c][j] * b[j];
        }
        b[c] = s / m[c][c];
    }
    true
}
