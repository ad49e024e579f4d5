//! Convergence studies: the error at the horizon against the converged reference for a ladder
//! of step sizes, for the engine (each flavour) and each harness integrator, with the fitted
//! order over the asymptotic range and where the curve flattens.
//!
//! Every side of a point runs at the tick `dt`, with the input sampled and held per tick, and
//! takes `substeps` steps of `h = dt/substeps` per tick (a Rapier step *is* `substeps` substeps
//! of semi-implicit Euler), so all curves share the axis `h`. The reference is the DOP853
//! solution under the same held input at the same `dt`.
//!
//! The order is the slope of `log10 error` against `log10 h` over the *asymptotic range*: the
//! longest run of at least [`MIN_POINTS`] consecutive points (from large to small `h`) between
//! the reference floor and the saturation ceiling whose local slopes all agree with the fitted
//! one to [`SLOPE_AGREEMENT`]. Points at smaller `h` than that range mark where the curve
//! **flattens** — at an error floor of the side itself (constraint softness, solver tolerance)
//! — or sinks under the **reference floor** ([`FLOOR_MARGIN`] × the reference's own error at
//! the horizon, measured against a reference 100× tighter: no error below it is resolved).
//! Points at larger `h` are pre-asymptotic, saturated ([`SATURATION`]) or diverged.
//!
//! Where the trust horizon of the scenario is shorter than its horizon (an unstable system,
//! see [`crate::trust`]), the error at the end would be the reference's own uncertainty grown
//! to the tolerance: the sweep then measures at half the trust horizon. That horizon is fixed
//! before any side runs, from the reference and its twin at the finest step ([`SweepPlan`]), so
//! that the units of a sweep run anywhere ([`crate::shard`]).

use std::time::Instant;

use analytic::{Kind, Method, Stepper, Tolerance};
use rapier_scenes::{EngineSettings, Flavour};
use serde::{Deserialize, Serialize};

use crate::accuracy::AccuracyTracker;
use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::run::{OrderedMap, RunOptions, run};
use crate::scenario::BLOW_UP;
use crate::scenario::Scenario;
use crate::shard;
use crate::stats::{LogLogFit, fit_loglog, max_abs_diff};
use crate::text::{input_words, sci, table};
use crate::trust::{TrustHorizon, TrustTracker};

/// Local slopes within the asymptotic range agree with its fitted order to this, relative
/// (absolute below order 1): tight enough that the bend of a curve into its floor is not
/// averaged into the order.
pub const SLOPE_AGREEMENT: f64 = 0.1;

/// Below this fitted slope a range is flat, not convergent.
pub const FLAT: f64 = 0.3;

/// Errors below this multiple of the reference's own error at the horizon (measured against a
/// reference 100× tighter) are not resolved.
pub const FLOOR_MARGIN: f64 = 10.0;

/// Errors above this fraction of a component's scale (see [`crate::accuracy`]: declared, or
/// the reference's range over the measured horizon) are not small: the side does not track
/// the model there, and such points are left out of the fit. The fit itself runs on
/// `max_i |e_i(T)| / s_i` ([`SweepPoint::error_final_scaled`]), so each component is judged
/// against its own size: a dc-motor started at rest, whose current swings through ~170 A while
/// its ω stays below 200 rad/s, is no longer measured against `max(1, ‖x0‖∞) = 1` (issue 12 §5).
pub const SATURATION: f64 = 0.1;

/// Fewest points an asymptotic range may have.
pub const MIN_POINTS: usize = 3;

/// The step ladder of the modest default sweep, as multiples of the scenario's `dt`.
pub const MODEST_LADDER: [f64; 5] = [2.0, 1.0, 0.5, 0.25, 0.125];

/// The modest sweep's horizon, as a fraction of the scenario's.
pub const MODEST_HORIZON: f64 = 0.125;

/// The scenario a modest sweep runs (the report's, the baselines'): the same over an eighth of
/// its horizon (at least 16 of its steps, so that the ladder's largest step fits in it).
pub fn modest_base(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    s.horizon = (s.horizon * MODEST_HORIZON)
        .max(16.0 * s.engine.dt)
        .min(s.horizon);
    s
}

/// What to sweep.
#[derive(Clone)]
pub struct SweepSpec {
    /// Tick lengths, s.
    pub dts: Vec<f64>,
    /// Substeps per tick (engine and harness alike).
    pub substeps: Vec<usize>,
    /// Engine flavours.
    pub flavours: Vec<&'static Flavour>,
    /// Harness integrators.
    pub methods: Vec<Method>,
}

impl SweepSpec {
    /// The modest default: `dt·{2, 1, 1/2, 1/4, 1/8}` at the scenario's substeps, every
    /// flavour, every harness method that applies (Störmer–Verlet only to separable models).
    pub fn modest(scenario: &Resolved) -> Self {
        SweepSpec {
            dts: MODEST_LADDER
                .iter()
                .map(|k| k * scenario.engine.dt)
                .collect(),
            substeps: vec![scenario.engine.substeps],
            flavours: scenario.system.flavours.iter().collect(),
            methods: applicable_methods(scenario),
        }
    }
}

/// The harness methods that apply to the scenario's model.
pub fn applicable_methods(scenario: &Resolved) -> Vec<Method> {
    let info = scenario.model.info();
    Method::ALL
        .into_iter()
        .filter(|&m| m != Method::StormerVerlet || info.separable)
        .collect()
}

/// Engine flavour or harness integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SideKind {
    Engine,
    Harness,
}

/// One side at one step size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Flavour name (engine) or method name (harness).
    pub side: String,
    pub kind: SideKind,
    pub dt: f64,
    pub substeps: usize,
    /// `dt / substeps`.
    pub h: f64,
    /// `max_i |x_i(T) − x_ref,i(T)|` at the horizon; `None` when the side diverged.
    pub error_final: Option<f64>,
    /// `max_i |x_i(T) − x_ref,i(T)| / s_i`: the error at the horizon in each component's scale
    /// ([`SweepReport::scales`]), what the order is fitted to; `None` when the side diverged.
    #[serde(default)]
    pub error_final_scaled: Option<f64>,
    /// Max over time of the same.
    pub error_max: Option<f64>,
    /// When the side diverged (non-finite, out of domain, blown up), s.
    pub diverged_at: Option<f64>,
}

/// Why a curve stops converging at small `h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FloorCause {
    /// The error reached the reference's own uncertainty at the horizon (or round-off).
    Reference,
    /// The side's error stops falling above the reference floor (constraint softness,
    /// stabilisation, solver tolerance).
    Side,
}

/// The convergence of one side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Convergence {
    pub side: String,
    pub kind: SideKind,
    /// The formal order where one is known (harness methods; the engine is semi-implicit Euler
    /// at its substep: 1).
    pub expected_order: Option<u32>,
    /// Fitted order over the asymptotic range and its r²; `None` without such a range.
    pub fit: Option<LogLogFit>,
    /// `[h_min, h_max]` of the asymptotic range.
    pub range: Option<[f64; 2]>,
    /// Below this `h` (the smallest of the asymptotic range) the curve flattens, or falls under
    /// the reference floor ([`Convergence::floor_cause`] says which).
    pub flattens_below: Option<f64>,
    /// The smallest error reached below it.
    pub floor_error: Option<f64>,
    pub floor_cause: Option<FloorCause>,
    /// Points above this `h` are pre-asymptotic (or diverged).
    pub pre_asymptotic_above: Option<f64>,
    /// The finding, in words, with its numbers.
    pub finding: String,
}

/// A convergence study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub variant: &'static str,
    pub params: OrderedMap,
    pub states: Vec<&'static str>,
    pub initial_state: Vec<f64>,
    pub input: Vec<String>,
    /// The horizon the errors are measured at: the scenario's, or half the trust horizon when
    /// that is shorter (see [`sweep`]).
    pub horizon: f64,
    /// The scenario's horizon, when the trust horizon made the sweep measure earlier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon_requested: Option<f64>,
    pub stabilization_iterations: usize,
    pub pgs_iterations: usize,
    pub dts: Vec<f64>,
    pub substeps: Vec<usize>,
    /// Errors below this are not resolved by the reference at the horizon.
    pub reference_floor: f64,
    /// The same in each component's scale: the floor of the fit.
    pub reference_floor_scaled: f64,
    /// Each state component's scale `s_i` (its unit), from the reference at the scenario's dt
    /// over the measured horizon (see [`crate::accuracy`]).
    pub scales: Vec<f64>,
    /// The trust horizon of the scenario, from the run at the smallest `h` of the first
    /// flavour.
    pub trust: Option<TrustHorizon>,
    pub points: Vec<SweepPoint>,
    pub convergence: Vec<Convergence>,
    pub timings: SweepTimings,
}

/// Wall-clock seconds of a sweep, apart from the deterministic fields.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepTimings {
    pub total: f64,
    /// Seconds stepping each side at each point, in the order of [`SweepReport::points`].
    pub points: Vec<f64>,
}

/// Runs a convergence study of `base` (its horizon, state, input, parameters) over `spec`: the
/// [`SweepPlan`]'s every unit, assembled (see [`crate::shard`] to run it on many machines).
///
/// Refuses discrete-time systems: their step is the map, there is no step size to refine.
pub fn sweep(base: &Scenario, spec: &SweepSpec) -> Result<SweepReport, ScenarioError> {
    shard::run_whole(&SweepPlan::new(base, spec)?, &())
}

/// A convergence study cut into units: each flavour at each `(dt, substeps)` (one engine run),
/// each `(dt, substeps)` of the harness (every method in lockstep with one reference), the
/// reference floor and — when the trust horizon shortens the sweep — the run whose trust
/// horizon the report shows.
///
/// The horizon the errors are measured at is fixed before any unit runs: the trust horizon of
/// the scenario at the finest step, from the reference and its twin alone (every run measures
/// the same twin, see [`crate::trust`]), so that every shard measures at the same horizon.
pub struct SweepPlan {
    base: Scenario,
    spec: SweepSpec,
    /// The trust horizon of the scenario at the finest step, where it is shorter than the
    /// scenario's horizon.
    trust_limit: Option<f64>,
    /// The scenario at the horizon the errors are measured at.
    measured: Scenario,
    measured_resolved: Resolved,
    /// Each component's scale over the measured horizon.
    scales: Vec<f64>,
    /// The scenario's horizon, when the trust horizon made the sweep measure earlier.
    horizon_requested: Option<f64>,
    units: Vec<SweepUnit>,
    ids: Vec<String>,
}

/// One unit of a sweep.
#[derive(Clone, Copy)]
enum SweepUnit {
    /// A flavour at a step; `reports_trust`: its trust horizon is the sweep's.
    Engine {
        dt: f64,
        substeps: usize,
        flavour: &'static Flavour,
        reports_trust: bool,
    },
    /// Every harness method at a step.
    Harness { dt: f64, substeps: usize },
    /// The reference's own error at the finest `dt`.
    ReferenceFloor { dt: f64 },
    /// The first flavour at the finest step over the scenario's whole horizon (when the trust
    /// horizon made the sweep measure earlier): the trust horizon the report shows.
    Trust { dt: f64, substeps: usize },
}

/// What rebuilds a [`SweepPlan`]: the scenario, the spec by name, the measured trust limit.
#[derive(Debug, Serialize, Deserialize)]
pub struct SweepHeader {
    base: Scenario,
    dts: Vec<f64>,
    substeps: Vec<usize>,
    flavours: Vec<String>,
    methods: Vec<Method>,
    trust_limit: Option<f64>,
}

/// What one unit of a sweep gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepOutput {
    Engine {
        point: SweepPoint,
        #[serde(skip_serializing_if = "Option::is_none", default)]
        trust: Option<TrustHorizon>,
        timings: UnitTimings,
    },
    Harness {
        points: Vec<SweepPoint>,
        timings: UnitTimings,
    },
    ReferenceFloor {
        error: f64,
        /// The same in each component's scale.
        #[serde(default)]
        scaled: f64,
    },
    Trust {
        trust: TrustHorizon,
    },
}

/// Seconds spent stepping each point of a unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitTimings {
    pub points: Vec<f64>,
}

impl SweepPlan {
    /// Checks `spec` against `base`, measures the trust horizon at the finest step and lists
    /// the units.
    pub fn new(base: &Scenario, spec: &SweepSpec) -> Result<Self, ScenarioError> {
        let resolved = base.resolve()?;
        let info = resolved.model.info();
        if info.kind == Kind::Discrete {
            return Err(ScenarioError::field(
                "system",
                info.id,
                "is a discrete-time system: its step is the map x(k+1) = f(x(k)); there is no \
                 step size to refine",
            ));
        }
        check_spec(spec, &resolved)?;
        let (dt, substeps) = finest(spec);
        let finest = base
            .with_engine(
                spec.flavours[0],
                EngineSettings {
                    dt,
                    substeps,
                    ..base.engine
                },
            )
            .resolve()?;
        let trust_limit = trust_limit(&finest)?;
        Self::build(base.clone(), spec.clone(), trust_limit)
    }

    fn build(
        base: Scenario,
        spec: SweepSpec,
        trust_limit: Option<f64>,
    ) -> Result<Self, ScenarioError> {
        let mut measured = base.clone();
        if let Some(h) = trust_limit {
            // Beyond the trust horizon even the reference is uncertain by the tolerance:
            // measure where it is still known to √(δ0·tol), at half the horizon.
            let longest = spec.dts.iter().copied().fold(0.0f64, f64::max);
            measured.horizon = (0.5 * h).max(longest);
        }
        let measured_resolved = measured.resolve()?;
        let scales = reference_scales(&measured_resolved);
        let horizon_requested = match trust_limit {
            Some(_) => Some(base.resolve()?.horizon),
            None => None,
        };
        let (finest_dt, finest_substeps) = finest(&spec);
        let mut units = Vec::new();
        for &dt in &spec.dts {
            for &substeps in &spec.substeps {
                for (k, &flavour) in spec.flavours.iter().enumerate() {
                    units.push(SweepUnit::Engine {
                        dt,
                        substeps,
                        flavour,
                        reports_trust: k == 0
                            && (dt, substeps) == (finest_dt, finest_substeps)
                            && trust_limit.is_none(),
                    });
                }
            }
        }
        for &dt in &spec.dts {
            for &substeps in &spec.substeps {
                units.push(SweepUnit::Harness { dt, substeps });
            }
        }
        units.push(SweepUnit::ReferenceFloor { dt: finest_dt });
        if trust_limit.is_some() {
            units.push(SweepUnit::Trust {
                dt: finest_dt,
                substeps: finest_substeps,
            });
        }
        let ids = units.iter().map(SweepUnit::id).collect();
        Ok(SweepPlan {
            base,
            spec,
            trust_limit,
            measured,
            measured_resolved,
            scales,
            horizon_requested,
            units,
            ids,
        })
    }

    /// The first flavour at `(dt, substeps)` over the horizon of `scenario`.
    fn engine_run(
        &self,
        scenario: &Scenario,
        flavour: &Flavour,
        dt: f64,
        substeps: usize,
    ) -> Result<crate::run::RunReport, ScenarioError> {
        let engine = EngineSettings {
            dt,
            substeps,
            ..scenario.engine
        };
        run(
            &scenario.with_engine(flavour, engine).resolve()?,
            RunOptions::default(),
        )
    }
}

impl SweepUnit {
    fn id(&self) -> String {
        match *self {
            SweepUnit::Engine {
                dt,
                substeps,
                flavour,
                ..
            } => format!("engine {} dt={dt} substeps={substeps}", flavour.name),
            SweepUnit::Harness { dt, substeps } => format!("harness dt={dt} substeps={substeps}"),
            SweepUnit::ReferenceFloor { dt } => format!("reference floor dt={dt}"),
            SweepUnit::Trust { dt, substeps } => {
                format!("trust horizon dt={dt} substeps={substeps}")
            }
        }
    }
}

impl shard::Plan for SweepPlan {
    const STUDY: &'static str = "sweep";
    type Header = SweepHeader;
    type Output = SweepOutput;
    type Report = SweepReport;

    fn ids(&self) -> &[String] {
        &self.ids
    }

    fn run_unit(&self, unit: usize) -> Result<SweepOutput, ScenarioError> {
        Ok(match self.units[unit] {
            SweepUnit::Engine {
                dt,
                substeps,
                flavour,
                reports_trust,
            } => {
                let report = self.engine_run(&self.measured, flavour, dt, substeps)?;
                let error = &report.metrics.engine.error;
                let diverged = report
                    .divergence
                    .as_ref()
                    .filter(|d| d.side == "engine")
                    .map(|d| d.t);
                SweepOutput::Engine {
                    point: SweepPoint {
                        side: flavour.name.to_string(),
                        kind: SideKind::Engine,
                        dt,
                        substeps,
                        h: dt / substeps as f64,
                        error_final: diverged.is_none().then_some(error.last),
                        error_final_scaled: diverged.is_none().then(|| {
                            error
                                .components
                                .iter()
                                .zip(&self.scales)
                                .fold(0.0f64, |m, (c, s)| m.max(c.last / s))
                        }),
                        error_max: diverged.is_none().then_some(error.max),
                        diverged_at: diverged,
                    },
                    timings: UnitTimings {
                        points: vec![report.timings.engine],
                    },
                    trust: reports_trust.then_some(report.metrics.trust),
                }
            }
            SweepUnit::Harness { dt, substeps } => {
                let (points, seconds) = harness_pass(
                    &self.measured_resolved,
                    dt,
                    substeps,
                    &self.spec.methods,
                    &self.scales,
                )?
                .into_iter()
                .unzip();
                SweepOutput::Harness {
                    points,
                    timings: UnitTimings { points: seconds },
                }
            }
            SweepUnit::ReferenceFloor { dt } => {
                let (error, scaled) = reference_error(&self.measured_resolved, dt, &self.scales);
                SweepOutput::ReferenceFloor { error, scaled }
            }
            SweepUnit::Trust { dt, substeps } => SweepOutput::Trust {
                trust: self
                    .engine_run(&self.base, self.spec.flavours[0], dt, substeps)?
                    .metrics
                    .trust,
            },
        })
    }

    fn header(&self) -> SweepHeader {
        SweepHeader {
            base: self.base.clone(),
            dts: self.spec.dts.clone(),
            substeps: self.spec.substeps.clone(),
            flavours: self
                .spec
                .flavours
                .iter()
                .map(|f| f.name.to_string())
                .collect(),
            methods: self.spec.methods.clone(),
            trust_limit: self.trust_limit,
        }
    }

    fn from_header(h: SweepHeader) -> Result<Self, ScenarioError> {
        let system = crate::registry::find(&h.base.system)?;
        let spec = SweepSpec {
            dts: h.dts,
            substeps: h.substeps,
            flavours: h
                .flavours
                .iter()
                .map(|name| system.flavour(name))
                .collect::<Result<_, _>>()?,
            methods: h.methods,
        };
        check_spec(&spec, &h.base.resolve()?)?;
        Self::build(h.base, spec, h.trust_limit)
    }

    fn assemble(
        &self,
        outputs: Vec<SweepOutput>,
        seconds: f64,
    ) -> Result<SweepReport, ScenarioError> {
        let mut engine = (Vec::new(), Vec::new());
        let mut harness = (Vec::new(), Vec::new());
        let (mut trust, mut floor) = (None, None);
        for (unit, output) in self.units.iter().zip(outputs) {
            match (unit, output) {
                (
                    SweepUnit::Engine { .. },
                    SweepOutput::Engine {
                        point,
                        trust: t,
                        timings,
                    },
                ) => {
                    engine.0.push(point);
                    engine.1.extend(timings.points);
                    trust = trust.or(t);
                }
                (SweepUnit::Harness { .. }, SweepOutput::Harness { points, timings }) => {
                    harness.0.extend(points);
                    harness.1.extend(timings.points);
                }
                (
                    SweepUnit::ReferenceFloor { .. },
                    SweepOutput::ReferenceFloor { error, scaled },
                ) => {
                    floor = Some((error, scaled));
                }
                (SweepUnit::Trust { .. }, SweepOutput::Trust { trust: t }) => trust = Some(t),
                (unit, _) => {
                    return Err(ScenarioError::field(
                        "unit",
                        unit.id(),
                        "its output is of another kind of unit",
                    ));
                }
            }
        }
        let (mut points, mut times) = engine;
        points.extend(harness.0);
        times.extend(harness.1);
        let measured = &self.measured_resolved;
        let info = measured.model.info();
        // The plan always has a reference-floor unit, and assembly matched every unit above.
        let (floor, floor_scaled) = floor.expect("a sweep plan has a floor unit");
        let reference_floor = FLOOR_MARGIN * floor;
        let reference_floor_scaled = FLOOR_MARGIN * floor_scaled;
        let ceiling = SATURATION;
        let sides: Vec<(String, SideKind, Option<u32>)> = self
            .spec
            .flavours
            .iter()
            .map(|f| (f.name.to_string(), SideKind::Engine, Some(1)))
            .chain(
                self.spec
                    .methods
                    .iter()
                    .map(|m| (m.name().to_string(), SideKind::Harness, Some(m.order()))),
            )
            .collect();
        let convergence = sides
            .into_iter()
            .map(|(side, kind, expected)| {
                let curve: Vec<(f64, Option<f64>)> = points
                    .iter()
                    .filter(|p| p.side == side && p.kind == kind)
                    .map(|p| (p.h, p.error_final_scaled))
                    .collect();
                converge(
                    side,
                    kind,
                    expected,
                    &curve,
                    (reference_floor_scaled, ceiling),
                )
            })
            .collect();
        let echo = crate::run::echo(measured);
        Ok(SweepReport {
            system: info.id,
            exercise: info.exercise,
            variant: echo.variant,
            params: echo.params,
            states: echo.states,
            initial_state: measured.initial_state.clone(),
            input: echo.input,
            horizon: measured.horizon,
            horizon_requested: self.horizon_requested,
            stabilization_iterations: measured.engine.stabilization_iterations,
            pgs_iterations: measured.engine.pgs_iterations,
            dts: self.spec.dts.clone(),
            substeps: self.spec.substeps.clone(),
            reference_floor,
            reference_floor_scaled,
            scales: self.scales.clone(),
            trust,
            points,
            convergence,
            timings: SweepTimings {
                total: seconds,
                points: times,
            },
        })
    }
}

/// The first `(dt, substeps)` of the spec with the smallest `h = dt / substeps`.
fn finest(spec: &SweepSpec) -> (f64, usize) {
    let mut best = (spec.dts[0], spec.substeps[0]);
    for &dt in &spec.dts {
        for &substeps in &spec.substeps {
            if dt / (substeps as f64) < best.0 / best.1 as f64 {
                best = (dt, substeps);
            }
        }
    }
    best
}

/// The trust horizon of `scenario` where it is shorter than the scenario's horizon: the
/// reference and its twin stepped tick by tick as a run steps them ([`crate::run::run`]), no
/// other side.
fn trust_limit(scenario: &Resolved) -> Result<Option<f64>, ScenarioError> {
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let dt = scenario.engine.dt;
    let mut reference = model.reference(dt, scenario.reference);
    reference
        .reset(0.0, x0)
        .map_err(|e| ScenarioError::field("initial_state", format!("{x0:?}"), e.to_string()))?;
    let mut tracker = TrustTracker::new(
        model.as_ref(),
        dt,
        x0,
        scenario.tolerances.state,
        scenario.reference,
    );
    let (mut u, mut x) = (vec![0.0; model.info().m()], vec![0.0; x0.len()]);
    for k in 0..scenario.ticks {
        scenario.sample_input(k as f64 * dt, &mut u);
        if reference.step(&u).is_err() {
            break;
        }
        reference.state(&mut x);
        if x.iter().any(|v| v.abs() > BLOW_UP) {
            break;
        }
        // Only the twin's growth is asked for: the sides' errors do not enter it.
        tracker.observe((k + 1) as f64 * dt, &u, &x, 0.0, 0.0);
    }
    let trust = tracker.finish();
    Ok(trust.horizon.filter(|_| trust.limits_run))
}

impl SweepReport {
    /// The human tables: the errors of every side at every step, then the fitted orders.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): error at the horizon T = {} s from ({}) = {:?}; input {}\n\
             errors are max_i |x_i(T) − x_ref,i(T)|; h = dt/substeps; reference floor {:.1e}\n{}{}\n",
            self.system,
            self.exercise,
            self.horizon,
            self.states.join(", "),
            self.initial_state,
            input_words(&self.input),
            self.reference_floor,
            self.trust.as_ref().map_or(String::new(), trust_line),
            self.horizon_requested.map_or(String::new(), |t| format!(
                "\nthe trust horizon is shorter than the scenario's {t} s: errors are measured at \
                 half of it, where the reference is known to √(δ0·tol)"
            )),
        );
        let mut columns: Vec<(f64, usize)> = Vec::new();
        for p in &self.points {
            if !columns.contains(&(p.dt, p.substeps)) {
                columns.push((p.dt, p.substeps));
            }
        }
        let mut header = vec!["side".to_string(), "kind".to_string()];
        header.extend(columns.iter().map(|(dt, n)| format!("{dt:.3e}/{n}")));
        let rows: Vec<Vec<String>> = self
            .convergence
            .iter()
            .map(|c| {
                let mut row = vec![c.side.clone(), kind_word(c.kind).to_string()];
                row.extend(columns.iter().map(|&(dt, n)| {
                    self.points
                        .iter()
                        .find(|p| {
                            p.side == c.side && p.kind == c.kind && p.dt == dt && p.substeps == n
                        })
                        .map_or("—".to_string(), |p| {
                            match (p.error_final, p.diverged_at) {
                                (Some(e), _) => sci(Some(e)),
                                (None, Some(t)) => format!("div@{t:.2}"),
                                (None, None) => "—".to_string(),
                            }
                        })
                }));
                row
            })
            .collect();
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        out.push_str("\nerror at T for dt/substeps\n");
        out.push_str(&table(&header_refs, &rows));
        out.push('\n');
        out.push_str(&table(
            &["side", "kind", "order", "r²", "expected", "finding"],
            &self
                .convergence
                .iter()
                .map(|c| {
                    vec![
                        c.side.clone(),
                        kind_word(c.kind).to_string(),
                        c.fit.map_or("—".to_string(), |f| format!("{:.2}", f.slope)),
                        c.fit.map_or("—".to_string(), |f| format!("{:.4}", f.r2)),
                        c.expected_order.map_or("—".to_string(), |p| p.to_string()),
                        c.finding.clone(),
                    ]
                })
                .collect::<Vec<_>>(),
        ));
        out
    }
}

fn kind_word(kind: SideKind) -> &'static str {
    match kind {
        SideKind::Engine => "engine",
        SideKind::Harness => "harness",
    }
}

/// The trust horizon in one line.
pub fn trust_line(t: &TrustHorizon) -> String {
    match (t.lambda, t.horizon, &t.unavailable) {
        (_, _, Some(why)) => format!("trust horizon: unavailable ({why})"),
        (Some(l), Some(h), None) if t.limits_run => format!(
            "trust horizon: λ = {l:.3} 1/s, ln(tol/δ0)/λ = {h:.3} s (δ0 = {:.1e}): state error judged on [0, {h:.3}] s only",
            t.delta0
        ),
        (Some(l), Some(h), None) => format!(
            "trust horizon: λ = {l:.3} 1/s, ln(tol/δ0)/λ = {h:.3} s: beyond the run (perturbations grew ×{:.3})",
            t.amplification
        ),
        (Some(l), None, None) => {
            format!("trust horizon: unlimited (λ = {l:.3} 1/s: perturbations do not grow)")
        }
        (None, _, None) => "trust horizon: unavailable".to_string(),
    }
}

/// Each state component's scale over `scenario`'s horizon at its own dt (the reference's
/// range, or what [`crate::accuracy`] falls back to), or the declared one.
fn reference_scales(scenario: &Resolved) -> Vec<f64> {
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let mut tracker = AccuracyTracker::new(x0);
    let mut reference = model.reference(scenario.engine.dt, scenario.reference);
    if reference.reset(0.0, x0).is_ok() {
        let (mut u, mut x) = (vec![0.0; model.info().m()], vec![0.0; x0.len()]);
        for k in 0..scenario.ticks {
            scenario.sample_input(k as f64 * scenario.engine.dt, &mut u);
            if reference.step(&u).is_err() {
                break;
            }
            reference.state(&mut x);
            tracker.observe_reference(&x);
        }
    }
    tracker
        .scales(model.info().states, scenario.reference)
        .into_iter()
        .map(|(s, _)| s)
        .collect()
}

/// `max_i |a_i − b_i| / s_i`.
fn scaled_diff(a: &[f64], b: &[f64], scales: &[f64]) -> f64 {
    (0..a.len()).fold(0.0f64, |m, i| m.max((a[i] - b[i]).abs() / scales[i]))
}

/// The reference's own error at the horizon at step `dt`: against a reference 100× tighter
/// (at least round-off, `ε·‖x(T)‖∞`). Where the tighter one fails, the tolerance itself. Both
/// as `max_i |Δ_i|` and in each component's scale (`max_i |Δ_i| / s_i`).
fn reference_error(scenario: &Resolved, dt: f64, scales: &[f64]) -> (f64, f64) {
    let tight = Tolerance {
        rtol: 1e-2 * scenario.reference.rtol,
        atol: 1e-2 * scenario.reference.atol,
    };
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let (mut a, mut b) = (
        model.reference(dt, scenario.reference),
        model.reference(dt, tight),
    );
    let fallback = scenario
        .reference
        .atol
        .max(scenario.reference.rtol * norm(x0));
    let smallest = scales.iter().copied().fold(f64::INFINITY, f64::min);
    let fallback = (fallback, fallback / smallest);
    if a.reset(0.0, x0).and_then(|()| b.reset(0.0, x0)).is_err() {
        return fallback;
    }
    let mut u = vec![0.0; model.info().m()];
    for k in 0..(scenario.horizon / dt).round() as u64 {
        scenario.sample_input(k as f64 * dt, &mut u);
        if a.step(&u).and_then(|()| b.step(&u)).is_err() {
            return fallback;
        }
    }
    let (mut xa, mut xb) = (vec![0.0; x0.len()], vec![0.0; x0.len()]);
    a.state(&mut xa);
    b.state(&mut xb);
    let apart = xa
        .iter()
        .zip(&xb)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    let round_off =
        (0..xb.len()).fold(0.0f64, |m, i| m.max(f64::EPSILON * xb[i].abs() / scales[i]));
    (
        apart.max(f64::EPSILON * norm(&xb)),
        scaled_diff(&xa, &xb, scales).max(round_off),
    )
}

/// `‖x‖∞`.
fn norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn check_spec(spec: &SweepSpec, resolved: &Resolved) -> Result<(), ScenarioError> {
    if spec.dts.is_empty() {
        return Err(ScenarioError::field(
            "dt",
            "(none)",
            "give at least one step",
        ));
    }
    if spec.substeps.is_empty() {
        return Err(ScenarioError::field(
            "substeps",
            "(none)",
            "give at least one",
        ));
    }
    if spec.flavours.is_empty() {
        return Err(ScenarioError::field(
            "flavour",
            "(none)",
            "give at least one",
        ));
    }
    for &dt in &spec.dts {
        if !(dt.is_finite() && dt > 0.0 && dt <= resolved.horizon) {
            return Err(ScenarioError::field(
                "dt",
                dt,
                format!(
                    "must be > 0 and at most the horizon ({} s)",
                    analytic::Num(resolved.horizon)
                ),
            ));
        }
    }
    if let Some(&0) = spec.substeps.iter().find(|&&n| n == 0) {
        return Err(ScenarioError::field("substeps", 0, "must be >= 1"));
    }
    Ok(())
}

/// Steps the reference and every harness method at `(dt, substeps)` in lockstep; returns
/// each method's point and the seconds spent stepping it.
fn harness_pass(
    scenario: &Resolved,
    dt: f64,
    substeps: usize,
    methods: &[Method],
    scales: &[f64],
) -> Result<Vec<(SweepPoint, f64)>, ScenarioError> {
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let n = x0.len();
    let ticks = (scenario.horizon / dt).round() as u64;
    let start_error = |e: analytic::StepError| {
        ScenarioError::field("initial_state", format!("{x0:?}"), e.to_string())
    };
    let mut reference = model.reference(dt, scenario.reference);
    reference.reset(0.0, x0).map_err(start_error)?;
    struct Lane {
        method: Method,
        stepper: Box<dyn Stepper>,
        x: Vec<f64>,
        max: f64,
        last: f64,
        last_scaled: f64,
        diverged: Option<f64>,
        spent: f64,
    }
    let mut lanes = methods
        .iter()
        .map(|&method| {
            let mut stepper = model.integrator(method, dt, substeps);
            stepper.reset(0.0, x0).map_err(start_error)?;
            Ok(Lane {
                method,
                stepper,
                x: vec![0.0; n],
                max: 0.0,
                last: 0.0,
                last_scaled: 0.0,
                diverged: None,
                spent: 0.0,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let (mut u, mut x_ref) = (vec![0.0; model.info().m()], vec![0.0; n]);
    for k in 0..ticks {
        scenario.sample_input(k as f64 * dt, &mut u);
        if let Err(e) = reference.step(&u) {
            // Without a reference nothing further can be measured: every lane stops here.
            for lane in lanes.iter_mut().filter(|l| l.diverged.is_none()) {
                lane.diverged = Some(e.time());
            }
            break;
        }
        reference.state(&mut x_ref);
        for lane in lanes.iter_mut().filter(|l| l.diverged.is_none()) {
            let start = Instant::now();
            let stepped = lane.stepper.step(&u);
            lane.spent += start.elapsed().as_secs_f64();
            lane.stepper.state(&mut lane.x);
            match stepped {
                Err(e) => lane.diverged = Some(e.time()),
                Ok(()) if lane.x.iter().any(|v| v.abs() > BLOW_UP) => {
                    lane.diverged = Some(lane.stepper.time());
                }
                Ok(()) => {
                    let e = max_abs_diff(&lane.x, &x_ref);
                    lane.max = lane.max.max(e);
                    lane.last = e;
                    lane.last_scaled = scaled_diff(&lane.x, &x_ref, scales);
                }
            }
        }
    }
    Ok(lanes
        .into_iter()
        .map(|l| {
            let ok = l.diverged.is_none();
            (
                SweepPoint {
                    side: l.method.name().to_string(),
                    kind: SideKind::Harness,
                    dt,
                    substeps,
                    h: dt / substeps as f64,
                    error_final: ok.then_some(l.last),
                    error_final_scaled: ok.then_some(l.last_scaled),
                    error_max: ok.then_some(l.max),
                    diverged_at: l.diverged,
                },
                l.spent,
            )
        })
        .collect())
}

/// Fits the order of one side's curve `(h, error)` (error `None`: diverged) over the errors
/// between `floor` and `ceiling`.
pub fn converge(
    side: String,
    kind: SideKind,
    expected_order: Option<u32>,
    curve: &[(f64, Option<f64>)],
    (floor, ceiling): (f64, f64),
) -> Convergence {
    let (curve, spread) = merge_equal_h(curve);
    let resolved = |e: Option<f64>| e.filter(|&e| e.is_finite() && e > floor && e < ceiling);
    // Indices (into `curve`) of the usable points, in order of decreasing h.
    let usable: Vec<usize> = (0..curve.len())
        .filter(|&i| resolved(curve[i].1).is_some())
        .collect();
    let window = asymptotic_window(&curve, &usable);
    let mut c = Convergence {
        side,
        kind,
        expected_order,
        fit: None,
        range: None,
        flattens_below: None,
        floor_error: None,
        floor_cause: None,
        pre_asymptotic_above: None,
        finding: String::new(),
    };
    let Some((lo, hi, fit)) = window else {
        let diverged = curve.iter().filter(|p| p.1.is_none()).count();
        let smallest = curve
            .iter()
            .filter_map(|p| p.1)
            .fold(f64::INFINITY, f64::min);
        c.finding = if !smallest.is_finite() {
            "every point diverged: no order".to_string()
        } else if smallest >= ceiling {
            format!(
                "every error is at least {ceiling:.1e} of a component's scale: this side does not track the model at \
                 these steps ({diverged} diverged)"
            )
        } else if usable.is_empty() && smallest <= floor {
            c.floor_error = Some(smallest);
            c.floor_cause = Some(FloorCause::Reference);
            format!(
                "every error is at or below the reference floor ({floor:.1e}): too accurate to \
                 fit an order here (use larger dt or a longer horizon)"
            )
        } else if usable.len() < MIN_POINTS {
            format!(
                "{} points between the reference floor and saturation ({diverged} diverged): \
                 too few to fit an order (at least {MIN_POINTS})",
                usable.len()
            )
        } else {
            let floor_error = usable
                .iter()
                .filter_map(|&i| curve[i].1)
                .fold(f64::INFINITY, f64::min);
            c.floor_error = Some(floor_error);
            c.floor_cause = Some(FloorCause::Side);
            format!(
                "no convergent range: the error stays near {floor_error:.2e} over h = \
                 {:.3e}…{:.3e} (an error floor of this side)",
                curve.last().map_or(0.0, |p| p.0),
                curve[0].0
            )
        };
        return c;
    };
    let (h_lo, h_hi) = (curve[lo].0, curve[hi].0);
    c.fit = Some(fit);
    c.range = Some([h_lo, h_hi]);
    let mut finding = format!(
        "order {:.2} (r² = {:.4}) over h = {h_lo:.3e}…{h_hi:.3e}",
        fit.slope, fit.r2
    );
    if let Some(p) = expected_order {
        finding.push_str(&format!(" (formal order {p})"));
    }
    if hi > 0 {
        c.pre_asymptotic_above = Some(h_hi);
        let diverged = curve[..hi].iter().filter(|p| p.1.is_none()).count();
        finding.push_str(&format!(
            "; pre-asymptotic above h = {h_hi:.3e}{}",
            if diverged > 0 {
                format!(" ({diverged} diverged)")
            } else {
                String::new()
            }
        ));
    }
    if lo + 1 < curve.len() {
        let below = &curve[lo + 1..];
        let floor_error = below
            .iter()
            .filter_map(|p| p.1)
            .fold(f64::INFINITY, f64::min);
        let at_reference = below.iter().any(|p| resolved(p.1).is_none());
        c.flattens_below = Some(h_lo);
        if floor_error.is_finite() {
            c.floor_error = Some(floor_error);
        }
        let cause = if at_reference {
            FloorCause::Reference
        } else {
            FloorCause::Side
        };
        c.floor_cause = Some(cause);
        finding.push_str(&match cause {
            FloorCause::Reference => format!(
                "; below h = {h_lo:.3e} the error ({floor_error:.2e}) is under the reference \
                 floor ({floor:.1e}): not resolved"
            ),
            FloorCause::Side => format!(
                "; flattens below h = {h_lo:.3e} at {floor_error:.2e} (an error floor of this side)"
            ),
        });
    }
    if spread > EQUAL_H_SPREAD {
        finding.push_str(&format!(
            "; at equal h = dt/substeps the errors differ by up to ×{spread:.3} (dt and substeps \
             are not interchangeable)"
        ));
    }
    c.finding = finding;
    c
}

/// Errors at equal `h` from different `(dt, substeps)` that differ by more than this factor
/// are reported.
pub const EQUAL_H_SPREAD: f64 = 1.01;

/// The curve sorted by decreasing `h`, points of equal `h` (to 1e-12) merged into one whose
/// error is their geometric mean (`None` if any diverged), and the largest ratio of errors
/// among merged points.
fn merge_equal_h(curve: &[(f64, Option<f64>)]) -> (Vec<(f64, Option<f64>)>, f64) {
    let mut sorted = curve.to_vec();
    sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut merged: Vec<(f64, Vec<Option<f64>>)> = Vec::new();
    for (h, e) in sorted {
        match merged.last_mut() {
            Some((mh, es)) if (*mh - h).abs() <= 1e-12 * mh.abs() => es.push(e),
            _ => merged.push((h, vec![e])),
        }
    }
    let mut spread = 1.0f64;
    let out = merged
        .into_iter()
        .map(|(h, es)| {
            let all: Option<Vec<f64>> = es.into_iter().collect();
            let e = all.map(|v| {
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
                if lo > 0.0 {
                    spread = spread.max(hi / lo);
                }
                if v.iter().all(|&e| e > 0.0) {
                    (v.iter().map(|e| e.ln()).sum::<f64>() / v.len() as f64).exp()
                } else {
                    lo
                }
            });
            (h, e)
        })
        .collect();
    (out, spread)
}

/// The asymptotic range: `(lo, hi, fit)` with `hi ≤ lo` indices into `curve` (sorted by
/// decreasing h), the longest run of consecutive usable points whose local slopes agree with
/// the fit; among equally long runs, the one at the smallest h.
fn asymptotic_window(
    curve: &[(f64, Option<f64>)],
    usable: &[usize],
) -> Option<(usize, usize, LogLogFit)> {
    // Runs of usable points that are consecutive in `curve` (no diverged or floored point
    // in between).
    let mut runs: Vec<Vec<usize>> = Vec::new();
    for &i in usable {
        match runs.last_mut() {
            Some(run) if run.last() == Some(&(i - 1)) => run.push(i),
            _ => runs.push(vec![i]),
        }
    }
    let mut best: Option<(usize, usize, LogLogFit)> = None;
    for run in &runs {
        for len in (MIN_POINTS..=run.len()).rev() {
            if best.as_ref().is_some_and(|(lo, hi, _)| lo - hi + 1 > len) {
                break;
            }
            for start in (0..=run.len() - len).rev() {
                let idx = &run[start..start + len];
                let h: Vec<f64> = idx.iter().map(|&i| curve[i].0).collect();
                let e: Vec<f64> = idx.iter().filter_map(|&i| curve[i].1).collect();
                let Some(fit) = fit_loglog(&h, &e) else {
                    continue;
                };
                if fit.slope < FLAT {
                    continue;
                }
                let agree = (1..h.len()).all(|k| {
                    let local = (e[k - 1] / e[k]).log10() / (h[k - 1] / h[k]).log10();
                    (local - fit.slope).abs() <= SLOPE_AGREEMENT * fit.slope.max(1.0)
                });
                let (lo, hi) = (idx[len - 1], idx[0]);
                let better = match &best {
                    None => true,
                    Some((blo, bhi, _)) => {
                        len > blo - bhi + 1 || (len == blo - bhi + 1 && lo > *blo)
                    }
                };
                if agree && better {
                    best = Some((lo, hi, fit));
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(hs: &[f64], f: impl Fn(f64) -> f64) -> Vec<(f64, Option<f64>)> {
        hs.iter().map(|&h| (h, Some(f(h)))).collect()
    }

    const HS: [f64; 7] = [0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125, 0.0015625];

    #[test]
    fn fits_a_clean_power_law() {
        let c = converge(
            "rk4".into(),
            SideKind::Harness,
            Some(4),
            &curve(&HS, |h| 2.0 * h.powi(4)),
            (2e-10, 1.0),
        );
        let fit = c.fit.unwrap();
        assert!((fit.slope - 4.0).abs() < 1e-9, "{c:?}");
        assert_eq!(fit.points, 5, "two smallest are below the floor: {c:?}");
        assert_eq!(c.floor_cause, Some(FloorCause::Reference));
        assert_eq!(c.flattens_below, Some(0.00625));
    }

    #[test]
    fn finds_a_side_floor_and_a_pre_asymptotic_start() {
        // Order 1 with an error floor of 1e-5 (constraint softness) and a blown-up first point.
        let mut c = curve(&HS, |h| 1e-2 * h + 1e-5);
        c[0].1 = None;
        let c = converge(
            "impulse".into(),
            SideKind::Engine,
            Some(1),
            &c,
            (1e-12, 1.0),
        );
        let fit = c.fit.unwrap();
        assert!((fit.slope - 1.0).abs() < 0.15, "{c:?}");
        assert_eq!(c.floor_cause, Some(FloorCause::Side), "{c:?}");
        assert_eq!(c.pre_asymptotic_above, Some(0.05), "{c:?}");
        assert!(c.flattens_below.unwrap() < 0.05, "{c:?}");
    }

    #[test]
    fn a_flat_curve_has_no_order() {
        let c = converge(
            "x".into(),
            SideKind::Engine,
            None,
            &curve(&HS, |_| 3e-3),
            (1e-12, 1.0),
        );
        assert!(c.fit.is_none());
        assert_eq!(c.floor_cause, Some(FloorCause::Side));
    }
}
