//! A sweep cut into units ([`SweepPlan`]): the header fixed before any side runs (the trust
//! horizon), each unit's output, and the shard protocol ([`crate::shard::Plan`]) that runs them
//! anywhere and merges them.

use analytic::{Kind, Method};
use rapier_scenes::{EngineSettings, Flavour};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::run::{RunOptions, run};
use crate::scenario::BLOW_UP;
use crate::scenario::Scenario;
use crate::shard;
use crate::trust::{TrustHorizon, TrustTracker};

use super::fit::{FLOOR_MARGIN, SATURATION, converge};
use super::passes::{harness_pass, reference_error, reference_scales};
use super::results::{SideKind, SweepPoint, SweepReport, SweepTimings};
use super::spec::{SweepSpec, check_spec};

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
pub(super) enum SweepUnit {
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
pub(super) fn finest(spec: &SweepSpec) -> (f64, usize) {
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
pub(super) fn trust_limit(scenario: &Resolved) -> Result<Option<f64>, ScenarioError> {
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
