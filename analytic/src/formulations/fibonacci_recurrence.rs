//! The Fibonacci system of exercise 1.18 as the recurrence the book derives,
//! `y(k+2) = y(k+1) + y(k)`, in exact integers.
//!
//! The stepper holds `(y(k), y(k+1))`; the book's relations `y(k) = x₁(k) + x₂(k)` and
//! `y(k+1) = x₁(k) + 2x₂(k)` map the state in, and their inverse
//! `x₁(k) = 2y(k) − y(k+1)`, `x₂(k) = y(k+1) − y(k)` maps it back. With `y(0) = y(1) = 1`
//! (the book's initial conditions, `x(0) = (1, 0)`), `y(k) = F(k+1)`.
//!
//! `u64` arithmetic with every addition checked: the step that would need
//! `y(k+2) > u64::MAX` is reported as [`StepError::Overflow`] with its `k` — from
//! `x(0) = (1, 0)`, at k = 92, where `y(93) = F(94) = 19 740 274 219 868 223 167` — never
//! wrapped.

use crate::error::StepError;
use crate::stepper::Clock;
use crate::stepper::Stepper;
use crate::systems::fibonacci::counts;

/// `y(k+2) = y(k+1) + y(k)` over `u64`.
#[derive(Debug, Clone, Default)]
pub struct Recurrence {
    /// `y(k)`.
    y: u64,
    /// `y(k+1)`.
    y_next: u64,
    clock: Clock,
}

impl Recurrence {
    /// A recurrence at `y = 0`; [`Stepper::reset`] sets it.
    pub fn new() -> Self {
        Self::default()
    }

    /// `(y(k), y(k+1))`.
    pub fn outputs(&self) -> (u64, u64) {
        (self.y, self.y_next)
    }

    /// The event number `k`.
    fn k(&self) -> u64 {
        self.clock.t0().round().max(0.0) as u64 + self.clock.ticks()
    }
}

impl Stepper for Recurrence {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        let [x1, x2] = counts(t, x)?;
        // x ≤ 2^53, so x₁ + 2x₂ < 2^55: no overflow.
        self.y = x1 + x2;
        self.y_next = x1 + 2 * x2;
        self.clock = Clock::new(t, 1.0);
        Ok(())
    }

    fn step(&mut self, _u: &[f64]) -> Result<(), StepError> {
        let k = self.k();
        let y2 = self
            .y_next
            .checked_add(self.y)
            .ok_or_else(|| StepError::Overflow {
                k: k + 1,
                reason: format!(
                    "y({}) = y({}) + y({}) = {} + {} exceeds u64::MAX",
                    k + 2,
                    k + 1,
                    k,
                    self.y_next,
                    self.y
                ),
            })?;
        (self.y, self.y_next) = (self.y_next, y2);
        self.clock.tick();
        Ok(())
    }

    fn state(&self, x: &mut [f64]) {
        // In i128: 2·y(k) may exceed u64 near the end of the range.
        let (y, y1) = (self.y as i128, self.y_next as i128);
        x[0] = (2 * y - y1) as f64;
        x[1] = (y1 - y) as f64;
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_is_fibonacci_until_u64_overflows_at_k_92() {
        let mut r = Recurrence::new();
        r.reset(0.0, &[1.0, 0.0]).unwrap();
        assert_eq!(r.outputs(), (1, 1)); // y(0) = y(1) = 1
        // Independent u128 Fibonacci: y(k) = F(k+1).
        let mut fib = vec![0u128, 1];
        for n in 2..100 {
            fib.push(fib[n - 1] + fib[n - 2]);
        }
        for k in 1..=91u64 {
            r.step(&[]).unwrap();
            let (y, y1) = r.outputs();
            assert_eq!(
                (y as u128, y1 as u128),
                (fib[k as usize + 1], fib[k as usize + 2])
            );
        }
        match r.step(&[]) {
            Err(StepError::Overflow { k, reason }) => {
                assert_eq!(k, 92);
                assert!(reason.contains("y(93)"), "{reason}");
                assert!(fib[94] > u64::MAX as u128 && fib[93] <= u64::MAX as u128);
            }
            other => panic!("{other:?}"),
        }
        // Nothing wrapped: the state is still x(91) = (F(90), F(91)).
        let mut x = [0.0; 2];
        r.state(&mut x);
        assert_eq!(x, [fib[90] as f64, fib[91] as f64]);
    }

    #[test]
    fn state_round_trips() {
        let mut r = Recurrence::new();
        r.reset(3.0, &[13.0, 21.0]).unwrap();
        let mut x = [0.0; 2];
        r.state(&mut x);
        assert_eq!(x, [13.0, 21.0]);
    }
}
