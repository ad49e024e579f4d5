//! A run: the engine (or independent formulation), the converged reference and a harness
//! integrator of the engine's class, all from the identical state, driven by the identical
//! held input, compared tick by tick.

mod text;

use std::time::{Duration, Instant};

use crate::cpu::ThreadTime;

use analytic::{Kind, Method, StepError, Stepper};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};

use crate::accuracy::{Accuracy, AccuracyTracker};
use crate::error::ScenarioError;
use crate::metrics::{Drift, DriftAccumulator, ErrorAccumulator, ErrorMetrics, MaxAccumulator};
use crate::scenario::Resolved;
use crate::stats::max_abs_diff;
use crate::trust::{Growth, TrustHorizon, TrustTracker, TwinMethod};

/// The same-class harness integrator: semi-implicit Euler at the engine's *substep*
/// `h = dt / substeps` — one Rapier step is that many substeps of semi-implicit Euler — so the
/// engine's error splits into plain time-discretisation error (this side's) and what the
/// engine adds (constraint softness, stabilisation, solver iterations).
pub const SAME_CLASS: Method = Method::SemiImplicitEuler;

/// Any state component beyond this magnitude is a blow-up even if still finite — for a
/// continuous model; a discrete map's states may grow without bound by design (Fibonacci
/// numbers pass 1e12 at k = 60), and its domain says where it stops.
///
/// One bound serves every continuous system because every state of the chapter is an SI
/// quantity of a machine on a desk or a road: the largest magnitude a registered default
/// scenario reaches is the pneumatic cylinder's pressure, 1.0e5 Pa, then 715 (the high-gain
/// cart-pole's sampled loop), 196 rad/s (the DC motors), every other state below 51
/// (`tests/it/blow_ups.rs` measures them and asserts the bound is ≥ 1e6 × each). An angle of
/// 1e12 rad is still resolved to 1e-4 rad by an f64, so a trajectory is stopped before its
/// arithmetic stops meaning anything, and an exponential instability reaches the bound within
/// a few dozen steps of where it would overflow to ∞.
pub const BLOW_UP: f64 = 1e12;

/// What a run records besides its metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunOptions {
    /// How many ticks of the trajectories to keep for plots (evenly spaced; 0 keeps none).
    pub samples: usize,
}

/// Pass, fail or diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every checked metric within its tolerance.
    Pass,
    /// A metric exceeded its tolerance (see [`RunReport::failures`]).
    Fail,
    /// A side became non-finite, left the model's domain or blew up, or a metric is not
    /// finite.
    Diverged,
}

impl Verdict {
    /// `pass`, `fail` or `diverged`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Diverged => "diverged",
        }
    }
}

/// Where and why a run diverged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    /// `engine`, `reference` or `same-class`.
    pub side: &'static str,
    /// Simulated time, s (for a discrete system, the event number as a number of ticks).
    pub t: f64,
    /// The event number of a discrete system (absent for a continuous one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k: Option<u64>,
    /// What went wrong (without the time: see [`Divergence::when`]).
    pub reason: String,
}

impl Divergence {
    /// `t = 3.210 s`, or `k = 33` for a discrete system.
    pub fn when(&self) -> String {
        match self.k {
            Some(k) => format!("k = {k}"),
            None => format!("t = {:.3} s", self.t),
        }
    }
}

/// The scenario as it was run, every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioEcho {
    pub variant: &'static str,
    pub flavour: &'static str,
    pub flavour_doc: &'static str,
    pub params: OrderedMap,
    /// Parameters given to the model only (absent when none).
    #[serde(skip_serializing_if = "OrderedMap::is_empty")]
    pub model_params: OrderedMap,
    /// Parameters given to the second formulation only (absent when none).
    #[serde(skip_serializing_if = "OrderedMap::is_empty")]
    pub scene_params: OrderedMap,
    pub states: Vec<&'static str>,
    pub initial_state: Vec<f64>,
    pub input: Vec<String>,
    pub horizon: f64,
    pub ticks: u64,
    pub dt: f64,
    pub substeps: usize,
    pub stabilization_iterations: usize,
    pub pgs_iterations: usize,
    pub reference_rtol: f64,
    pub reference_atol: f64,
    /// The accuracy asked for, a fraction of each component's scale.
    pub tolerance_accuracy: f64,
    pub tolerance_state: f64,
    pub tolerance_energy: Option<f64>,
}

/// `(name, value)` pairs serialised as a JSON object in their own order (the book's).
///
/// JSON has no −∞, and serde_json would write one as `null`: a non-finite value (only a
/// max-plus entry may be one, ε = −∞) is written as the string `"-inf"`, which
/// `xval --param a12=-inf` reads back.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderedMap(pub Vec<(&'static str, f64)>);

impl OrderedMap {
    /// No entries.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for OrderedMap {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            if v.is_finite() {
                map.serialize_entry(k, v)?;
            } else {
                map.serialize_entry(k, &analytic::Num(*v).to_string())?;
            }
        }
        map.end()
    }
}

/// Metrics of one side of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SideMetrics {
    /// What this side is (`rapier impulse`, `semi-implicit-euler h = dt/4`).
    pub label: String,
    /// Error against the reference.
    pub error: ErrorMetrics,
    /// Drift of the model's energy along this side's trajectory, relative to the model's
    /// energy scale; `None` when the model has no energy or the input does work.
    pub energy_drift: Option<Drift>,
    /// Largest constraint residual, in [`SideMetrics::residual_unit`].
    pub constraint_residual_max: Option<f64>,
    pub residual_unit: &'static str,
}

/// Everything measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub engine: SideMetrics,
    pub same_class: SideMetrics,
    /// `max_t max_i |x_engine − x_same_class|`: what the engine does differently from plain
    /// semi-implicit Euler at its substep.
    pub engine_vs_same_class: f64,
    /// The reference's own energy drift (how converged it is, for conservative systems).
    pub reference_energy_drift: Option<Drift>,
    /// The model's energy scale, J (or the unit of its energy).
    pub energy_scale: Option<f64>,
    /// How fast perturbations of the model grow along this trajectory, the window within which
    /// the state error is judged, and what the engine's divergence is (see [`crate::trust`]).
    pub trust: TrustHorizon,
}

/// Seconds spent, as the running thread's CPU time ([`crate::cpu`]: a preemption adds none, so
/// the parts do not flip under load). Each side's figure covers its step and the read-back of
/// its book state; `metrics` the comparison of the states; `twin` the trust horizon's
/// perturbation; what `total` has beyond them is the harness's own work (setup, input,
/// bookkeeping). `wall` is the same stretch as `total` on the wall clock.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timings {
    pub engine: f64,
    pub reference: f64,
    pub analytic: f64,
    pub metrics: f64,
    /// The perturbation that measures growth (the variational equation, see [`crate::trust`]).
    pub twin: f64,
    pub total: f64,
    /// `total`'s stretch on the wall clock (what a preemption or a busy core adds shows here).
    pub wall: f64,
    /// Engine cost per tick, µs.
    pub engine_us_per_step: f64,
    /// The agreement verdict's own engine steps and references (absent when not decided).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agreement: Option<f64>,
}

/// Down-sampled trajectories for plots: time, then per state component.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// Which state components draw the path in the plane (vehicles seen from above).
    pub path: Option<analytic::PlanarPath>,
    pub t: Vec<f64>,
    pub reference: Vec<Vec<f64>>,
    pub engine: Vec<Vec<f64>>,
    pub same_class: Vec<Vec<f64>>,
    /// `max_i |x_engine − x_ref|` at each sample.
    pub engine_error: Vec<f64>,
    /// Energy along the engine and reference trajectories (empty without an energy).
    pub engine_energy: Vec<f64>,
    pub reference_energy: Vec<f64>,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub scenario: ScenarioEcho,
    pub metrics: Metrics,
    /// The accuracy verdict ([`RunReport::accuracy`]'s): the run's verdict.
    pub verdict: Verdict,
    /// Which components exceeded the accuracy tolerance, in words.
    pub failures: Vec<String>,
    /// Per state component: error, scale and tolerance (see [`crate::accuracy`]).
    pub accuracy: Accuracy,
    /// The regression-band verdict: the overall state error against `tolerances.state` (SI,
    /// mixed units) and the energy drift against `tolerances.energy`.
    pub band_verdict: Verdict,
    /// Which band tolerances were exceeded, in words.
    pub band_failures: Vec<String>,
    pub divergence: Option<Divergence>,
    /// Known engine traps seen while stepping.
    pub audit: Vec<analytic::AuditFlag>,
    pub timings: Timings,
    /// Do the model and the second formulation describe the same physics (absent when not
    /// decided: see [`add_agreement`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agreement: Option<crate::agreement::Agreement>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Trajectory>,
}

/// One side being stepped, with its accumulators.
struct Side {
    stepper: Box<dyn Stepper>,
    x: Vec<f64>,
    error: ErrorAccumulator,
    energy: Option<DriftAccumulator>,
    residual: MaxAccumulator,
    spent: Duration,
    /// Magnitude beyond which a state component counts as a blow-up ([`BLOW_UP`]).
    blow_up: f64,
}

impl Side {
    fn new(
        mut stepper: Box<dyn Stepper>,
        x0: &[f64],
        energy: Option<DriftAccumulator>,
        kind: Kind,
    ) -> Result<Self, StepError> {
        stepper.reset(0.0, x0)?;
        Ok(Side {
            stepper,
            x: x0.to_vec(),
            error: ErrorAccumulator::new(x0.len()),
            energy,
            residual: MaxAccumulator::default(),
            spent: Duration::ZERO,
            blow_up: match kind {
                Kind::Continuous => BLOW_UP,
                Kind::Discrete => f64::INFINITY,
            },
        })
    }

    /// Steps once and reads the state back (the caller times both: see [`Clock`]).
    fn step(&mut self, u: &[f64], states: &[analytic::Var]) -> Result<(), StepError> {
        self.stepper.step(u)?;
        self.stepper.state(&mut self.x);
        if let Some(i) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(StepError::NonFinite {
                t: self.stepper.time(),
                component: states[i].name.to_string(),
                value: self.x[i],
            });
        }
        if let Some(i) = self.x.iter().position(|v| v.abs() > self.blow_up) {
            return Err(StepError::BlownUp {
                t: self.stepper.time(),
                component: states[i].name.to_string(),
                value: self.x[i],
                bound: self.blow_up,
            });
        }
        Ok(())
    }
}

/// Ticks per block of [`run_with`]'s loop: enough to make the clock reads negligible, few
/// enough that the states kept stay in cache.
const BLOCK: usize = 64;

/// One block of ticks: the held inputs, and each side's states and constraint residuals after
/// each tick (sides in the order engine, reference, same-class).
struct Block {
    n: usize,
    m: usize,
    u: Vec<f64>,
    x: [Vec<f64>; 3],
    residual: [Vec<Option<f64>>; 3],
}

impl Block {
    fn new(n: usize, m: usize) -> Self {
        Block {
            n,
            m,
            u: vec![0.0; BLOCK * m],
            x: std::array::from_fn(|_| vec![0.0; BLOCK * n]),
            residual: std::array::from_fn(|_| vec![None; BLOCK]),
        }
    }

    fn u(&self, j: usize) -> &[f64] {
        &self.u[j * self.m..(j + 1) * self.m]
    }

    fn u_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.u[j * self.m..(j + 1) * self.m]
    }

    fn x(&self, side: usize, j: usize) -> &[f64] {
        &self.x[side][j * self.n..(j + 1) * self.n]
    }

    fn keep(&mut self, side: usize, j: usize, x: &[f64], residual: Option<f64>) {
        self.x[side][j * self.n..(j + 1) * self.n].copy_from_slice(x);
        self.residual[side][j] = residual;
    }
}

/// Times consecutive stretches of a block of ticks with one read of the thread's CPU clock each.
struct Clock(ThreadTime);

impl Clock {
    fn start() -> Self {
        Clock(ThreadTime::now())
    }

    /// Adds the CPU time since the last lap to `spent`.
    fn lap(&mut self, spent: &mut Duration) {
        let now = ThreadTime::now();
        *spent += now.since(self.0);
        self.0 = now;
    }
}

/// Runs a resolved scenario against its flavour's second formulation.
pub fn run(scenario: &Resolved, options: RunOptions) -> Result<RunReport, ScenarioError> {
    let engine = (scenario.flavour.build)(&scenario.scene_params, &scenario.engine)?;
    run_with(scenario, engine, options)
}

/// Decides the agreement verdict of a run's scenario ([`crate::agreement::assess`]) and adds
/// it to the report, with its cost in [`Timings::agreement`] (`xval run` does this unless
/// `--no-agreement`).
///
/// A run whose reference diverged gets `inconclusive`: there is no trajectory of the model
/// to converge to. (An engine that blows up is still measured along the reference: a flavour
/// unstable by design, such as a sampled law, disagrees with the model.)
pub fn add_agreement(scenario: &Resolved, report: &mut RunReport) {
    let started = ThreadTime::now();
    report.agreement = Some(match &report.divergence {
        Some(d) if d.side == "reference" => crate::agreement::inconclusive(format!(
            "the reference diverged at {}: {}",
            d.when(),
            d.reason
        )),
        _ => crate::agreement::assess(scenario, scenario.flavour),
    });
    let spent = started.elapsed().as_secs_f64();
    report.timings.agreement = Some(spent);
    report.timings.total += spent;
}

/// Runs a resolved scenario against `engine`, a second formulation built by the caller (a study
/// varying a gain the flavours do not expose); the report still names the scenario's flavour.
pub fn run_with(
    scenario: &Resolved,
    engine: Box<dyn Stepper>,
    options: RunOptions,
) -> Result<RunReport, ScenarioError> {
    run_with_twin(scenario, engine, options, TwinMethod::default())
}

/// [`run`] with the trust horizon's perturbation carried by `twin` (the full twin is kept to
/// check the variational equation against: `tests/it/trust.rs`).
pub fn run_twin(
    scenario: &Resolved,
    options: RunOptions,
    twin: TwinMethod,
) -> Result<RunReport, ScenarioError> {
    let engine = (scenario.flavour.build)(&scenario.params, &scenario.engine)?;
    run_with_twin(scenario, engine, options, twin)
}

/// [`run_with`] with the trust horizon's perturbation carried by `twin`.
pub fn run_with_twin(
    scenario: &Resolved,
    engine: Box<dyn Stepper>,
    options: RunOptions,
    twin: TwinMethod,
) -> Result<RunReport, ScenarioError> {
    let started = Instant::now();
    let started_cpu = ThreadTime::now();
    let info = scenario.model.info();
    let model = &scenario.model;
    let dt = scenario.engine.dt;
    let x0 = &scenario.initial_state;
    let free = scenario.input_is_zero();
    let scale = model.energy_scale();
    let drift = || -> Option<DriftAccumulator> {
        let e0 = model.energy(x0)?;
        free.then(|| DriftAccumulator::new(e0, scale))
    };
    let start_error =
        |e: StepError| ScenarioError::field("initial_state", format!("{x0:?}"), e.to_string());
    let kind = info.kind;
    let mut engine = Side::new(engine, x0, drift(), kind).map_err(start_error)?;
    let mut reference = Side::new(model.reference(dt, scenario.reference), x0, drift(), kind)
        .map_err(start_error)?;
    let mut same_class = Side::new(
        model.integrator(SAME_CLASS, dt, scenario.engine.substeps),
        x0,
        drift(),
        kind,
    )
    .map_err(start_error)?;
    let mut trust = TrustTracker::with_method(
        model.as_ref(),
        dt,
        x0,
        scenario.tolerances.state,
        scenario.reference,
        twin,
    );
    let mut accuracy = AccuracyTracker::new(x0);
    let mut twin_time = Duration::ZERO;
    let mut apart = 0.0f64;
    let (n, m) = (info.n(), info.m());
    let mut divergence = None;
    let stride = if options.samples == 0 {
        u64::MAX
    } else {
        scenario.ticks.div_ceil(options.samples as u64).max(1)
    };
    let mut trajectory =
        (options.samples > 0).then(|| empty_trajectory(n, scenario.system.model.path));
    if let Some(tr) = trajectory.as_mut() {
        record(
            tr,
            0.0,
            &reference.x,
            &engine.x,
            &same_class.x,
            0.0,
            model.as_ref(),
        );
    }
    let mut metrics_time = Duration::ZERO;
    let mut done = 0u64;

    // The ticks go by blocks: each side steps through a block on its own, its states kept, and
    // the metrics then compare the block tick by tick, in the order a tick-by-tick loop would.
    // One clock read per side per block instead of one per side per tick (a read, ~24 ns, costs
    // as much as a cheap formulation's tick: issue 8). The sides are independent — each steps
    // from the same state under the same input — so the numbers are those of a tick-by-tick
    // loop; only when the reference or the same-class side fails within a block has the engine
    // stepped past that tick, which its timing and its audit flags may show.
    let mut block = Block::new(n, m);
    // The engine's and the same-class integrator's error at each tick of the block, for the twin.
    let mut worst_at = vec![(0.0, 0.0); BLOCK];
    let mut k0 = 0u64;
    while k0 < scenario.ticks {
        let len = (scenario.ticks - k0).min(BLOCK as u64) as usize;
        for j in 0..len {
            scenario.sample_input((k0 + j as u64) as f64 * dt, block.u_mut(j));
        }
        let mut clock = Clock::start();
        // Ticks every side completed. A side that fails at tick j ends the run there, as in a
        // tick-by-tick loop stepping engine, reference, same-class: the later sides need not
        // go beyond j, and an earlier side's failure at j comes first.
        let mut complete = len;
        let sides: [(&'static str, &mut Side); 3] = [
            ("engine", &mut engine),
            ("reference", &mut reference),
            ("same-class", &mut same_class),
        ];
        for (s, (name, side)) in sides.into_iter().enumerate() {
            let ticks = complete;
            for j in 0..ticks {
                if let Err(e) = side.step(block.u(j), info.states) {
                    complete = j;
                    divergence = Some(Divergence {
                        side: name,
                        t: e.time(),
                        k: (kind == Kind::Discrete).then_some(e.time() as u64),
                        reason: e.cause(),
                    });
                    break;
                }
                block.keep(s, j, &side.x, side.stepper.constraint_residual());
            }
            clock.lap(&mut side.spent);
        }
        for (j, worst_j) in worst_at.iter_mut().enumerate().take(complete) {
            let k = k0 + j as u64;
            let t_next = (k + 1) as f64 * dt;
            let [x_engine, x_reference, x_same_class] = [0, 1, 2].map(|s| block.x(s, j));
            let worst = engine.error.observe(t_next, x_engine, x_reference);
            let worst_same_class = same_class.error.observe(t_next, x_same_class, x_reference);
            accuracy.observe_reference(x_reference);
            *worst_j = (worst, worst_same_class);
            apart = apart.max(max_abs_diff(x_engine, x_same_class));
            for (s, side) in [&mut engine, &mut reference, &mut same_class]
                .into_iter()
                .enumerate()
            {
                if let (Some(acc), Some(e)) = (side.energy.as_mut(), model.energy(block.x(s, j))) {
                    acc.observe(e);
                }
                side.residual.observe(block.residual[s][j]);
                if k + 1 == scenario.ticks / 2
                    && let Some(acc) = side.energy.as_mut()
                {
                    acc.halfway();
                }
            }
            if let Some(tr) = trajectory.as_mut()
                && ((k + 1).is_multiple_of(stride) || k + 1 == scenario.ticks)
            {
                record(
                    tr,
                    t_next,
                    x_reference,
                    x_engine,
                    x_same_class,
                    worst,
                    model.as_ref(),
                );
            }
        }
        clock.lap(&mut metrics_time);
        for (j, &(worst, worst_same_class)) in worst_at.iter().enumerate().take(complete) {
            let t_next = (k0 + j as u64 + 1) as f64 * dt;
            // The accuracy is judged over the trust tracker's window: this tick is in it when
            // the horizon had not been reached before it.
            let inside = trust.in_window();
            trust.observe(t_next, block.u(j), block.x(1, j), worst, worst_same_class);
            accuracy.observe_error(t_next, inside, block.x(0, j), block.x(1, j));
        }
        clock.lap(&mut twin_time);
        done += complete as u64;
        if divergence.is_some() {
            break;
        }
        k0 += len as u64;
    }

    let side_metrics = |side: &Side, label: String| SideMetrics {
        label,
        error: side.error.finish(info.states),
        energy_drift: side.energy.as_ref().map(DriftAccumulator::finish),
        constraint_residual_max: side.residual.get(),
        residual_unit: side.stepper.residual_unit(),
    };
    let metrics = Metrics {
        engine: side_metrics(
            &engine,
            format!("{} ({})", scenario.system.id(), scenario.flavour.name),
        ),
        same_class: side_metrics(
            &same_class,
            format!("{} h = dt/{}", SAME_CLASS.name(), scenario.engine.substeps),
        ),
        engine_vs_same_class: apart,
        reference_energy_drift: reference.energy.as_ref().map(DriftAccumulator::finish),
        energy_scale: model.energy(x0).map(|_| scale),
        trust: trust.finish(),
    };
    let accuracy = accuracy.finish(
        info.states,
        scenario.tolerances.accuracy,
        scenario.reference,
        metrics.trust.limits_run,
        divergence
            .as_ref()
            .map(|d| format!("{} at {}: {}", d.side, d.when(), d.reason)),
        &metrics,
    );
    let (band_verdict, band_failures) = judge(
        scenario,
        &metrics,
        divergence.as_ref(),
        accuracy.reason.is_some(),
    );
    let audit = crate::audit::review(engine.stepper.audit(), &metrics, scenario);
    let total = started_cpu.elapsed().as_secs_f64();
    let wall = started.elapsed().as_secs_f64();
    let timings = Timings {
        engine: engine.spent.as_secs_f64(),
        reference: reference.spent.as_secs_f64(),
        analytic: same_class.spent.as_secs_f64(),
        metrics: metrics_time.as_secs_f64(),
        twin: twin_time.as_secs_f64(),
        total,
        wall,
        engine_us_per_step: 1e6 * engine.spent.as_secs_f64() / done.max(1) as f64,
        agreement: None,
    };
    Ok(RunReport {
        system: info.id,
        exercise: info.exercise,
        scenario: echo(scenario),
        metrics,
        verdict: accuracy.verdict,
        failures: accuracy.failures.clone(),
        accuracy,
        band_verdict,
        band_failures,
        divergence,
        audit,
        timings,
        agreement: None,
        trajectory,
    })
}

fn empty_trajectory(n: usize, path: Option<analytic::PlanarPath>) -> Trajectory {
    Trajectory {
        path,
        t: Vec::new(),
        reference: vec![Vec::new(); n],
        engine: vec![Vec::new(); n],
        same_class: vec![Vec::new(); n],
        engine_error: Vec::new(),
        engine_energy: Vec::new(),
        reference_energy: Vec::new(),
    }
}

fn record(
    tr: &mut Trajectory,
    t: f64,
    reference: &[f64],
    engine: &[f64],
    same_class: &[f64],
    error: f64,
    model: &dyn analytic::DynModel,
) {
    tr.t.push(t);
    for i in 0..reference.len() {
        tr.reference[i].push(reference[i]);
        tr.engine[i].push(engine[i]);
        tr.same_class[i].push(same_class[i]);
    }
    tr.engine_error.push(error);
    if let (Some(e), Some(r)) = (model.energy(engine), model.energy(reference)) {
        tr.engine_energy.push(e);
        tr.reference_energy.push(r);
    }
}

/// The band verdict and, for a failure, which band tolerances were exceeded; a side's
/// divergence or a non-finite metric (`non_finite`) is `diverged`.
fn judge(
    scenario: &Resolved,
    metrics: &Metrics,
    divergence: Option<&Divergence>,
    non_finite: bool,
) -> (Verdict, Vec<String>) {
    if divergence.is_some() || non_finite {
        return (Verdict::Diverged, Vec::new());
    }
    let mut failures = Vec::new();
    let tol = scenario.tolerances;
    let trust = &metrics.trust;
    // Only inside the trust horizon does the reference know the state to the tolerance.
    if trust.judged_error_max > tol.state {
        let window = match trust.horizon.filter(|_| trust.limits_run) {
            Some(h) => format!(", within the trust horizon {h:.3} s"),
            None => String::new(),
        };
        let growth = match trust.engine_growth.kind {
            Growth::NoAmplification => String::new(),
            kind => format!("; {}", kind.words()),
        };
        failures.push(format!(
            "state error {:.3e} > tolerance {:.3e} (at t = {:.3} s{window}){growth}",
            trust.judged_error_max, tol.state, trust.judged_t_max
        ));
    }
    if let (Some(limit), Some(drift)) = (tol.energy, metrics.engine.energy_drift)
        && drift.max > limit
    {
        failures.push(format!(
            "energy drift {:.3e} > tolerance {limit:.3e}",
            drift.max
        ));
    }
    let verdict = if failures.is_empty() {
        Verdict::Pass
    } else {
        Verdict::Fail
    };
    (verdict, failures)
}

/// The scenario as it runs, for the record.
pub(crate) fn echo(s: &Resolved) -> ScenarioEcho {
    let info = s.model.info();
    ScenarioEcho {
        variant: s.variant,
        flavour: s.flavour.name,
        flavour_doc: s.flavour.doc,
        params: OrderedMap(s.params.iter().collect()),
        model_params: one_sided(info, &s.model_overrides),
        scene_params: one_sided(info, &s.scene_overrides),
        states: info.states.iter().map(|v| v.name).collect(),
        initial_state: s.initial_state.clone(),
        input: s.input.iter().map(ToString::to_string).collect(),
        horizon: s.horizon,
        ticks: s.ticks,
        dt: s.engine.dt,
        substeps: s.engine.substeps,
        stabilization_iterations: s.engine.stabilization_iterations,
        pgs_iterations: s.engine.pgs_iterations,
        reference_rtol: s.reference.rtol,
        reference_atol: s.reference.atol,
        tolerance_accuracy: s.tolerances.accuracy,
        tolerance_state: s.tolerances.state,
        tolerance_energy: s.tolerances.energy,
    }
}

/// One-sided overrides under the book's parameter names (each was checked when resolved).
fn one_sided(info: &analytic::ModelInfo, overrides: &[(String, f64)]) -> OrderedMap {
    OrderedMap(
        overrides
            .iter()
            .filter_map(|(name, v)| {
                info.params
                    .iter()
                    .find(|p| p.name == name)
                    .map(|p| (p.name, *v))
            })
            .collect(),
    )
}
