//! Two vector fields of the same system compared at sampled states: the user's `f` against
//! the Lagrangian's, or a file against a built-in model.

use std::fmt;

use analytic::sample::{SplitMix64, draw};
use analytic::{DynModel, Num, SamplingBox};

/// Where two fields differ beyond the tolerance, in words a student reads.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMismatch {
    /// The state component of `ẋ` that differs.
    pub component: &'static str,
    /// Its unit over seconds.
    pub unit: &'static str,
    /// The sampled state and input, named.
    pub at: String,
    /// The first field's value (the one under test).
    pub a: f64,
    /// The second field's value.
    pub b: f64,
    /// Sample number (of `samples`).
    pub sample: usize,
}

impl fmt::Display for FieldMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "f[{}]: your f gives {} and the other formulation {} ({}/s; difference {}) at {} (sample {})",
            self.component,
            Num(self.a),
            Num(self.b),
            self.unit,
            Num(self.a - self.b),
            self.at,
            self.sample
        )
    }
}

/// What a comparison measured when it passed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldAgreement {
    /// Samples compared.
    pub samples: usize,
    /// Largest `|a − b| / (1 + |b|)` over every component and sample.
    pub worst: f64,
}

/// Compares `a` and `b` (same states and inputs) at `samples` states and inputs drawn from
/// `bounds` with `seed`: every component must satisfy `|a − b| ≤ tol·(1 + |b|)`.
/// The error names the first component and state where they differ.
pub fn compare_fields(
    a: &dyn DynModel,
    b: &dyn DynModel,
    bounds: &SamplingBox,
    samples: usize,
    seed: u64,
    tol: f64,
) -> Result<FieldAgreement, FieldMismatch> {
    let info = a.info();
    let n = info.n();
    let mut rng = SplitMix64::new(seed);
    let (mut fa, mut fb) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for sample in 0..samples {
        let Some((x, u)) = draw(a, bounds, &mut rng) else {
            continue;
        };
        a.f(0.0, &x, &u, &mut fa);
        b.f(0.0, &x, &u, &mut fb);
        for i in 0..n {
            let d = (fa[i] - fb[i]).abs() / (1.0 + fb[i].abs());
            if d.is_nan() || d > tol {
                let at = info
                    .states
                    .iter()
                    .zip(&x)
                    .chain(info.inputs.iter().zip(&u))
                    .map(|(v, x)| format!("{} = {}", v.name, Num(*x)))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(FieldMismatch {
                    component: info.states[i].name,
                    unit: info.states[i].unit,
                    at,
                    a: fa[i],
                    b: fb[i],
                    sample,
                });
            }
            worst = worst.max(d);
        }
    }
    Ok(FieldAgreement { samples, worst })
}
