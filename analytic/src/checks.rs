//! Checks of a model's formula itself, at many sampled states: is it linear (the book asks
//! for 1.3, 1.14, 1.15), and do its variants — the formula as printed, an independent
//! derivation — agree?

use serde::Serialize;

use crate::erased::{DynModel, ModelSpec};
use crate::info::SamplingBox;
use crate::params::Params;
use crate::sample::SplitMix64;

/// Relative agreement below which two evaluations of `f` count as equal:
/// `|a − b| ≤ AGREE · (1 + max(|a|, |b|))`.
pub const AGREE: f64 = 1e-10;

/// The outcome of the superposition test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearity {
    pub system: &'static str,
    /// What the harness found; false when no sampled pair lay in the model's domain
    /// (`samples == 0`: untested, never a vacuous pass).
    pub linear: bool,
    /// What the book says, where it says it.
    pub book_says: Option<bool>,
    /// Largest relative residual of `f(αx₁ + βx₂, αu₁ + βu₂) − αf(x₁, u₁) − βf(x₂, u₂)`.
    pub worst_residual: f64,
    /// State and input pair where it was reached (`x₁`, `u₁`).
    pub worst_state: Vec<f64>,
    pub worst_input: Vec<f64>,
    pub samples: usize,
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / (1.0 + a.abs().max(b.abs()))
}

/// Tests superposition of `f` (at t = 0) on `samples` random pairs of states and inputs drawn
/// from the model's sampling box.
///
/// A linear model `f = Ax + Bu` passes with residuals at round-off; an affine one (a constant
/// drift) or a nonlinear one fails. Pairs whose combination leaves the model's domain are
/// skipped (the combination is re-drawn).
pub fn superposition(model: &dyn DynModel, samples: usize, seed: u64) -> Linearity {
    let info = model.info();
    let SamplingBox {
        states: xbox,
        inputs: ubox,
    } = model.sampling_box();
    let mut rng = SplitMix64::new(seed);
    let n = info.n();
    let (mut f1, mut f2, mut f12) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut worst = (0.0f64, Vec::new(), Vec::new());
    let mut done = 0;
    let mut tries = 0;
    while done < samples && tries < samples * 20 {
        tries += 1;
        let (x1, x2) = (rng.point(&xbox), rng.point(&xbox));
        let (u1, u2) = (rng.point(&ubox), rng.point(&ubox));
        let (mut a, mut b) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let (x1, x2) = if model.whole_states() {
            // Counts: whole states combined with whole positive weights stay counts.
            (a, b) = ((a.abs() + 1.0).round(), (b.abs() + 1.0).round());
            (
                x1.iter().map(|v| v.round()).collect(),
                x2.iter().map(|v| v.round()).collect(),
            )
        } else {
            (x1, x2)
        };
        let x12: Vec<f64> = x1.iter().zip(&x2).map(|(p, q)| a * p + b * q).collect();
        let u12: Vec<f64> = u1.iter().zip(&u2).map(|(p, q)| a * p + b * q).collect();
        if [&x1, &x2, &x12]
            .iter()
            .any(|x| model.check_state(x).is_err())
        {
            continue;
        }
        model.f(0.0, &x1, &u1, &mut f1);
        model.f(0.0, &x2, &u2, &mut f2);
        model.f(0.0, &x12, &u12, &mut f12);
        for i in 0..n {
            let r = relative(f12[i], a * f1[i] + b * f2[i]);
            if r > worst.0 || !r.is_finite() {
                worst = (
                    if r.is_finite() { r } else { f64::MAX },
                    x1.clone(),
                    u1.clone(),
                );
            }
        }
        done += 1;
    }
    Linearity {
        system: info.id,
        linear: done > 0 && worst.0 <= AGREE,
        book_says: info.linear_per_book,
        worst_residual: worst.0,
        worst_state: worst.1,
        worst_input: worst.2,
        samples: done,
    }
}

/// Where a variant of a model disagrees with its default variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derivation {
    pub system: &'static str,
    /// The variant compared with the default (`as-printed`, `newton-euler`).
    pub variant: &'static str,
    pub default: &'static str,
    /// True when every component agreed to [`AGREE`] at every sample.
    pub agrees: bool,
    /// One entry per disagreeing component, worst first.
    pub disagreements: Vec<Disagreement>,
    pub samples: usize,
}

/// One component of `f` on which two variants disagree.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disagreement {
    /// The state component whose derivative differs (`thetadot`).
    pub component: &'static str,
    /// Largest relative difference.
    pub worst_relative: f64,
    pub worst_state: Vec<f64>,
    pub worst_input: Vec<f64>,
    /// `f` of the default and of the variant there.
    pub default_value: f64,
    pub variant_value: f64,
}

/// Compares every variant of `spec` with its default at `samples` sampled states and inputs,
/// for the given parameters.
pub fn derivations(
    spec: &ModelSpec,
    params: &Params,
    samples: usize,
    seed: u64,
) -> Vec<Derivation> {
    let info = spec.info;
    let Ok(default) = spec.build(params, 0) else {
        return Vec::new();
    };
    let SamplingBox {
        states: xbox,
        inputs: ubox,
    } = default.sampling_box();
    let n = info.n();
    let mut out = Vec::new();
    for (v, variant) in info.variants.iter().enumerate().skip(1) {
        let Ok(other) = spec.build(params, v) else {
            continue;
        };
        let mut rng = SplitMix64::new(seed);
        let mut worst: Vec<Option<Disagreement>> = vec![None; n];
        let (mut fa, mut fb) = (vec![0.0; n], vec![0.0; n]);
        let mut done = 0;
        for _ in 0..samples * 20 {
            if done == samples {
                break;
            }
            let x = rng.point(&xbox);
            let u = rng.point(&ubox);
            if default.check_state(&x).is_err() {
                continue;
            }
            default.f(0.0, &x, &u, &mut fa);
            other.f(0.0, &x, &u, &mut fb);
            for i in 0..n {
                let r = relative(fa[i], fb[i]);
                let r = if r.is_finite() { r } else { f64::MAX };
                if r > AGREE && worst[i].as_ref().is_none_or(|w| r > w.worst_relative) {
                    worst[i] = Some(Disagreement {
                        component: info.states[i].name,
                        worst_relative: r,
                        worst_state: x.clone(),
                        worst_input: u.clone(),
                        default_value: fa[i],
                        variant_value: fb[i],
                    });
                }
            }
            done += 1;
        }
        let mut disagreements: Vec<Disagreement> = worst.into_iter().flatten().collect();
        disagreements.sort_by(|a, b| b.worst_relative.total_cmp(&a.worst_relative));
        out.push(Derivation {
            system: info.id,
            variant: variant.name,
            default: info.variants[0].name,
            agrees: disagreements.is_empty(),
            disagreements,
            samples: done,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use nalgebra::{SVector, Vector1, Vector2};

    use super::*;
    use crate::error::ModelError;
    use crate::info::{Kind, ModelInfo, Var, VariantSpec};
    use crate::model::Model;

    /// `ẋ = (x₂, −x₁ + c + u)`, with a variant whose second component has a typo (`−2x₁`).
    #[derive(Clone)]
    struct Oscillator {
        drift: f64,
        typo: bool,
    }

    impl Model<2, 1> for Oscillator {
        const INFO: ModelInfo = ModelInfo {
            id: "oscillator",
            exercise: "-",
            title: "test oscillator",
            kind: Kind::Continuous,
            states: &[Var::new("y", "y", "m"), Var::new("ydot", "ẏ", "m/s")],
            inputs: &[Var::new("u", "u", "m/s^2")],
            outputs: &[],
            params: &[],
            variants: &[
                VariantSpec {
                    name: "derived",
                    doc: "",
                },
                VariantSpec {
                    name: "as-printed",
                    doc: "",
                },
            ],
            positions: &[0],
            separable: true,
            energy: None,
            linear_per_book: Some(true),
        };

        fn new(_: &Params, variant: usize) -> Result<Self, ModelError> {
            Ok(Oscillator {
                drift: 0.0,
                typo: variant == 1,
            })
        }

        fn f(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Vector2<f64> {
            let k = if self.typo { 2.0 } else { 1.0 };
            Vector2::new(x[1], -k * x[0] + self.drift + u[0])
        }

        fn output(&self, _: &SVector<f64, 2>, _: &Vector1<f64>, _: &mut [f64]) {}
    }

    static SPEC: ModelSpec = ModelSpec::of::<Oscillator, 2, 1>();

    #[test]
    fn superposition_tells_linear_from_affine() {
        let linear = crate::erased::Erased(Oscillator {
            drift: 0.0,
            typo: false,
        });
        let l = superposition(&linear, 200, 1);
        assert!(l.linear, "residual {}", l.worst_residual);
        assert!(l.worst_residual < 1e-14);
        let affine = crate::erased::Erased(Oscillator {
            drift: 0.3,
            typo: false,
        });
        assert!(!superposition(&affine, 200, 1).linear);
    }

    #[test]
    fn derivations_find_the_typo_and_name_the_component() {
        let d = derivations(&SPEC, &Params::defaults(SPEC.info), 100, 3);
        assert_eq!(d.len(), 1);
        assert!(!d[0].agrees);
        assert_eq!(d[0].variant, "as-printed");
        assert_eq!(d[0].disagreements.len(), 1);
        assert_eq!(d[0].disagreements[0].component, "ydot");
    }
}
