//! The Fibonacci sequence, seed exercise 1.18: rabbit couples on a farm, year by year.
//!
//! At year 0 a single newborn couple; a couple becomes fertile a year after its birth, and each
//! fertile couple gives birth to one couple every year. With `x₁(k)` the newborn couples,
//! `x₂(k)` the fertile ones and `y(k)` all of them:
//!
//! ```text
//! x₁(k+1) = x₂(k)
//! x₂(k+1) = x₁(k) + x₂(k)
//! y(k)    = x₁(k) + x₂(k)          x(0) = (1, 0)
//! ```
//!
//! Eliminating `x` from `y(k)`, `y(k+1) = x₁(k) + 2x₂(k)` and `y(k+2) = 2x₁(k) + 3x₂(k)`
//! gives the recurrence `y(k+2) − y(k+1) − y(k) = 0`, `y(0) = y(1) = 1`: `y(k) = F(k+1)`,
//! the Fibonacci numbers, and `x(k) = (F(k−1), F(k))`.
//!
//! A number of couples is a whole number: the domain is whole numbers in `[0, 2^53]`, the
//! range in which an `f64` holds every whole number. The map is exact up to there; the first
//! state outside it is `x₂(79) = F(79) = 14 472 334 024 676 221 > 2^53` (odd, so not even
//! representable), which a run reports as leaving the domain. The independent formulations
//! count in exact integers
//! ([`RabbitFarm`](crate::formulations::rabbit_farm::RabbitFarm),
//! [`Recurrence`](crate::formulations::fibonacci_recurrence::Recurrence)).

use nalgebra::{SVector, Vector2};

use crate::erased::ModelSpec;
use crate::error::{ModelError, StepError};
use crate::info::{Kind, ModelInfo, SamplingBox, StateDomain, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Fibonacci, 2, 0>();

/// 2^53: every whole number up to here is an `f64`; beyond, only every second one (then every
/// fourth, …).
pub const EXACT_LIMIT: f64 = 9_007_199_254_740_992.0;

/// The empty input vector.
type Vector0 = SVector<f64, 0>;

/// The rabbit farm of exercise 1.18, state `(x₁, x₂)` = (newborn, fertile) couples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fibonacci;

/// Whether `v` is a whole number of couples the model can hold exactly.
pub fn is_count(v: f64) -> bool {
    (0.0..=EXACT_LIMIT).contains(&v) && v.fract() == 0.0
}

/// The state `x` as whole numbers of couples, for the exact formulations; a state outside
/// the domain is refused as [`StepError::LeftDomain`] at time `t`.
pub fn counts(t: f64, x: &[f64]) -> Result<[u64; 2], StepError> {
    let mut out = [0u64; 2];
    for (i, (slot, &v)) in out.iter_mut().zip(x).enumerate() {
        if !is_count(v) {
            return Err(StepError::LeftDomain {
                t,
                reason: format!(
                    "{} = {}: a number of couples is a whole number in [0, 2^53]",
                    Fibonacci::INFO.states[i].name,
                    crate::Num(v)
                ),
            });
        }
        // Exact: a whole number no larger than 2^53.
        *slot = v as u64;
    }
    Ok(out)
}

impl Model<2, 0> for Fibonacci {
    const INFO: ModelInfo = ModelInfo {
        id: "fibonacci",
        exercise: "1.18",
        title: "Fibonacci sequence (rabbit couples)",
        kind: Kind::Discrete,
        states: &[
            Var::new("x1", "x₁", "couples"),
            Var::new("x2", "x₂", "couples"),
        ],
        inputs: &[],
        outputs: &[Var::new("y", "y", "couples")],
        params: &[],
        variants: &[VariantSpec {
            name: "book",
            doc: "x₁(k+1) = x₂(k), x₂(k+1) = x₁(k) + x₂(k), y = x₁ + x₂, as printed",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: None,
    };

    fn new(_params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Fibonacci)
    }

    #[inline]
    fn f(&self, _k: f64, x: &Vector2<f64>, _u: &Vector0) -> Vector2<f64> {
        Vector2::new(x[1], x[0] + x[1])
    }

    fn output(&self, x: &Vector2<f64>, _u: &Vector0, y: &mut [f64]) {
        y[0] = x[0] + x[1];
    }

    fn check_state(&self, x: &Vector2<f64>) -> Result<(), StateDomain> {
        match x.iter().position(|&v| !is_count(v)) {
            Some(component) => Err(StateDomain {
                component,
                allowed: "must be a whole number of couples in [0, 2^53] (beyond 2^53 an f64 \
                          cannot count one by one)",
            }),
            None => Ok(()),
        }
    }

    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(0.0, 1000.0); 2],
            inputs: Vec::new(),
        }
    }

    fn whole_states(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_gives_the_fibonacci_numbers_and_the_recurrence() {
        let mut x = Vector2::new(1.0, 0.0);
        let mut y = Vec::new();
        for k in 0..20 {
            let mut out = [0.0];
            Fibonacci.output(&x, &Vector0::zeros(), &mut out);
            y.push(out[0]);
            x = Fibonacci.f(k as f64, &x, &Vector0::zeros());
        }
        assert_eq!(&y[..8], &[1.0, 1.0, 2.0, 3.0, 5.0, 8.0, 13.0, 21.0]);
        for k in 0..18 {
            assert_eq!(y[k + 2] - y[k + 1] - y[k], 0.0);
        }
    }

    #[test]
    fn f64_is_exact_through_k_78_and_leaves_the_domain_at_79() {
        // Exact integers alongside: x(k) = (F(k−1), F(k)).
        let (mut a, mut b) = (1u64, 0u64);
        let mut x = Vector2::new(1.0, 0.0);
        for k in 1..=79u64 {
            (a, b) = (b, a + b);
            x = Fibonacci.f(k as f64, &x, &Vector0::zeros());
            if k <= 78 {
                assert_eq!((x[0] as u64, x[1] as u64), (a, b), "k = {k}");
                assert!(Fibonacci.check_state(&x).is_ok(), "k = {k}");
            }
        }
        assert_eq!(b, 14_472_334_024_676_221);
        assert!(b as f64 > EXACT_LIMIT && (b as f64) as u64 != b);
        assert_eq!(Fibonacci.check_state(&x).unwrap_err().component, 1);
    }

    #[test]
    fn counts_are_whole_and_non_negative() {
        for bad in [-1.0, 0.5, EXACT_LIMIT * 2.0] {
            assert!(!is_count(bad), "{bad}");
        }
        assert!(is_count(0.0) && is_count(EXACT_LIMIT));
    }
}
