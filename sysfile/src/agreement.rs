//! Two vector fields of the same system compared at sampled states: the user's `f` against
//! the Lagrangian's, or a file against a built-in model.

use std::fmt;

use analytic::sample::{SplitMix64, draw};
use analytic::{DynModel, Num, SamplingBox};

/// Where two fields differ beyond the tolerance, in words a student reads: the component
/// whose difference is largest, and the sampled state where it is largest.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMismatch {
    /// The state component of `ẋ` that differs most.
    pub component: &'static str,
    /// Its unit (the rate is in this unit per second).
    pub unit: &'static str,
    /// The sampled state and input where it differs most, named.
    pub at: String,
    /// The first field's value there (the one under test).
    pub a: f64,
    /// The second field's value there.
    pub b: f64,
    /// Samples (of `samples`) where some component differs beyond the tolerance.
    pub failing: usize,
    /// Samples compared.
    pub samples: usize,
}

impl fmt::Display for FieldMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: your f differs from the other formulation at {} of {} sampled states; largest \
             near {}: your f gives {}, the other {} ({}/s, difference {})",
            self.component,
            self.failing,
            self.samples,
            self.at,
            Num(self.a),
            Num(self.b),
            self.unit,
            Num(self.a - self.b),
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

/// Where the relative difference `d` is largest: component `i` at state `x`, input `u`.
struct Largest {
    d: f64,
    i: usize,
    x: Vec<f64>,
    u: Vec<f64>,
    a: f64,
    b: f64,
}

/// Compares `a` and `b` (same states and inputs) at `samples` states and inputs drawn from
/// `bounds` with `seed`: every component must satisfy `|a − b| ≤ tol·(1 + |b|)`.
/// The error names the component and the state where they differ most.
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
    let mut failing = 0;
    let mut largest: Option<Largest> = None;
    for _ in 0..samples {
        let Some((x, u)) = draw(a, bounds, &mut rng) else {
            continue;
        };
        a.f(0.0, &x, &u, &mut fa);
        b.f(0.0, &x, &u, &mut fb);
        let mut failed = false;
        for i in 0..n {
            let d = (fa[i] - fb[i]).abs() / (1.0 + fb[i].abs());
            // NaN on one side only is a difference; NaN on both is not an agreement either.
            let d = if d.is_nan() { f64::INFINITY } else { d };
            if d > tol {
                failed = true;
            }
            if largest.as_ref().is_none_or(|l| d > l.d) {
                largest = Some(Largest {
                    d,
                    i,
                    x: x.clone(),
                    u: u.clone(),
                    a: fa[i],
                    b: fb[i],
                });
            }
            worst = worst.max(d);
        }
        failing += usize::from(failed);
    }
    match largest {
        Some(Largest {
            i,
            x,
            u,
            a: va,
            b: vb,
            ..
        }) if failing > 0 => {
            let at = info
                .states
                .iter()
                .zip(&x)
                .chain(info.inputs.iter().zip(&u))
                .map(|(v, x)| format!("{} = {}", v.name, Num(*x)))
                .collect::<Vec<_>>()
                .join(", ");
            Err(FieldMismatch {
                component: info.states[i].name,
                unit: info.states[i].unit,
                at,
                a: va,
                b: vb,
                failing,
                samples,
            })
        }
        _ => Ok(FieldAgreement { samples, worst }),
    }
}

/// Samples and tolerance of [`crate::SystemFile::check_lagrangian`]: the 1000 states and
/// 1e-10 (the examples' `f` and Lagrangians agree to 1e-14, rounding; a slip is 1e-1 or more).
pub const LAGRANGIAN_SAMPLES: usize = 1000;
/// See [`LAGRANGIAN_SAMPLES`].
pub const LAGRANGIAN_TOL: f64 = 1e-10;

impl crate::SystemFile {
    /// The file's `f` against its own `[lagrangian]` at [`LAGRANGIAN_SAMPLES`] states of its
    /// sampling box (seeded by `seed`), to [`LAGRANGIAN_TOL`]; `None` without a Lagrangian.
    /// This is the third opinion `xval check` prints.
    pub fn check_lagrangian(&self, seed: u64) -> Option<Result<FieldAgreement, FieldMismatch>> {
        self.lagrangian.as_ref()?;
        let f = self.build_default(0).ok()?;
        let lag = self.build_default(1).ok()?;
        Some(compare_fields(
            &f,
            &lag,
            &f.sampling_box(),
            LAGRANGIAN_SAMPLES,
            seed,
            LAGRANGIAN_TOL,
        ))
    }
}
