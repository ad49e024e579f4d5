//! Max-plus algebra, the algebra in which the bus network of exercise 1.19 is linear.
//!
//! The book (after [BAC 92], Baccelli, Cohen, Olsder, Quadrat, *Synchronization and
//! Linearity*) redefines
//!
//! ```text
//! a ⊕ b = max(a, b)        a ⊗ b = a + b        (2 ⊕ 3 = 3, 2 ⊗ 3 = 5)
//! ```
//!
//! on ℝ ∪ {ε}, ε = −∞: ε is neutral for ⊕ (`max(ε, a) = a`) and absorbing for ⊗
//! (`ε + a = ε`), and e = 0 is neutral for ⊗. There is no inverse for ⊕ (the book's answer to
//! question 4: (ℝ, ⊕) is a monoid, not a group, so (ℝ, ⊕, ⊗) is a dioid, not a ring), which
//! is why Gaussian elimination and determinants do not carry over.
//!
//! A square matrix `A` stands for a weighted directed graph: an arc `j → i` of weight `a_ij`
//! for every entry `a_ij ≠ ε` (in `x(k+1) = A ⊗ x(k)`, `x_i(k+1) = max_j (a_ij + x_j(k))`).
//! For an irreducible `A` (strongly connected graph) the sequence `x(k) = A^k ⊗ x(0)` is
//! eventually periodic: `x(k + c) = λ^c ⊗ x(k) = x(k) + c·λ` for all large `k`, where the
//! eigenvalue `λ` is the largest mean weight of a cycle ([`Matrix::max_cycle_mean`], Karp's
//! algorithm) and the cyclicity `c` is that of the critical graph ([`Matrix::cyclicity`]).
//!
//! ```
//! use analytic::maxplus::Matrix;
//!
//! let a = Matrix::new(&[&[2.0, 5.0], &[3.0, 3.0]])?;
//! assert_eq!(a.mul_vec(&[0.0, 0.0]), vec![5.0, 3.0]);
//! assert_eq!(a.max_cycle_mean(), Some(4.0)); // the cycle 1 → 2 → 1: (5 + 3)/2
//! assert_eq!(a.cyclicity(), Some(2));
//! # Ok::<(), analytic::maxplus::MaxPlusError>(())
//! ```

use std::fmt;

/// ε = −∞, the zero of max-plus algebra.
pub const EPSILON: f64 = f64::NEG_INFINITY;

/// `a ⊕ b = max(a, b)`.
#[inline]
pub fn oplus(a: f64, b: f64) -> f64 {
    a.max(b)
}

/// `a ⊗ b = a + b`, with ε absorbing.
///
/// IEEE arithmetic already gives `−∞ + a = −∞` for every `a` but `+∞`, which the algebra does
/// not contain; the explicit test keeps the rule visible and `+∞` out.
#[inline]
pub fn otimes(a: f64, b: f64) -> f64 {
    if a == EPSILON || b == EPSILON {
        EPSILON
    } else {
        a + b
    }
}

/// Why a max-plus matrix was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaxPlusError {
    /// Rows of unequal length, or not as many rows as columns.
    #[error("a max-plus matrix must be square: row {row} has {got} entries, {expected} expected")]
    NotSquare {
        /// The row (0-based).
        row: usize,
        /// Its number of entries.
        got: usize,
        /// The number of rows.
        expected: usize,
    },
    /// An entry that is neither a finite number nor ε.
    #[error("entry ({row}, {col}) = {}: must be a finite number or -inf (ε)", crate::Num(*value))]
    Entry {
        /// Its row (0-based).
        row: usize,
        /// Its column (0-based).
        col: usize,
        /// Its value.
        value: f64,
    },
}

/// A square max-plus matrix, entries finite or ε.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    n: usize,
    /// Row-major.
    a: Vec<f64>,
}

impl Matrix {
    /// The matrix with these rows (1-based indices in errors, as in the book's `a_ij`).
    pub fn new(rows: &[&[f64]]) -> Result<Self, MaxPlusError> {
        let n = rows.len();
        let mut a = Vec::with_capacity(n * n);
        for (i, row) in rows.iter().enumerate() {
            if row.len() != n {
                return Err(MaxPlusError::NotSquare {
                    row: i + 1,
                    got: row.len(),
                    expected: n,
                });
            }
            for (j, &v) in row.iter().enumerate() {
                if !(v.is_finite() || v == EPSILON) {
                    return Err(MaxPlusError::Entry {
                        row: i + 1,
                        col: j + 1,
                        value: v,
                    });
                }
                a.push(v);
            }
        }
        Ok(Matrix { n, a })
    }

    /// The identity: e = 0 on the diagonal, ε elsewhere.
    pub fn identity(n: usize) -> Self {
        let mut a = vec![EPSILON; n * n];
        for i in 0..n {
            a[i * n + i] = 0.0;
        }
        Matrix { n, a }
    }

    /// Order of the matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Entry `a_ij`, 0-based.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// `A ⊗ x`: `(A ⊗ x)_i = max_j (a_ij + x_j)`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![EPSILON; self.n];
        self.mul_vec_into(x, &mut out);
        out
    }

    /// `A ⊗ x` into `out` (allocation-free).
    pub fn mul_vec_into(&self, x: &[f64], out: &mut [f64]) {
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = (0..self.n).fold(EPSILON, |acc, j| oplus(acc, otimes(self.get(i, j), x[j])));
        }
    }

    /// `A ⊗ B`.
    pub fn mul(&self, b: &Matrix) -> Matrix {
        let n = self.n;
        let mut a = vec![EPSILON; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).fold(EPSILON, |acc, l| {
                    oplus(acc, otimes(self.get(i, l), b.get(l, j)))
                });
            }
        }
        Matrix { n, a }
    }

    /// `A ⊕ B`, entrywise.
    pub fn oplus(&self, b: &Matrix) -> Matrix {
        Matrix {
            n: self.n,
            a: self
                .a
                .iter()
                .zip(&b.a)
                .map(|(&x, &y)| oplus(x, y))
                .collect(),
        }
    }

    /// `A^k` (`A^0` is the identity).
    pub fn pow(&self, k: u32) -> Matrix {
        (0..k).fold(Matrix::identity(self.n), |p, _| p.mul(self))
    }

    /// The first row (0-based) whose entries are all ε: a transition with no upstream place,
    /// whose next firing time would be ε whatever the state.
    pub fn empty_row(&self) -> Option<usize> {
        (0..self.n).find(|&i| (0..self.n).all(|j| self.get(i, j) == EPSILON))
    }

    /// Whether the graph of `A` is strongly connected (every `x_i` eventually depends on every
    /// `x_j`): `A ⊕ A² ⊕ … ⊕ Aⁿ` has no ε entry.
    pub fn is_irreducible(&self) -> bool {
        let mut power = self.clone();
        let mut plus = self.clone();
        for _ in 1..self.n {
            power = power.mul(self);
            plus = plus.oplus(&power);
        }
        plus.a.iter().all(|&v| v != EPSILON)
    }

    /// The largest mean weight of a cycle of the graph of `A` — the max-plus eigenvalue of an
    /// irreducible `A` — by Karp's algorithm; `None` when the graph has no cycle.
    ///
    /// With `D_k = A^k ⊗ 0` (the heaviest walks of exactly `k` arcs ending at each node,
    /// starting anywhere: Karp's super-source), `λ = max_i min_{0≤k<n, D_k(i)≠ε}
    /// (D_n(i) − D_k(i)) / (n − k)` over the nodes with `D_n(i) ≠ ε` (Karp 1978, "A
    /// characterization of the minimum cycle mean in a digraph", with max for min).
    pub fn max_cycle_mean(&self) -> Option<f64> {
        let n = self.n;
        let mut d = vec![vec![0.0; n]];
        for k in 1..=n {
            let next = self.mul_vec(&d[k - 1]);
            d.push(next);
        }
        (0..n)
            .filter(|&i| d[n][i] != EPSILON)
            .map(|i| {
                (0..n)
                    .filter(|&k| d[k][i] != EPSILON)
                    .map(|k| (d[n][i] - d[k][i]) / (n - k) as f64)
                    .fold(f64::INFINITY, f64::min)
            })
            .reduce(f64::max)
    }

    /// The arcs `(j, i)` (0-based, `j → i`) that lie on a cycle of mean `λ` = the maximum cycle
    /// mean: the critical graph. Empty when the graph has no cycle.
    ///
    /// With `B = A ⊗ (−λ)` (no cycle of `B` is positive) and `B⁺ = B ⊕ B² ⊕ … ⊕ Bⁿ` (heaviest
    /// walks), the arc `j → i` is critical when `b_ij + B⁺_ji = 0`: it closes a walk `i ⇝ j` of
    /// weight `−b_ij` into a cycle of weight 0. "= 0" is to [`CRITICAL_TOLERANCE`] relative to
    /// the largest entry (λ is a ratio; its rounding must not cut a critical cycle).
    pub fn critical_arcs(&self) -> Vec<(usize, usize)> {
        let Some(lambda) = self.max_cycle_mean() else {
            return Vec::new();
        };
        let n = self.n;
        let b = Matrix {
            n,
            a: self.a.iter().map(|&v| otimes(v, -lambda)).collect(),
        };
        let mut power = b.clone();
        let mut plus = b.clone();
        for _ in 1..n {
            power = power.mul(&b);
            plus = plus.oplus(&power);
        }
        let scale = self
            .a
            .iter()
            .filter(|v| v.is_finite())
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let tol = CRITICAL_TOLERANCE * scale * n as f64;
        let mut arcs = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let closed = otimes(b.get(i, j), plus.get(j, i));
                if closed != EPSILON && closed.abs() <= tol {
                    arcs.push((j, i));
                }
            }
        }
        arcs
    }

    /// The cyclicity of the critical graph: for each of its strongly connected components the
    /// gcd of its cycle lengths, and the lcm of those. For an irreducible `A`, the eventual
    /// period of `A^k` (`A^(k+c) = λ^c ⊗ A^k` for all large `k`); `None` without a cycle.
    pub fn cyclicity(&self) -> Option<u64> {
        let arcs = self.critical_arcs();
        if arcs.is_empty() {
            return None;
        }
        let n = self.n;
        // Reachability in the critical graph (Floyd–Warshall; n is small).
        let mut reach = vec![vec![false; n]; n];
        for &(j, i) in &arcs {
            reach[j][i] = true;
        }
        for l in 0..n {
            let via = reach[l].clone();
            for row in reach.iter_mut().filter(|row| row[l]) {
                for (r, &v) in row.iter_mut().zip(&via) {
                    *r |= v;
                }
            }
        }
        let mut component = vec![usize::MAX; n];
        let mut cyclicity = 1u64;
        for root in 0..n {
            if component[root] != usize::MAX || !reach[root][root] {
                continue;
            }
            let members: Vec<usize> = (0..n)
                .filter(|&v| v == root || (reach[root][v] && reach[v][root]))
                .collect();
            for &v in &members {
                component[v] = root;
            }
            // Depths by breadth-first search from the root along critical arcs inside the
            // component; every arc j → i then closes cycles whose lengths share the divisor
            // |depth(j) + 1 − depth(i)|, and their gcd is the component's cyclicity.
            let mut depth = vec![i64::MIN; n];
            depth[root] = 0;
            let mut queue = std::collections::VecDeque::from([root]);
            while let Some(j) = queue.pop_front() {
                for &(from, to) in &arcs {
                    if from == j && component[to] == root && depth[to] == i64::MIN {
                        depth[to] = depth[j] + 1;
                        queue.push_back(to);
                    }
                }
            }
            let g = arcs
                .iter()
                .filter(|&&(j, i)| component[j] == root && component[i] == root)
                .fold(0u64, |g, &(j, i)| {
                    gcd(g, (depth[j] + 1 - depth[i]).unsigned_abs())
                });
            cyclicity = lcm(cyclicity, g);
        }
        Some(cyclicity)
    }
}

/// Relative tolerance on "a cycle has the maximum mean" in [`Matrix::critical_arcs`]: integer
/// and decimal matrices give exact zeros or residuals of a few ulps; 1e-9 leaves room for
/// matrices of order ~100 while still telling apart means that differ by 1e-9·max|a_ij|.
pub const CRITICAL_TOLERANCE: f64 = 1e-9;

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn lcm(a: u64, b: u64) -> u64 {
    if a == 0 || b == 0 {
        a.max(b)
    } else {
        a / gcd(a, b) * b
    }
}

impl fmt::Display for Matrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rows: Vec<String> = (0..self.n)
            .map(|i| {
                let row: Vec<String> = (0..self.n)
                    .map(|j| match self.get(i, j) {
                        EPSILON => "ε".to_string(),
                        v => format!("{v}"),
                    })
                    .collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        write!(f, "[{}]", rows.join(", "))
    }
}

/// The eventual behaviour of a sequence of vectors `x(0), x(1), …`: the first `k₀` and the
/// smallest `c` with `x(k + c) = x(k) + c·λ` (the same `λ` in every component) for every `k`
/// from `k₀` to the end of the sequence, checked to `tolerance` (absolute).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodicity {
    /// First index from which the sequence is periodic (the transient).
    pub transient: usize,
    /// Smallest period `c`.
    pub period: usize,
    /// Growth per event `λ` (the cycle time): `(x(k + c) − x(k)) / c`.
    pub growth: f64,
}

/// Finds the eventual periodicity of `x`, trying periods up to `max_period`; `None` when no
/// period fits over at least two full periods at the end of the sequence.
pub fn eventual_periodicity(
    x: &[Vec<f64>],
    max_period: usize,
    tolerance: f64,
) -> Option<Periodicity> {
    let len = x.len();
    for period in 1..=max_period {
        if 3 * period > len {
            break;
        }
        let shift = |k: usize| -> Option<f64> {
            let d: Vec<f64> = x[k + period]
                .iter()
                .zip(&x[k])
                .map(|(a, b)| a - b)
                .collect();
            let first = *d.first()?;
            d.iter()
                .all(|v| (v - first).abs() <= tolerance)
                .then_some(first)
        };
        // The growth over one period, from the end of the sequence.
        let Some(growth) = shift(len - 1 - period) else {
            continue;
        };
        let fits = |k: usize| shift(k).is_some_and(|g| (g - growth).abs() <= tolerance);
        let mut transient = len - 1 - period;
        while transient > 0 && fits(transient - 1) {
            transient -= 1;
        }
        if len - 1 - transient >= 2 * period {
            return Some(Periodicity {
                transient,
                period,
                growth: growth / period as f64,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn book() -> Matrix {
        Matrix::new(&[&[2.0, 5.0], &[3.0, 3.0]]).unwrap()
    }

    #[test]
    fn the_books_examples_and_epsilon_rules() {
        assert_eq!(oplus(2.0, 3.0), 3.0);
        assert_eq!(otimes(2.0, 3.0), 5.0);
        assert_eq!(oplus(EPSILON, -7.0), -7.0);
        assert_eq!(otimes(EPSILON, 1e300), EPSILON);
        assert_eq!(otimes(0.0, 4.0), 4.0); // e = 0
        let x = [1.0, -2.0];
        assert_eq!(Matrix::identity(2).mul_vec(&x), x.to_vec());
    }

    #[test]
    fn matrix_vector_product_reproduces_table_1_2() {
        // x(1) = (0, 0); Table 1.2: x1 = 0, 5, 8, 13, 16 and x2 = 0, 3, 8, 11, 16.
        let a = book();
        let mut x = vec![0.0, 0.0];
        let mut table = vec![x.clone()];
        for _ in 0..4 {
            x = a.mul_vec(&x);
            table.push(x.clone());
        }
        let x1: Vec<f64> = table.iter().map(|x| x[0]).collect();
        let x2: Vec<f64> = table.iter().map(|x| x[1]).collect();
        assert_eq!(x1, [0.0, 5.0, 8.0, 13.0, 16.0]);
        assert_eq!(x2, [0.0, 3.0, 8.0, 11.0, 16.0]);
    }

    #[test]
    fn powers_are_products_and_the_book_matrix_has_period_two() {
        let a = book();
        assert_eq!(a.pow(3), a.mul(&a).mul(&a));
        // A^(k+2) = 8 ⊗ A^k from k = 2 on (λ = 4, cyclicity 2); the matrix has a transient:
        // A³ = [[11, 13], [11, 11]] but 8 ⊗ A = [[10, 13], [11, 11]].
        let shifted = |k: u32| {
            let p = a.pow(k);
            Matrix {
                n: 2,
                a: p.a.iter().map(|v| v + 8.0).collect(),
            }
        };
        assert_eq!(a.pow(4), shifted(2));
        assert_eq!(a.pow(7), shifted(5));
        assert_ne!(a.pow(3), shifted(1));
    }

    #[test]
    fn karp_finds_the_heaviest_cycle_and_epsilon_means_no_arc() {
        assert_eq!(book().max_cycle_mean(), Some(4.0));
        assert!(book().is_irreducible());
        // Self-loops only: the larger one wins.
        let diag = Matrix::new(&[&[1.0, EPSILON], &[EPSILON, 3.5]]).unwrap();
        assert_eq!(diag.max_cycle_mean(), Some(3.5));
        assert_eq!(diag.cyclicity(), Some(1));
        assert!(!diag.is_irreducible());
        // A 3-cycle of weights 1, 2, 6 (mean 3) beside a self-loop of 2.9.
        let ring = Matrix::new(&[
            &[2.9, EPSILON, 6.0],
            &[1.0, EPSILON, EPSILON],
            &[EPSILON, 2.0, EPSILON],
        ])
        .unwrap();
        assert_eq!(ring.max_cycle_mean(), Some(3.0));
        assert_eq!(ring.cyclicity(), Some(3));
        // No cycle at all.
        let dag = Matrix::new(&[&[EPSILON, EPSILON], &[1.0, EPSILON]]).unwrap();
        assert_eq!(dag.max_cycle_mean(), None);
        assert_eq!(dag.cyclicity(), None);
    }

    #[test]
    fn two_critical_cycles_of_lengths_two_and_three_give_cyclicity_one() {
        // Node 0 on a 2-cycle (0 ↔ 1) and a 3-cycle (0 → 2 → 3 → 0), every arc weight 1.
        let e = EPSILON;
        let m = Matrix::new(&[
            &[e, 1.0, e, 1.0],
            &[1.0, e, e, e],
            &[1.0, e, e, e],
            &[e, e, 1.0, e],
        ])
        .unwrap();
        assert_eq!(m.max_cycle_mean(), Some(1.0));
        assert_eq!(m.cyclicity(), Some(1));
    }

    #[test]
    fn empty_rows_and_bad_entries_are_found() {
        let m = Matrix::new(&[&[1.0, 2.0], &[EPSILON, EPSILON]]).unwrap();
        assert_eq!(m.empty_row(), Some(1));
        assert_eq!(book().empty_row(), None);
        assert!(matches!(
            Matrix::new(&[&[1.0, f64::INFINITY], &[0.0, 0.0]]),
            Err(MaxPlusError::Entry { row: 1, col: 2, .. })
        ));
        assert!(matches!(
            Matrix::new(&[&[1.0], &[0.0, 0.0]]),
            Err(MaxPlusError::NotSquare { row: 1, .. })
        ));
        assert_eq!(format!("{m}"), "[[1, 2], [ε, ε]]");
    }

    #[test]
    fn periodicity_of_the_book_sequence() {
        let a = book();
        let mut x = vec![vec![0.0, 0.0]];
        for k in 0..40 {
            let next = a.mul_vec(&x[k]);
            x.push(next);
        }
        let p = eventual_periodicity(&x, 10, 0.0).unwrap();
        // x(k + 2) = x(k) + 8 from the first event on ((0, 0) → (8, 8), (5, 3) → (13, 11)).
        assert_eq!((p.transient, p.period, p.growth), (0, 2, 4.0));
    }
}
