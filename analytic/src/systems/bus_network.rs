//! The bus network, seed exercise 1.19: a timed event graph, linear in max-plus algebra.
//!
//! Four bus lines (places `p₁…p₄`, each with a minimum transit time) meet at two stations
//! (transitions `t₁`, `t₂`); a transition is crossed when every upstream place holds a token
//! (a bus) that has waited its transit time, and the buses leave in pairs. With `x_i(k)` the
//! time of the `k`-th crossing of `t_i` (`k` is an event number, not a time), the book gives
//!
//! ```text
//! x₁(k+1) = max(x₁(k) + 2, x₂(k) + 5)
//! x₂(k+1) = max(x₁(k) + 3, x₂(k) + 3)
//! ```
//!
//! that is, in max-plus algebra ([`crate::maxplus`]: `⊕ = max`, `⊗ = +`),
//!
//! ```text
//! x(k+1) = A ⊗ x(k),   A = [[2, 5], [3, 3]]
//! ```
//!
//! and, from `x(1) = (0, 0)`, its Table 1.2: `x₁ = 0, 5, 8, 13, 16`, `x₂ = 0, 3, 8, 11, 16`,
//! "a periodicity of 2". Here the entries `a_ij` are parameters (`a11 … a22`); `a_ij = −∞`
//! (ε, `--param a12=-inf`) means no line from `t_j` to `t_i`. A row of ε would leave a
//! transition without an upstream place (`x_i(k+1) = ε`): refused.
//!
//! Figure 1.16 is missing from the seed; the net is reconstructed from the equations: the
//! term `x_j(k) + a_ij` of `x_i(k+1)` is a place from `t_j` to `t_i` with transit time `a_ij`
//! holding one bus — `p₁ = (t₁ → t₁, 2)`, `p₂ = (t₂ → t₁, 5)`, `p₃ = (t₁ → t₂, 3)`,
//! `p₄ = (t₂ → t₂, 3)`, 4 lines and 4 buses as the exercise says. The independent formulation
//! simulates that net's tokens
//! ([`TimedEventGraph`](crate::formulations::event_graph::TimedEventGraph)).
//!
//! The system is not linear in ordinary algebra (the superposition test says so): the book's
//! point is its linearity in max-plus.

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::maxplus::{EPSILON, Matrix};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<BusNetwork, 2, 0>();

/// The empty input vector.
type Vector0 = SVector<f64, 0>;

/// The bus network of exercise 1.19, state `(x₁, x₂)`: crossing times of `t₁`, `t₂`.
#[derive(Debug, Clone, PartialEq)]
pub struct BusNetwork {
    a: Matrix,
    /// 0: `A ⊗ x` by the max-plus module; 1: the two `max` expressions as printed.
    variant: usize,
}

const fn entry(
    name: &'static str,
    symbol: &'static str,
    default: f64,
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        symbol,
        unit: "time",
        default,
        domain: Domain::MaxPlus,
        doc,
    }
}

impl BusNetwork {
    /// The matrix `A`.
    pub fn matrix(&self) -> &Matrix {
        &self.a
    }
}

impl Model<2, 0> for BusNetwork {
    const INFO: ModelInfo = ModelInfo {
        id: "bus-network",
        exercise: "1.19",
        title: "Bus network (timed event graph, max-plus linear)",
        kind: Kind::Discrete,
        // The book gives its timetable without a unit.
        states: &[Var::new("x1", "x₁", "time"), Var::new("x2", "x₂", "time")],
        inputs: &[],
        outputs: &[],
        params: &[
            entry(
                "a11",
                "a₁₁",
                2.0,
                "transit time of line p₁ (t₁ → t₁); 2, the book's",
            ),
            entry(
                "a12",
                "a₁₂",
                5.0,
                "transit time of line p₂ (t₂ → t₁); 5, the book's",
            ),
            entry(
                "a21",
                "a₂₁",
                3.0,
                "transit time of line p₃ (t₁ → t₂); 3, the book's",
            ),
            entry(
                "a22",
                "a₂₂",
                3.0,
                "transit time of line p₄ (t₂ → t₂); 3, the book's",
            ),
        ],
        variants: &[
            VariantSpec {
                name: "max-plus",
                doc: "x(k+1) = A ⊗ x(k), by the max-plus module (part 3)",
            },
            VariantSpec {
                name: "max",
                doc: "x₁(k+1) = max(x₁ + a₁₁, x₂ + a₁₂), x₂(k+1) = max(x₁ + a₂₁, x₂ + a₂₂) (part 2)",
            },
        ],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(params: &Params, variant: usize) -> Result<Self, ModelError> {
        let v = |name| params.get(name);
        let a = Matrix::new(&[&[v("a11"), v("a12")], &[v("a21"), v("a22")]])
            .expect("2×2, and Params admits only finite entries or −∞ under Domain::MaxPlus");
        if let Some(row) = a.empty_row() {
            let r = row + 1;
            return Err(ModelError::OutOfDomain {
                field: format!("parameters a{r}1, a{r}2 (row {r} of A)"),
                value: EPSILON,
                allowed: format!(
                    "a row of ε leaves transition t{r} without an upstream place \
                     (x{r}(k+1) = ε whatever x(k)); give it at least one finite entry"
                ),
            });
        }
        Ok(BusNetwork { a, variant })
    }

    #[inline]
    fn f(&self, _k: f64, x: &Vector2<f64>, _u: &Vector0) -> Vector2<f64> {
        let mut next = Vector2::zeros();
        if self.variant == 0 {
            self.a.mul_vec_into(x.as_slice(), next.as_mut_slice());
        } else {
            let a = |i, j| self.a.get(i, j);
            next[0] = (x[0] + a(0, 0)).max(x[1] + a(0, 1));
            next[1] = (x[0] + a(1, 0)).max(x[1] + a(1, 1));
        }
        next
    }

    fn output(&self, _x: &Vector2<f64>, _u: &Vector0, _y: &mut [f64]) {}

    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(0.0, 20.0); 2],
            inputs: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(overrides: &[(&str, f64)]) -> Result<BusNetwork, ModelError> {
        let o: Vec<(String, f64)> = overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        BusNetwork::new(&Params::resolve(&BusNetwork::INFO, &o)?, 0)
    }

    #[test]
    fn table_1_2_from_both_variants() {
        let params = Params::defaults(&BusNetwork::INFO);
        for variant in 0..2 {
            let bus = BusNetwork::new(&params, variant).unwrap();
            let mut x = Vector2::new(0.0, 0.0);
            let mut rows = vec![x];
            for k in 1..5 {
                x = bus.f(k as f64, &x, &Vector0::zeros());
                rows.push(x);
            }
            let x1: Vec<f64> = rows.iter().map(|x| x[0]).collect();
            let x2: Vec<f64> = rows.iter().map(|x| x[1]).collect();
            assert_eq!(x1, [0.0, 5.0, 8.0, 13.0, 16.0], "variant {variant}");
            assert_eq!(x2, [0.0, 3.0, 8.0, 11.0, 16.0], "variant {variant}");
        }
    }

    #[test]
    fn linear_in_max_plus_not_in_ordinary_algebra() {
        // A ⊗ (α ⊗ x ⊕ β ⊗ y) = α ⊗ (A ⊗ x) ⊕ β ⊗ (A ⊗ y).
        let bus = with(&[]).unwrap();
        let f = |x: Vector2<f64>| bus.f(0.0, &x, &Vector0::zeros());
        let (x, y, alpha, beta) = (Vector2::new(1.0, 7.0), Vector2::new(4.0, -2.0), 3.0, 6.5);
        let combo = (x.add_scalar(alpha)).sup(&y.add_scalar(beta));
        assert_eq!(f(combo), f(x).add_scalar(alpha).sup(&f(y).add_scalar(beta)));
        // Ordinary superposition fails: f(x + y) ≠ f(x) + f(y).
        assert_ne!(f(x + y), f(x) + f(y));
    }

    #[test]
    fn epsilon_entries_remove_lines_and_an_empty_row_is_refused() {
        let bus = with(&[("a12", f64::NEG_INFINITY)]).unwrap();
        // x₁(k+1) = x₁(k) + 2 only.
        let next = bus.f(0.0, &Vector2::new(0.0, 100.0), &Vector0::zeros());
        assert_eq!(next, Vector2::new(2.0, 103.0));
        let e = with(&[("a21", f64::NEG_INFINITY), ("a22", f64::NEG_INFINITY)]).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("a21, a22") && text.contains("t2"), "{text}");
        // NaN and +∞ are not max-plus numbers.
        for bad in [f64::NAN, f64::INFINITY] {
            let e = with(&[("a11", bad)]).unwrap_err().to_string();
            assert!(e.contains("a11") && e.contains("-inf"), "{e}");
        }
    }
}
