//! The integrator, seed exercise 1.1.
//!
//! The linear system `ẏ = u`. With the state `x = y` the book's representation is
//!
//! ```text
//! ẋ = u,   y = x        A = (0), B = (1), C = (1), D = (0)   (all 1 × 1)
//! ```
//!
//! The harness reads `x` as a position in metres and `u` as a velocity in m/s, which is how the
//! Rapier scene realises it (a body whose velocity is the input).

use nalgebra::Vector1;

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Kind, ModelInfo, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Integrator, 1, 1>();

/// The integrator of exercise 1.1, state `x`, input `u`, output `y = x`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Integrator;

impl Model<1, 1> for Integrator {
    const INFO: ModelInfo = ModelInfo {
        id: "integrator",
        exercise: "1.1",
        title: "Integrator",
        kind: Kind::Continuous,
        states: &[Var::new("x", "x", "m")],
        inputs: &[Var::new("u", "u", "m/s")],
        outputs: &[Var::new("y", "y", "m")],
        params: &[],
        variants: &[VariantSpec {
            name: "as-printed",
            doc: "ẋ = u, y = x (A = 0, B = 1, C = 1, D = 0), as printed",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: Some(true),
    };

    fn new(_params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Integrator)
    }

    #[inline]
    fn f(&self, _t: f64, _x: &Vector1<f64>, u: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(u[0])
    }

    fn output(&self, x: &Vector1<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = x[0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_is_the_input_and_output_the_state() {
        let dx = Integrator.f(0.0, &Vector1::new(3.0), &Vector1::new(-0.25));
        assert_eq!(dx[0], -0.25);
        let mut y = [0.0];
        Integrator.output(&Vector1::new(3.0), &Vector1::new(-0.25), &mut y);
        assert_eq!(y[0], 3.0);
    }
}
