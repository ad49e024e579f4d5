//! The electrical circuit of seed exercise 1.15.
//!
//! Figure 1.12 is missing from the seed; the circuit is reconstructed from the three equations
//! the solution starts from (with `i₁` the current in `R₁`, top to bottom):
//!
//! ```text
//! u(t) − v(t) − R₁·i₁(t) = 0          (mesh: source, capacitor, R₁)
//! L·di/dt + R₂·i(t) − R₁·i₁(t) = 0    (mesh: R₁, inductor, R₂)
//! i(t) + i₁(t) − C·dv/dt = 0          (node: the capacitor carries i + i₁)
//! ```
//!
//! so the source `u` drives the capacitor `C` (voltage `v`) in series with `R₁`, and `R₁` is
//! in parallel with the branch `L`–`R₂` carrying `i`; the output is the voltage across `R₂`.
//! Eliminating `i₁` gives the book's state equations and output:
//!
//! ```text
//! dv/dt = −v/(C·R₁) + i/C + u/(C·R₁)
//! di/dt = −v/L − (R₂/L)·i + u/L
//! y     = R₂·i
//! ```
//!
//! The book asks "is this a linear system?" and answers with the linear state representation
//! `ẋ = A·x + B·u`, `y = C·x`; the harness's superposition test reports beside it.
//! The independent formulation solves the three equations as they stand
//! ([`KirchhoffRlc`](crate::formulations::kirchhoff::KirchhoffRlc)).

use nalgebra::{Vector1, Vector2};

use crate::erased::ModelSpec;
use crate::error::ModelError;
use crate::info::{Domain, Kind, ModelInfo, ParamSpec, SamplingBox, Var, VariantSpec};
use crate::model::Model;
use crate::params::Params;

/// The registered model.
pub static SPEC: ModelSpec = ModelSpec::of::<Rlc, 2, 1>();

/// The circuit of exercise 1.15, state `(v, i)`, input `u`, output `y = R₂·i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rlc {
    /// `R₁`, Ω.
    pub r1: f64,
    /// `R₂`, Ω.
    pub r2: f64,
    /// Inductance `L`, H.
    pub l: f64,
    /// Capacitance `C`, F.
    pub c: f64,
}

impl Rlc {
    /// From validated parameters.
    pub fn from_params(p: &Params) -> Self {
        Rlc {
            r1: p.get("R1"),
            r2: p.get("R2"),
            l: p.get("L"),
            c: p.get("C"),
        }
    }
}

impl Model<2, 1> for Rlc {
    const INFO: ModelInfo = ModelInfo {
        id: "rlc",
        exercise: "1.15",
        title: "Electrical (RLC) circuit",
        kind: Kind::Continuous,
        states: &[Var::new("v", "v", "V"), Var::new("i", "i", "A")],
        inputs: &[Var::new("u", "u", "V")],
        outputs: &[Var::new("y", "y", "V")],
        // C·R₁ = 0.1 s, L/R₂ = 10 ms: an underdamped response (eigenvalues −55 ± 89i s⁻¹,
        // 14 Hz) that a millisecond step resolves.
        params: &[
            ParamSpec {
                name: "R1",
                symbol: "R₁",
                unit: "ohm",
                default: 1000.0,
                domain: Domain::Positive,
                doc: "resistance in parallel with the L–R₂ branch; 1 kΩ",
            },
            ParamSpec {
                name: "R2",
                symbol: "R₂",
                unit: "ohm",
                default: 100.0,
                domain: Domain::Positive,
                doc: "resistance in series with L, across which y is taken; 100 Ω",
            },
            ParamSpec {
                name: "L",
                symbol: "L",
                unit: "H",
                default: 1.0,
                domain: Domain::Positive,
                doc: "inductance; 1 H (L/R₂ = 10 ms)",
            },
            ParamSpec {
                name: "C",
                symbol: "C",
                unit: "F",
                default: 1e-4,
                domain: Domain::Positive,
                doc: "capacitance; 100 µF (C·R₁ = 0.1 s)",
            },
        ],
        variants: &[VariantSpec {
            name: "book",
            doc: "i₁ eliminated by hand: v̇ = −v/(CR₁) + i/C + u/(CR₁), i̇ = −v/L − R₂i/L + u/L",
        }],
        positions: &[],
        separable: false,
        energy: None,
        linear_per_book: Some(true),
    };

    fn new(params: &Params, _variant: usize) -> Result<Self, ModelError> {
        Ok(Self::from_params(params))
    }

    #[inline]
    fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
        let Rlc { r1, r2, l, c } = *self;
        let (v, i, u) = (x[0], x[1], u[0]);
        Vector2::new(
            -v / (c * r1) + i / c + u / (c * r1),
            -v / l - (r2 / l) * i + u / l,
        )
    }

    fn output(&self, x: &Vector2<f64>, _u: &Vector1<f64>, y: &mut [f64]) {
        y[0] = self.r2 * x[1];
    }

    /// ±2 V, ±20 mA, ±1 V: the ranges of the default scenario.
    fn sampling_box(&self) -> SamplingBox {
        SamplingBox {
            states: vec![(-2.0, 2.0), (-0.02, 0.02)],
            inputs: vec![(-1.0, 1.0)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn f_and_y_match_the_book_at_a_hand_computed_state() {
        // R₁ = 1000, R₂ = 100, L = 1, C = 1e-4; v = 0.5 V, i = 2 mA, u = 1 V:
        // v̇ = −0.5/0.1 + 0.002/1e-4 + 1/0.1 = −5 + 20 + 10 = 25 V/s
        // i̇ = −0.5 − 0.2 + 1 = 0.3 A/s;  y = 100·0.002 = 0.2 V
        let rlc = Rlc::from_params(&Params::defaults(&Rlc::INFO));
        let (x, u) = (Vector2::new(0.5, 0.002), Vector1::new(1.0));
        let dx = rlc.f(0.0, &x, &u);
        assert_relative_eq!(dx[0], 25.0, max_relative = 1e-14);
        assert_relative_eq!(dx[1], 0.3, max_relative = 1e-14);
        let mut y = [0.0];
        rlc.output(&x, &u, &mut y);
        assert_relative_eq!(y[0], 0.2, max_relative = 1e-15);
    }

    #[test]
    fn the_capacitor_blocks_a_constant_input() {
        // Under a constant u the capacitor carries no current at rest: i + i₁ = 0, and the
        // mesh R₁–L–R₂ gives R₁·i₁ = R₂·i, so i = i₁ = 0 and v = u. f vanishes there.
        let rlc = Rlc::from_params(&Params::defaults(&Rlc::INFO));
        let dx = rlc.f(0.0, &Vector2::new(0.7, 0.0), &Vector1::new(0.7));
        assert_eq!(dx, Vector2::zeros());
    }
}
