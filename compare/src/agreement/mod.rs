//! The agreement verdict: do the book's model and the second formulation describe the same
//! physics? `agree`, `disagree` or `inconclusive` (with its reason), decided by convergence,
//! never by a tolerance calibrated on a measurement (issue 12 §1a):
//!
//! - the engine's one-step field `(x₁ − x₀)/dt − f(x₀, u)`, per state component, from states
//!   along the scenario's reference trajectory (and seeded perturbations around them, with the
//!   scenario's input at that tick), at `dt`, `dt/4`, `dt/16` ([`crate::local::measure`]), must
//!   fall with `dt`: the slope over the ladder and between its two finest rungs above
//!   [`FIELD_SLOPE`], or the field exact to round-off;
//! - the trajectory error over a short step ladder (`dt`, `dt/2`, `dt/4` over the first
//!   [`trajectory_ticks`] ticks) against the reference must fall at the engine's first order
//!   (slope between the finest rungs above [`TRAJECTORY_SLOPE`]), or stay at round-off;
//! - a floor is allowed only where a [`facts::Fact`] names it (or where a
//!   [`facts::ComponentFact`] names every component that has one).
//!
//! A discrete-time system's one-tick map cannot be refined: it agrees when the engine's map
//! equals the model's to round-off ([`MAP_ROUND_OFF`]) at every state along its trajectory.
//! On a conservative system under zero input, a reference energy drift above
//! [`ENERGY_DRIFT`] of the energy scale is a finding about the model.

pub mod facts;

use analytic::Kind;
use analytic::sample::SplitMix64;
use rapier_scenes::{EngineSettings, Flavour};
use serde::Serialize;

use crate::local::{self, FIELD_SLOPE, LocalFlavour, Point};
use crate::resolved::Resolved;
use crate::text::round;
use facts::Explains;

/// `agree`, `disagree` or `inconclusive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    Agree,
    Disagree,
    Inconclusive,
}

impl Verdict {
    /// A measured agreement: `disagree` when anything is unexplained, else `agree`.
    fn of(findings: &[Finding]) -> Verdict {
        if findings.is_empty() {
            Verdict::Agree
        } else {
            Verdict::Disagree
        }
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Agree => "agree",
            Verdict::Disagree => "disagree",
            Verdict::Inconclusive => "inconclusive",
        })
    }
}

/// What the data say is wrong, for one component.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// A state component's name, or `energy`.
    pub component: String,
    /// The floor's size in [`Finding::unit`].
    pub floor: f64,
    pub unit: String,
    pub text: String,
}

/// The trajectory ladder, per component.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ladder {
    /// Steps, s.
    pub dts: Vec<f64>,
    /// Ticks of the coarsest step compared (the window is `ticks · dt`).
    pub ticks: u64,
    /// Per component: the max error against the reference over the window, per step.
    pub errors: Vec<Vec<f64>>,
    /// Per component: the slope between the two finest steps (`None`: at round-off).
    pub slopes: Vec<Option<f64>>,
}

/// The agreement of one scenario with one flavour.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Agreement {
    pub verdict: Verdict,
    pub findings: Vec<Finding>,
    /// Why the verdict is `inconclusive`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Floors allowed because a fact names them (`facts::Fact::why`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub explained: Vec<String>,
    /// States the field was measured from.
    pub samples: usize,
    /// Steps of the field ladder, s.
    pub field_dts: Vec<f64>,
    /// Per component: the median field error at each step of the ladder.
    pub field_medians: Vec<Vec<f64>>,
    /// The warm step was measured (after one warm-up step from each state; see
    /// [`Explains::ColdStart`]).
    pub warm: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Ladder>,
}

impl Agreement {
    /// The verdict with the components it names, for a table cell: `agree`,
    /// `disagree (theta, delta)`, `inconclusive (the reference diverged …)`.
    pub fn cell(&self) -> String {
        match (self.verdict, &self.reason) {
            (Verdict::Inconclusive, Some(r)) => format!("inconclusive ({r})"),
            (Verdict::Disagree, _) => {
                let mut names: Vec<&str> = Vec::new();
                for f in &self.findings {
                    if !names.contains(&f.component.as_str()) {
                        names.push(&f.component);
                    }
                }
                format!("disagree ({})", names.join(", "))
            }
            (v, _) => v.to_string(),
        }
    }

    /// `agreement: disagree` and one line per finding (the text output of `run`).
    pub fn lines(&self) -> String {
        let mut out = format!("agreement: {}", self.verdict);
        if let Some(r) = &self.reason {
            out.push_str(&format!(" ({r})"));
        }
        out.push('\n');
        for f in &self.findings {
            out.push_str(&format!("  {}\n", f.text));
        }
        for e in &self.explained {
            out.push_str(&format!("  floor explained: {e}\n"));
        }
        out
    }
}

/// States along the reference trajectory at which the field is measured.
pub const TRAJECTORY_POINTS: usize = 8;

/// Seeded perturbations around each trajectory state (continuous-time models).
pub const PERTURBATIONS: usize = 1;

/// A perturbation moves each component by up to this fraction of its sampling box's width.
pub const PERTURBATION: f64 = 0.05;

/// Seed of the perturbations.
pub const SEED: u64 = 0xA6EE_0012;

/// Field ladder, multiples of the scenario's dt.
pub const FIELD_LADDER: [f64; 3] = local::MODEST_LADDER;

/// Trajectory ladder, multiples of the scenario's dt.
pub const TRAJECTORY_LADDER: [f64; 3] = [1.0, 0.5, 0.25];

/// Above this slope of the trajectory error between the two finest steps, the error falls at
/// the engine's order: every engine here is first order (semi-implicit Euler at the substep,
/// slope 1); half that leaves room for the pre-asymptotic bend of a short window.
pub const TRAJECTORY_SLOPE: f64 = 0.5;

/// A field error at or below this times `max(1, |x_i|)` (per second) is round-off.
pub const FIELD_ROUND_OFF: f64 = local::FIELD_ROUND_OFF;

/// A trajectory error at or below this times `max(1, |x_i|)` is round-off (the reference is
/// converged to ~1e-12).
pub const TRAJECTORY_ROUND_OFF: f64 = 1e-10;

/// A discrete map agrees when the engine's next state equals the model's to this times
/// `max(1, |x_i|)`.
pub const MAP_ROUND_OFF: f64 = 1e-12;

/// Reference energy drift (of the energy scale) above which a conservative model does not
/// conserve its own energy: the reference is converged to ~1e-12, so its drift is ~1e-12.
pub const ENERGY_DRIFT: f64 = 1e-9;

/// Ticks of the trajectory ladder's coarsest step: a 40th of the run, between 16 and 200, so
/// that the ladder's `1 + 2 + 4` steps per tick cost about a sixth of the run's engine time.
pub fn trajectory_ticks(ticks: u64) -> u64 {
    (ticks / 40).clamp(16, 200).min(ticks)
}

/// `inconclusive`, for `reason`.
pub fn inconclusive(reason: String) -> Agreement {
    Agreement {
        verdict: Verdict::Inconclusive,
        findings: Vec::new(),
        reason: Some(reason),
        explained: Vec::new(),
        samples: 0,
        field_dts: Vec::new(),
        field_medians: Vec::new(),
        warm: false,
        trajectory: None,
    }
}

/// `rad/s` → `rad/s²`, `m` → `m/s`: the unit of a component's rate.
fn per_second(unit: &str) -> String {
    match unit.strip_suffix("/s") {
        Some(base) => format!("{base}/s²"),
        None if unit == "1" => "1/s".to_string(),
        None => format!("{unit}/s"),
    }
}

/// `1/60`-style label of a step.
fn step_label(dt: f64) -> String {
    let inv = 1.0 / dt;
    if (inv - inv.round()).abs() < 1e-6 * inv {
        format!("1/{}", inv.round())
    } else {
        format!("{dt:.3e}")
    }
}

/// The reference trajectory's states at [`TRAJECTORY_POINTS`] ticks spread over the horizon,
/// with the input at each, and its energy drift (of the scale) when the model is conservative
/// and free; `Err` when the reference fails before the first point.
fn trajectory_points(r: &Resolved) -> Result<(Vec<Point>, Option<f64>), String> {
    let model = &r.model;
    let info = model.info();
    let dt = r.engine.dt;
    let mut reference = model.reference(dt, r.reference);
    reference
        .reset(0.0, &r.initial_state)
        .map_err(|e| format!("the reference cannot start: {e}"))?;
    let picks: Vec<u64> = (0..TRAJECTORY_POINTS as u64)
        .map(|j| j * r.ticks / TRAJECTORY_POINTS as u64)
        .collect();
    let mut x = r.initial_state.clone();
    let mut u = vec![0.0; info.m()];
    let conservative = r.input_is_zero() && model.energy(&x).is_some();
    let e0 = model.energy(&x);
    let scale = model.energy_scale();
    let mut drift: f64 = 0.0;
    let mut points = Vec::new();
    let last = if conservative {
        r.ticks
    } else {
        picks.last().copied().unwrap_or(0) + 1
    };
    for k in 0..last {
        r.sample_input(k as f64 * dt, &mut u);
        if picks.contains(&k) {
            points.push((x.clone(), u.clone()));
        }
        if let Err(e) = reference.step(&u) {
            if points.is_empty() {
                return Err(format!("the reference failed at once: {e}"));
            }
            break;
        }
        reference.state(&mut x);
        if conservative && let (Some(e0), Some(e)) = (e0, model.energy(&x)) {
            drift = drift.max((e - e0).abs() / scale);
        }
    }
    Ok((points, conservative.then_some(drift)))
}

/// Seeded perturbations around each point, inside the model's domain.
fn perturb(r: &Resolved, points: &[Point]) -> Vec<Point> {
    let model = &r.model;
    let bounds = model.sampling_box();
    let mut rng = SplitMix64::new(SEED);
    let mut out = points.to_vec();
    for (x, u) in points {
        for _ in 0..PERTURBATIONS {
            let y: Vec<f64> = x
                .iter()
                .zip(&bounds.states)
                .map(|(v, (lo, hi))| v + PERTURBATION * (hi - lo) * rng.uniform(-1.0, 1.0))
                .collect();
            if model.check_state(&y).is_ok() {
                out.push((y, u.clone()));
            }
        }
    }
    out
}

/// The agreement of the scenario's model with `flavour`'s second formulation (built from the
/// scenario's scene parameters: a one-sided parameter shows here).
pub fn assess(r: &Resolved, flavour: &Flavour) -> Agreement {
    let info = r.model.info();
    let (points, energy_drift) = match trajectory_points(r) {
        Ok(p) => p,
        Err(reason) => return inconclusive(reason),
    };
    let mut findings = Vec::new();
    if let Some(d) = energy_drift.filter(|d| *d > ENERGY_DRIFT) {
        findings.push(Finding {
            component: "energy".to_string(),
            floor: d,
            unit: "of the energy scale".to_string(),
            text: format!(
                "energy: the model does not conserve its own energy: the reference's drift \
                 reaches {d:.3e} of the energy scale under zero input (a conservative model \
                 keeps it below {ENERGY_DRIFT:e})"
            ),
        });
    }
    if info.kind == Kind::Discrete {
        return discrete(r, flavour, &points, findings);
    }
    let points = perturb(r, &points);
    let fact = facts::find(info.id, flavour.name);
    let component = facts::find_component(info.id, flavour.name);
    let names = |floors: &[Finding], listed: &[(&str, f64)]| {
        floors
            .iter()
            .all(|f| listed.iter().any(|(c, _)| *c == f.component))
    };
    // Always the warm step: a fresh scene has no warm-start impulses, so its first step is
    // the one no later step repeats (the cold-start facts); the warm step is the engine's.
    let warm = true;
    let dts: Vec<f64> = FIELD_LADDER.iter().map(|k| k * r.engine.dt).collect();
    let field = match local::measure(r, flavour, &points, &dts, r.engine.substeps, warm) {
        Ok(f) => f,
        Err(e) => return inconclusive(format!("the field could not be measured: {e}")),
    };
    let mut explained = Vec::new();
    let field_medians = component_medians(&field);
    let f32_state = flavour.engine == analytic::Engine::Box2d;
    let (floors, f32_field) = field_floors(r, &field, &field_medians, &points, f32_state);
    if !f32_field.is_empty() {
        explained.push(format!(
            "{} / {} ({}): {}",
            info.id,
            flavour.name,
            f32_field.join(", "),
            facts::F32_WHY
        ));
    }
    match fact.map(|f| f.explains) {
        Some(Explains::EngineState) if !floors.is_empty() => {
            explained.push(format!(
                "{} / {}: {}",
                info.id,
                flavour.name,
                fact.map_or("", |f| f.why)
            ));
        }
        Some(Explains::Differs) if !floors.is_empty() => {
            findings.extend(floors.into_iter().map(|mut f| {
                f.text
                    .push_str(&format!(" — expected: {}", fact.map_or("", |f| f.why)));
                f
            }));
        }
        _ => match component.filter(|c| !floors.is_empty() && names(&floors, c.field)) {
            Some(c) => explained.push(format!("{} / {}: {}", info.id, flavour.name, c.why)),
            None => findings.extend(floors),
        },
    }
    let trajectory = match ladder(r, flavour) {
        Ok(l) => l,
        Err(reason) => {
            let mut a = inconclusive(reason);
            a.findings = findings;
            if !a.findings.is_empty() {
                a.verdict = Verdict::Disagree;
            }
            return a;
        }
    };
    let (floors, f32_trajectory) = trajectory_floors(r, &trajectory, f32_state);
    if !f32_trajectory.is_empty() {
        explained.push(format!(
            "{} / {} (trajectory: {}): {}",
            info.id,
            flavour.name,
            f32_trajectory.join(", "),
            facts::F32_WHY
        ));
    }
    let named = component.filter(|t| names(&floors, t.trajectory));
    if fact.is_some_and(|f| f.trajectory) && !floors.is_empty() {
        explained.push(format!(
            "{} / {} (trajectory): {}",
            info.id,
            flavour.name,
            fact.map_or("", |f| f.why)
        ));
    } else if let Some(t) = named.filter(|_| !floors.is_empty()) {
        explained.push(format!(
            "{} / {} (trajectory): {}",
            info.id, flavour.name, t.why
        ));
    } else {
        findings.extend(floors);
    }
    Agreement {
        verdict: Verdict::of(&findings),
        findings,
        reason: None,
        explained,
        samples: points.len(),
        field_dts: dts,
        field_medians,
        warm,
        trajectory: Some(trajectory),
    }
}

/// Per component, the median field error at each step.
fn component_medians(field: &LocalFlavour) -> Vec<Vec<f64>> {
    let n = field.steps[0].field_components.len();
    (0..n)
        .map(|i| {
            field
                .steps
                .iter()
                .map(|s| s.field_components[i].median)
                .collect()
        })
        .collect()
}

/// The components whose field error does not fall with dt, as findings, and the components
/// whose floor is the f32 floor of an `f32_state` engine ([`facts::f32_field_floor`]).
fn field_floors(
    r: &Resolved,
    field: &LocalFlavour,
    medians: &[Vec<f64>],
    points: &[Point],
    f32_state: bool,
) -> (Vec<Finding>, Vec<String>) {
    let info = r.model.info();
    let dts: Vec<f64> = field.steps.iter().map(|s| s.dt).collect();
    let mut out = Vec::new();
    let mut f32_floors = Vec::new();
    for (i, m) in medians.iter().enumerate() {
        let size = points.iter().fold(1.0f64, |a, (x, _)| a.max(x[i].abs()));
        let finest = m[m.len() - 1];
        if finest <= FIELD_ROUND_OFF * size || m.iter().all(|v| *v <= FIELD_ROUND_OFF * size) {
            continue;
        }
        let fine = m[m.len() - 2];
        let fine_slope = (fine > 0.0)
            .then(|| (fine / finest).ln() / (dts[dts.len() - 2] / dts[dts.len() - 1]).ln());
        // Between the two finest steps: a ladder that starts pre-asymptotic (the error rising
        // from dt to dt/4) still converges if it falls at its fine end.
        if fine_slope.is_some_and(|s| s > FIELD_SLOPE) {
            continue;
        }
        let f32_floor = facts::f32_field_floor(size, r.engine.substeps, dts[dts.len() - 1]);
        if f32_state && finest <= f32_floor {
            f32_floors.push(format!(
                "{} {finest:.2e} ≤ f32 floor {f32_floor:.2e} {}",
                info.states[i].name,
                per_second(info.states[i].unit)
            ));
            continue;
        }
        let var = &info.states[i];
        let unit = per_second(var.unit);
        let worst = &field.steps[field.steps.len() - 1].field_components[i];
        out.push(Finding {
            component: var.name.to_string(),
            floor: finest,
            unit: unit.clone(),
            text: format!(
                "{}: the engine's field differs from f by {finest:.2e} {unit} (median over {} \
                 states) at every dt from {} to {} s (∝ dt^{:.2} between the two finest); \
                 worst {:.2e} at x = {:?}, u = {:?}",
                var.name,
                points.len(),
                step_label(dts[0]),
                step_label(dts[dts.len() - 1]),
                fine_slope.unwrap_or(0.0),
                worst.max,
                round(&worst.worst_state),
                round(&worst.worst_input),
            ),
        });
    }
    (out, f32_floors)
}

/// The trajectory error per component over the first [`trajectory_ticks`] ticks at each step
/// of [`TRAJECTORY_LADDER`], against the reference under the same held input.
fn ladder(r: &Resolved, flavour: &Flavour) -> Result<Ladder, String> {
    let model = &r.model;
    let info = model.info();
    let n = info.n();
    let ticks = trajectory_ticks(r.ticks);
    let window = ticks as f64 * r.engine.dt;
    let dts: Vec<f64> = TRAJECTORY_LADDER.iter().map(|k| k * r.engine.dt).collect();
    let mut errors = vec![Vec::new(); n];
    let (mut xe, mut xr) = (vec![0.0; n], vec![0.0; n]);
    let mut u = vec![0.0; info.m()];
    for &h in &dts {
        let settings = EngineSettings { dt: h, ..r.engine };
        let mut scene = (flavour.build)(&r.scene_params, &settings)
            .map_err(|e| format!("the scene cannot be built at dt = {h:e}: {e}"))?;
        let mut reference = model.reference(h, r.reference);
        scene
            .reset(0.0, &r.initial_state)
            .and_then(|()| reference.reset(0.0, &r.initial_state))
            .map_err(|e| format!("cannot start the ladder: {e}"))?;
        let steps = (window / h).round() as u64;
        let mut worst = vec![0.0f64; n];
        for k in 0..steps {
            r.sample_input(k as f64 * h, &mut u);
            scene
                .step(&u)
                .map_err(|e| format!("the engine failed on the ladder at dt = {h:e}: {e}"))?;
            reference
                .step(&u)
                .map_err(|e| format!("the reference diverged on the ladder at dt = {h:e}: {e}"))?;
            scene.state(&mut xe);
            reference.state(&mut xr);
            for i in 0..n {
                let e = (xe[i] - xr[i]).abs();
                if !e.is_finite() {
                    return Err(format!(
                        "a side became non-finite on the ladder at dt = {h:e} ({})",
                        info.states[i].name
                    ));
                }
                worst[i] = worst[i].max(e);
            }
        }
        for i in 0..n {
            errors[i].push(worst[i]);
        }
    }
    let scale = r.initial_state.iter().map(|v| v.abs().max(1.0));
    let slopes = errors
        .iter()
        .zip(scale)
        .map(|(e, size)| {
            let (a, b) = (e[e.len() - 2], e[e.len() - 1]);
            (b > TRAJECTORY_ROUND_OFF * size)
                .then(|| (a / b).ln() / (dts[dts.len() - 2] / dts[dts.len() - 1]).ln())
        })
        .collect();
    Ok(Ladder {
        dts,
        ticks,
        errors,
        slopes,
    })
}

/// The components whose trajectory error stops falling, as findings, and those whose floor is
/// the f32 floor of an `f32_state` engine ([`facts::f32_trajectory_floor`]).
fn trajectory_floors(r: &Resolved, l: &Ladder, f32_state: bool) -> (Vec<Finding>, Vec<String>) {
    let info = r.model.info();
    let finest = l.dts[l.dts.len() - 1];
    let steps = (l.ticks as f64 * l.dts[0] / finest).round() as u64;
    let mut f32_floors = Vec::new();
    let findings = l
        .slopes
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let s = (*s)?;
            let e = l.errors[i][l.errors[i].len() - 1];
            let size = r.initial_state[i].abs().max(1.0);
            let floor = facts::f32_trajectory_floor(size, r.engine.substeps, steps);
            if f32_state && s <= TRAJECTORY_SLOPE && e <= floor {
                f32_floors.push(format!(
                    "{} {e:.2e} ≤ f32 floor {floor:.2e} {}",
                    info.states[i].name, info.states[i].unit
                ));
                return None;
            }
            (s <= TRAJECTORY_SLOPE).then(|| {
                let var = &info.states[i];
                let e = &l.errors[i];
                Finding {
                    component: var.name.to_string(),
                    floor: e[e.len() - 1],
                    unit: var.unit.to_string(),
                    text: format!(
                        "{}: the trajectory error over the first {:.3} s stays at {:.2e} {} \
                         ({}) at dt = {} (∝ dt^{s:.2} between the two finest; a first-order \
                         engine halves it)",
                        var.name,
                        l.ticks as f64 * l.dts[0],
                        e[e.len() - 1],
                        var.unit,
                        e.iter()
                            .map(|v| format!("{v:.2e}"))
                            .collect::<Vec<_>>()
                            .join(", "),
                        l.dts
                            .iter()
                            .map(|h| step_label(*h))
                            .collect::<Vec<_>>()
                            .join(", "),
                    ),
                }
            })
        })
        .collect();
    (findings, f32_floors)
}

/// A discrete system: the engine's one-tick map against the model's at every state along
/// the trajectory.
fn discrete(
    r: &Resolved,
    flavour: &Flavour,
    points: &[Point],
    mut findings: Vec<Finding>,
) -> Agreement {
    let dts = vec![r.engine.dt];
    let map = match local::measure(r, flavour, points, &dts, r.engine.substeps, false) {
        Ok(f) => f,
        Err(e) => return inconclusive(format!("the map could not be compared: {e}")),
    };
    let step = &map.steps[0];
    for (i, c) in step.components.iter().enumerate() {
        let size = points.iter().fold(1.0f64, |a, (x, _)| a.max(x[i].abs()));
        if c.max > MAP_ROUND_OFF * size {
            findings.push(Finding {
                component: c.name.to_string(),
                floor: c.max,
                unit: c.unit.to_string(),
                text: format!(
                    "{}: the engine's one-tick map differs from the model's by up to {:.3e} {} \
                     (median {:.3e}) over {} states along the trajectory",
                    c.name,
                    c.max,
                    c.unit,
                    c.median,
                    points.len()
                ),
            });
        }
    }
    Agreement {
        verdict: Verdict::of(&findings),
        findings,
        reason: None,
        explained: Vec::new(),
        samples: points.len(),
        field_dts: dts,
        field_medians: Vec::new(),
        warm: false,
        trajectory: None,
    }
}
