//! One-step (local) error over the state space: from many sampled states, one engine step
//! against one reference step of the same `dt`, and the engine's effective vector field
//! `(x₁ − x₀)/dt` against `f(x₀, u)`.
//!
//! Unlike a trajectory comparison, this compares engine and model even where trajectories must
//! diverge (an upright cart-pole), and state by state: the worst state is reported. For a
//! continuous-time model the step error of a first-order engine falls as `dt²` and its field
//! error as `dt` (the fitted slopes are reported); a discrete-time system is compared over one
//! tick of its map (no field: there is no `dt` to refine).
//!
//! States and inputs are drawn uniformly from the model's sampling box with a seeded
//! [`SplitMix64`]: the same seed gives the same samples, for every flavour and step.

use std::time::Instant;

use analytic::sample::SplitMix64;
use analytic::{Kind, SamplingBox};
use rapier_scenes::{EngineSettings, Flavour};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::scenario::MAX_PASSES;
use crate::stats::{LogLogFit, fit_loglog};
use crate::text::{round, sci, table};

/// Samples of the modest default.
pub const MODEST_SAMPLES: usize = 200;

/// The most sampled states a study takes: 10⁴ take about a second, and every sample is kept
/// for the distribution.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Seed of the modest default.
pub const DEFAULT_SEED: u64 = 0x0E57_E9E4_4011;

/// Step ladder of the modest default for a continuous-time model, as multiples of the
/// scenario's `dt`.
pub const MODEST_LADDER: [f64; 3] = [1.0, 0.25, 0.0625];

/// The modest ladder and one rung more, `dt/64`: where a field error that stops falling below
/// `dt/16` shows (the sailboat's rig mass did, see `rapier_scenes::scenes::sailboat`).
pub const FINE_LADDER: [f64; 4] = [1.0, 0.25, 0.0625, 0.015625];

/// What to sample.
#[derive(Clone)]
pub struct LocalSpec {
    pub samples: usize,
    pub seed: u64,
    /// Steps, s (one, the scenario's, for a discrete-time model).
    pub dts: Vec<f64>,
    /// Substeps per step.
    pub substeps: usize,
    pub flavours: Vec<&'static Flavour>,
    /// Measure the engine's second step from each sampled state (the first serving as
    /// warm-up), the reference starting from the state after the first. A freshly built Rapier
    /// scene has no warm-start impulses, so its first step solves its constraints less well
    /// than every later one; the default, cold, measures that first step, the step the state
    /// alone determines.
    pub warm: bool,
}

impl LocalSpec {
    /// [`MODEST_SAMPLES`] states at `dt·{1, 1/4, 1/16}` (continuous) or at `dt` (discrete),
    /// the scenario's substeps, every flavour.
    pub fn modest(scenario: &Resolved) -> Self {
        let dt = scenario.engine.dt;
        LocalSpec {
            samples: MODEST_SAMPLES,
            seed: DEFAULT_SEED,
            dts: match scenario.model.info().kind {
                Kind::Continuous => MODEST_LADDER.iter().map(|k| k * dt).collect(),
                Kind::Discrete => vec![dt],
            },
            substeps: scenario.engine.substeps,
            flavours: scenario.system.flavours.iter().collect(),
            warm: false,
        }
    }
}

/// The distribution of an error over the samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Distribution {
    pub median: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    pub max: f64,
    /// State and input at which `max` was reached.
    pub worst_state: Vec<f64>,
    pub worst_input: Vec<f64>,
}

/// The distribution of one state component's step error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentDistribution {
    pub name: &'static str,
    pub unit: &'static str,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
}

/// One flavour at one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalAtStep {
    pub dt: f64,
    pub substeps: usize,
    /// `max_i |x₁,engine − x₁,ref|` after one step.
    pub step: Distribution,
    pub components: Vec<ComponentDistribution>,
    /// `max_i |(x₁,engine − x₀)/dt − f(x₀, u)|`; `None` for a discrete-time model.
    pub field: Option<Distribution>,
    /// The field error of each state component, in its unit per second (book order; empty
    /// for a discrete-time model).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub field_components: Vec<Distribution>,
    /// Samples on which a side failed (left the domain, became non-finite), and the first
    /// reason.
    pub failed: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
}

/// One flavour over the step ladder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalFlavour {
    pub flavour: &'static str,
    pub steps: Vec<LocalAtStep>,
    /// Slope of the median step error against `dt` (2 for a first-order engine).
    pub step_order: Option<LogLogFit>,
    /// Slope of the median field error against `dt` (≥ 1: the field tends to `f`).
    pub field_order: Option<LogLogFit>,
    /// Slope of the median field error between the two finest steps: the fit over the whole
    /// ladder can exceed [`FIELD_SLOPE`] while the error has stopped falling at its end.
    pub finest_field_slope: Option<f64>,
    /// Every step agreed with the reference to round-off (an engine that integrates the model
    /// exactly): the field error is then round-off divided by dt, and says nothing.
    pub exact: bool,
    /// The effective field tends to `f` as dt → 0: the fitted slope and the slope between the
    /// two finest steps both exceed [`FIELD_SLOPE`], or the steps are exact.
    pub tends_to_f: bool,
    pub finding: String,
}

/// Above this slope of the field error against dt, the engine's field tends to `f`.
pub const FIELD_SLOPE: f64 = 0.5;

/// A step error at or below this (absolute, SI) is round-off for the scales of the chapter.
pub const ROUND_OFF: f64 = 1e-12;

/// A field error at or below this (SI per second) is round-off divided by the step.
pub const FIELD_ROUND_OFF: f64 = 1e-9;

/// A one-step error study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub kind: Kind,
    pub samples: usize,
    pub seed: u64,
    /// Each sample's second step was measured (see [`LocalSpec::warm`]).
    pub warm: bool,
    pub sampling_box: SamplingBoxEcho,
    pub flavours: Vec<LocalFlavour>,
    pub timings: LocalTimings,
}

/// The sampling box, for the record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplingBoxEcho {
    pub states: Vec<[f64; 2]>,
    pub inputs: Vec<[f64; 2]>,
}

/// Wall-clock seconds, apart from the deterministic fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocalTimings {
    pub total: f64,
}

impl LocalReport {
    /// The human table: one row per flavour and step.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): one engine step against one reference step from {} sampled \
             states (seed {}){}\nerrors are max_i over the state components; field = \
             (x₁ − x₀)/dt − f(x₀, u)\n\n",
            self.system,
            self.exercise,
            self.samples,
            self.seed,
            if self.warm {
                ", each after one warm-up step"
            } else {
                ""
            }
        );
        let rows: Vec<Vec<String>> = self
            .flavours
            .iter()
            .flat_map(|f| {
                f.steps.iter().map(move |s| {
                    vec![
                        f.flavour.to_string(),
                        format!("{:.3e}/{}", s.dt, s.substeps),
                        sci(Some(s.step.median)),
                        sci(Some(s.step.p95)),
                        sci(Some(s.step.max)),
                        format!("{:?}", round(&s.step.worst_state)),
                        sci(s.field.as_ref().map(|d| d.median)),
                        sci(s.field.as_ref().map(|d| d.max)),
                        s.failed.to_string(),
                    ]
                })
            })
            .collect();
        out.push_str(&table(
            &[
                "flavour",
                "dt/substeps",
                "step median",
                "step p95",
                "step max",
                "worst state",
                "field median",
                "field max",
                "failed",
            ],
            &rows,
        ));
        for f in &self.flavours {
            out.push_str(&format!("{}: {}\n", f.flavour, f.finding));
        }
        out
    }
}

/// Samples `spec.samples` states and inputs from the model's box (skipping states outside
/// its domain) and compares one step of each flavour with one reference step.
pub fn local(scenario: &Resolved, spec: &LocalSpec) -> Result<LocalReport, ScenarioError> {
    let started = Instant::now();
    let model = &scenario.model;
    let info = model.info();
    if spec.samples == 0 {
        return Err(ScenarioError::field("samples", 0, "must be >= 1"));
    }
    if spec.samples > MAX_SAMPLES {
        return Err(ScenarioError::field(
            "samples",
            spec.samples,
            format!("at most {MAX_SAMPLES} (10⁴ take about a second)"),
        ));
    }
    if spec.dts.is_empty() {
        return Err(ScenarioError::field(
            "dt",
            "(none)",
            "give at least one step",
        ));
    }
    let e = &scenario.engine;
    let steps = (spec.samples * spec.dts.len() * spec.flavours.len()) as f64
        * if spec.warm { 2.0 } else { 1.0 };
    let passes =
        steps * spec.substeps as f64 * (1 + e.pgs_iterations + e.stabilization_iterations) as f64;
    if passes > MAX_PASSES {
        return Err(ScenarioError::field(
            "substeps",
            spec.substeps,
            format!(
                "{} engine steps × substeps × (1 + PGS + stabilisation) = {passes:.1e} solver \
                 passes; at most {MAX_PASSES:.1e} are allowed",
                analytic::Num(steps)
            ),
        ));
    }
    let bounds = model.sampling_box();
    let points = sample(scenario, &bounds, spec.samples, spec.seed);
    let flavours = spec
        .flavours
        .iter()
        .map(|flavour| {
            measure(
                scenario,
                flavour,
                &points,
                &spec.dts,
                spec.substeps,
                spec.warm,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(LocalReport {
        system: info.id,
        exercise: info.exercise,
        kind: info.kind,
        samples: spec.samples,
        seed: spec.seed,
        warm: spec.warm,
        sampling_box: SamplingBoxEcho {
            states: bounds.states.iter().map(|&(a, b)| [a, b]).collect(),
            inputs: bounds.inputs.iter().map(|&(a, b)| [a, b]).collect(),
        },
        flavours,
        timings: LocalTimings {
            total: started.elapsed().as_secs_f64(),
        },
    })
}

/// A state and the input held over the step from it.
pub type Point = (Vec<f64>, Vec<f64>);

/// One flavour over the steps `dts` from the given `points` (box samples for [`local`],
/// states along a trajectory for [`crate::agreement`]): one engine step (the second, after a
/// warm-up step, when `warm`) against one reference step, and the effective field against `f`.
/// Scenes are built from the scenario's scene parameters, the model from its own.
pub fn measure(
    scenario: &Resolved,
    flavour: &Flavour,
    points: &[Point],
    dts: &[f64],
    substeps: usize,
    warm: bool,
) -> Result<LocalFlavour, ScenarioError> {
    let model = &scenario.model;
    let info = model.info();
    let n = info.n();
    let mut steps = Vec::new();
    for &dt in dts {
        let engine = EngineSettings {
            dt,
            substeps,
            ..scenario.engine
        };
        let mut scene = (flavour.build)(&scenario.scene_params, &engine)?;
        let mut reference = model.reference(dt, scenario.reference);
        let mut step_errors = Vec::with_capacity(points.len());
        let mut field_errors = Vec::with_capacity(points.len());
        let mut component_errors = vec![Vec::with_capacity(points.len()); n];
        let mut component_fields = vec![Vec::with_capacity(points.len()); n];
        let (mut xe, mut xr, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut failed, mut first_failure) = (0, None);
        let mut start = vec![0.0; n];
        for (k, (x0, u)) in points.iter().enumerate() {
            let mut stepped = scene.reset(0.0, x0);
            start.copy_from_slice(x0);
            if warm {
                stepped = stepped.and_then(|()| scene.step(u));
                scene.state(&mut start);
            }
            let x0 = &start;
            let stepped = stepped
                .and_then(|()| scene.step(u))
                .and_then(|()| reference.reset(scene.time() - dt, x0))
                .and_then(|()| reference.step(u));
            if let Err(e) = stepped {
                failed += 1;
                first_failure.get_or_insert_with(|| format!("sample {k} at {x0:?}: {e}"));
                continue;
            }
            scene.state(&mut xe);
            reference.state(&mut xr);
            let mut worst = 0.0f64;
            for i in 0..n {
                let e = (xe[i] - xr[i]).abs();
                component_errors[i].push((e, k));
                worst = worst.max(e);
            }
            step_errors.push((worst, k));
            if info.kind == Kind::Continuous {
                model.f(0.0, x0, u, &mut f);
                let mut field = 0.0f64;
                for i in 0..n {
                    let e = ((xe[i] - x0[i]) / dt - f[i]).abs();
                    component_fields[i].push((e, k));
                    field = field.max(e);
                }
                field_errors.push((field, k));
            }
        }
        if step_errors.is_empty() {
            return Err(ScenarioError::field(
                "samples",
                points.len(),
                format!(
                    "every sample failed for flavour {}: {}",
                    flavour.name,
                    first_failure.unwrap_or_default()
                ),
            ));
        }
        steps.push(LocalAtStep {
            dt,
            substeps,
            step: distribution(&mut step_errors, points),
            components: info
                .states
                .iter()
                .zip(&mut component_errors)
                .map(|(var, errors)| {
                    let d = distribution(errors, points);
                    ComponentDistribution {
                        name: var.name,
                        unit: var.unit,
                        median: d.median,
                        p95: d.p95,
                        max: d.max,
                    }
                })
                .collect(),
            field: (!field_errors.is_empty()).then(|| distribution(&mut field_errors, points)),
            field_components: if field_errors.is_empty() {
                Vec::new()
            } else {
                component_fields
                    .iter_mut()
                    .map(|errors| distribution(errors, points))
                    .collect()
            },
            failed,
            first_failure,
        });
    }
    Ok(summarise(flavour.name, steps))
}

/// `samples` states inside the model's domain and inputs, from the box.
fn sample(scenario: &Resolved, bounds: &SamplingBox, samples: usize, seed: u64) -> Vec<Point> {
    let mut rng = SplitMix64::new(seed);
    (0..samples)
        .map_while(|_| analytic::sample::draw(scenario.model.as_ref(), bounds, &mut rng))
        .collect()
}

/// Median, p95 (nearest rank) and max of `(error, sample index)`, with the worst sample.
fn distribution(errors: &mut [(f64, usize)], points: &[Point]) -> Distribution {
    errors.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let rank =
        |q: f64| errors[((q * errors.len() as f64).ceil() as usize).clamp(1, errors.len()) - 1].0;
    let (max, worst) = errors[errors.len() - 1];
    Distribution {
        median: rank(0.5),
        p95: rank(0.95),
        max,
        worst_state: points[worst].0.clone(),
        worst_input: points[worst].1.clone(),
    }
}

fn summarise(flavour: &'static str, steps: Vec<LocalAtStep>) -> LocalFlavour {
    let dts: Vec<f64> = steps.iter().map(|s| s.dt).collect();
    let fit = |values: Vec<f64>| {
        (values.len() >= 2)
            .then(|| fit_loglog(&dts, &values))
            .flatten()
    };
    let step_order = fit(steps.iter().map(|s| s.step.median).collect());
    let field_medians: Vec<f64> = steps
        .iter()
        .filter_map(|s| s.field.as_ref().map(|f| f.median))
        .collect();
    let finest_field_slope = match (&dts[..], &field_medians[..]) {
        ([.., h1, h2], [.., e1, e2]) if *e1 > 0.0 && *e2 > 0.0 => {
            Some((e1 / e2).ln() / (h1 / h2).ln())
        }
        _ => None,
    };
    let field_order = fit(field_medians);
    let first = &steps[0];
    let mut finding = format!(
        "one step at dt = {:.3e}: median {:.2e}, p95 {:.2e}, max {:.2e} at x = {:?}",
        first.dt,
        first.step.median,
        first.step.p95,
        first.step.max,
        round(&first.step.worst_state)
    );
    if let Some(f) = step_order {
        finding.push_str(&format!(
            "; step error ∝ dt^{:.2} (r² = {:.4})",
            f.slope, f.r2
        ));
    }
    // Exact to round-off: in the state after the step, or in the field itself (an engine that
    // *is* explicit Euler on f has (x₁ − x₀)/dt = f up to round-off/dt).
    let exact = steps.iter().all(|s| s.step.max <= ROUND_OFF)
        || steps
            .iter()
            .all(|s| s.field.as_ref().is_some_and(|f| f.max <= FIELD_ROUND_OFF));
    let stalls = finest_field_slope.is_some_and(|s| s <= FIELD_SLOPE);
    let tends_to_f = exact || (field_order.is_some_and(|f| f.slope > FIELD_SLOPE) && !stalls);
    if exact {
        finding
            .push_str("; every step exact to round-off: the engine integrates the model exactly");
    } else if let Some(f) = field_order {
        finding.push_str(&format!(
            "; effective field − f ∝ dt^{:.2} (r² = {:.4}){}{}",
            f.slope,
            f.r2,
            match finest_field_slope {
                Some(s) if stalls => format!(
                    ", but ∝ dt^{s:.2} between the two finest steps (it stops falling below \
                     dt = {:.3e})",
                    dts[dts.len() - 2]
                ),
                _ => String::new(),
            },
            if tends_to_f {
                ": the engine's field tends to f"
            } else {
                ": the engine's field does NOT tend to f"
            }
        ));
    }
    LocalFlavour {
        flavour,
        steps,
        step_order,
        field_order,
        finest_field_slope,
        exact,
        tends_to_f,
        finding,
    }
}
