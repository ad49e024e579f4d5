//! Speed–accuracy fronts over engine settings (dt × substeps × stabilisation iterations ×
//! velocity iterations × flavour), and `tune`: the cheapest setting that meets a tolerance.
//!
//! Every setting is a full [`run`] of the scenario — the same code path, tolerances and trust
//! horizon as `xval run` — so a setting `tune` returns passes `xval run` with those flags
//! (`Chosen::args` are those flags).
//!
//! **Cost.** The deterministic cost of a setting is its *solver work*: passes over the bodies
//! per simulated second, `(1/dt) · substeps · (pgs_iterations + 1 + stabilization_iterations)`
//! — each Rapier substep runs the velocity solver `pgs_iterations` times, integrates the
//! positions once and runs `stabilization_iterations` stabilisation passes. It is what grows
//! with the size of a scene; the fixed per-step bookkeeping of Rapier, which dominates tiny
//! scenes, is left out, and ties are broken towards the larger `dt` (fewer steps). The
//! Pareto front and `tune`'s choice use it, so they are the same from run to run. The
//! *measured* engine time per simulated second is reported beside it, under `timings`, with
//! (for a front) the passing setting that is cheapest in measured time on this machine.

use std::time::Instant;

use analytic::Kind;
use rapier_scenes::{EngineSettings, Flavour, Joints};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::report::{Progress, sci, table};
use crate::run::{RunOptions, Verdict, run};
use crate::scenario::{Resolved, Scenario};
use crate::shard;

/// The settings a front or a tune explores.
#[derive(Clone)]
pub struct Grid {
    pub dts: Vec<f64>,
    pub substeps: Vec<usize>,
    pub stabilization_iterations: Vec<usize>,
    pub pgs_iterations: Vec<usize>,
    pub flavours: Vec<&'static Flavour>,
}

/// Step ladder of the default grid, as multiples of the scenario's `dt`.
pub const LADDER: [f64; 6] = [2.0, 1.0, 0.5, 0.25, 0.125, 0.0625];

/// Step ladder of the modest grid the report runs.
pub const MODEST_LADDER: [f64; 3] = [1.0, 0.5, 0.25];

impl Grid {
    /// `dt·{2, 1, 1/2, 1/4, 1/8, 1/16}` × substeps {1, 2, 4, 8} × stabilisation {0, 1} × the
    /// scenario's velocity iterations × every flavour. A discrete-time system's tick is its
    /// map's, not a setting: it gets the scenario's settings only, in every flavour.
    pub fn default_for(scenario: &Resolved) -> Self {
        if scenario.model.info().kind == Kind::Discrete {
            return Grid::scenario_only(scenario);
        }
        Grid {
            dts: LADDER.iter().map(|k| k * scenario.engine.dt).collect(),
            substeps: vec![1, 2, 4, 8],
            stabilization_iterations: vec![0, 1],
            pgs_iterations: vec![scenario.engine.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// The report's: `dt·{1, 1/2, 1/4}` × substeps {1, 4} × the scenario's iterations × every
    /// flavour (a discrete-time system: the scenario's settings only).
    pub fn modest(scenario: &Resolved) -> Self {
        if scenario.model.info().kind == Kind::Discrete {
            return Grid::scenario_only(scenario);
        }
        Grid {
            dts: MODEST_LADDER
                .iter()
                .map(|k| k * scenario.engine.dt)
                .collect(),
            substeps: vec![1, 4],
            stabilization_iterations: vec![scenario.engine.stabilization_iterations],
            pgs_iterations: vec![scenario.engine.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// The scenario's own settings in every flavour.
    fn scenario_only(scenario: &Resolved) -> Self {
        let e = scenario.engine;
        Grid {
            dts: vec![e.dt],
            substeps: vec![e.substeps],
            stabilization_iterations: vec![e.stabilization_iterations],
            pgs_iterations: vec![e.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// Every setting, cheapest first (ties: larger dt, then the grid's order).
    fn settings(&self) -> Vec<(&'static Flavour, EngineSettings)> {
        let mut out = Vec::new();
        for flavour in &self.flavours {
            for &dt in &self.dts {
                for &substeps in &self.substeps {
                    for &stabilization_iterations in &self.stabilization_iterations {
                        for &pgs_iterations in &self.pgs_iterations {
                            out.push((
                                *flavour,
                                EngineSettings {
                                    dt,
                                    substeps,
                                    stabilization_iterations,
                                    pgs_iterations,
                                    ..Default::default()
                                },
                            ));
                        }
                    }
                }
            }
        }
        // A stable sort keeps the grid's order among equals.
        out.sort_by(|a, b| {
            work(&a.1)
                .total_cmp(&work(&b.1))
                .then(b.1.dt.total_cmp(&a.1.dt))
        });
        out
    }

    fn check(&self) -> Result<(), ScenarioError> {
        for (field, empty) in [
            ("dt", self.dts.is_empty()),
            ("substeps", self.substeps.is_empty()),
            (
                "stabilization_iterations",
                self.stabilization_iterations.is_empty(),
            ),
            ("pgs_iterations", self.pgs_iterations.is_empty()),
            ("flavour", self.flavours.is_empty()),
        ] {
            if empty {
                return Err(ScenarioError::field(field, "(none)", "give at least one"));
            }
        }
        Ok(())
    }
}

/// Solver passes over the bodies per simulated second (see the module doc).
pub fn work(s: &EngineSettings) -> f64 {
    s.substeps as f64 * (s.pgs_iterations + 1 + s.stabilization_iterations) as f64 / s.dt
}

/// One setting and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    pub flavour: &'static str,
    pub joints: Option<Joints>,
    pub dt: f64,
    pub substeps: usize,
    pub stabilization_iterations: usize,
    pub pgs_iterations: usize,
    /// Solver passes per simulated second.
    pub work: f64,
    pub verdict: Verdict,
    /// The engine's state error the verdict judged (within the trust horizon); `None` when
    /// the run diverged.
    pub error: Option<f64>,
    pub energy_drift: Option<f64>,
    pub diverged_at: Option<f64>,
    /// On the Pareto front of (work, error).
    pub pareto: bool,
}

impl FrontPoint {
    fn of(flavour: &'static Flavour, s: EngineSettings, outcome: &FrontOutcome) -> Self {
        FrontPoint {
            flavour: flavour.name,
            joints: flavour.joints,
            dt: s.dt,
            substeps: s.substeps,
            stabilization_iterations: s.stabilization_iterations,
            pgs_iterations: s.pgs_iterations,
            work: work(&s),
            verdict: outcome.verdict,
            error: outcome.error,
            energy_drift: outcome.energy_drift,
            diverged_at: outcome.diverged_at,
            pareto: false,
        }
    }

    fn settings(&self) -> EngineSettings {
        EngineSettings {
            dt: self.dt,
            substeps: self.substeps,
            stabilization_iterations: self.stabilization_iterations,
            pgs_iterations: self.pgs_iterations,
            ..Default::default()
        }
    }
}

/// Marks the points no other point beats in both work and error.
fn mark_pareto(points: &mut [FrontPoint]) {
    let dominated = |p: &FrontPoint, all: &[FrontPoint]| {
        let Some(e) = p.error else { return true };
        all.iter().any(|q| {
            q.error
                .is_some_and(|qe| q.work <= p.work && qe <= e && (q.work < p.work || qe < e))
        })
    };
    let flags: Vec<bool> = points.iter().map(|p| !dominated(p, points)).collect();
    for (p, on) in points.iter_mut().zip(flags) {
        p.pareto = on;
    }
}

/// A speed–accuracy front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub horizon: f64,
    pub tolerance_state: f64,
    pub tolerance_energy: Option<f64>,
    /// Every setting, cheapest first.
    pub points: Vec<FrontPoint>,
    pub timings: FrontTimings,
}

/// Wall-clock figures of a front: the measured cost of each point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontTimings {
    pub total: f64,
    /// Measured engine µs per simulated second, in the order of the points.
    pub engine_us_per_simulated_second: Vec<f64>,
    /// Spearman rank correlation between solver work and measured cost over the points.
    pub work_rank_correlation: Option<f64>,
    /// Index of the passing point with the smallest measured cost.
    pub cheapest_passing_measured: Option<usize>,
}

/// Runs every setting of `grid` on `base`: the [`FrontPlan`]'s every unit, assembled (see
/// [`crate::shard`] to run it on many machines).
pub fn front(base: &Scenario, grid: &Grid) -> Result<FrontReport, ScenarioError> {
    shard::run_whole(&FrontPlan::new(base, grid)?, &())
}

/// A front cut into units: one full run per setting of the grid, cheapest first.
pub struct FrontPlan {
    base: Scenario,
    resolved: Resolved,
    settings: Vec<(&'static Flavour, EngineSettings)>,
    ids: Vec<String>,
}

/// What rebuilds a [`FrontPlan`]: the scenario and its settings, cheapest first.
#[derive(Debug, Serialize, Deserialize)]
pub struct FrontHeader {
    base: Scenario,
    settings: Vec<FrontSetting>,
}

/// One setting of a front, by flavour name.
#[derive(Debug, Serialize, Deserialize)]
pub struct FrontSetting {
    flavour: String,
    engine: EngineSettings,
}

/// What one setting's run gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontOutcome {
    pub verdict: Verdict,
    /// The engine's state error within the trust horizon; `None` when the run diverged.
    pub error: Option<f64>,
    pub energy_drift: Option<f64>,
    pub diverged_at: Option<f64>,
    pub timings: OutcomeTimings,
}

/// The measured cost of one setting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutcomeTimings {
    pub engine_us_per_simulated_second: f64,
}

impl FrontPlan {
    /// Checks the grid and lists its settings, cheapest first.
    pub fn new(base: &Scenario, grid: &Grid) -> Result<Self, ScenarioError> {
        grid.check()?;
        Self::build(base.clone(), grid.settings())
    }

    fn build(
        base: Scenario,
        settings: Vec<(&'static Flavour, EngineSettings)>,
    ) -> Result<Self, ScenarioError> {
        let resolved = base.resolve()?;
        let ids = settings
            .iter()
            .map(|(f, s)| {
                format!(
                    "{} dt={} substeps={} stab={} pgs={}",
                    f.name, s.dt, s.substeps, s.stabilization_iterations, s.pgs_iterations
                )
            })
            .collect();
        Ok(FrontPlan {
            base,
            resolved,
            settings,
            ids,
        })
    }
}

impl shard::Plan for FrontPlan {
    const STUDY: &'static str = "front";
    type Header = FrontHeader;
    type Output = FrontOutcome;
    type Report = FrontReport;

    fn ids(&self) -> &[String] {
        &self.ids
    }

    fn run_unit(&self, unit: usize) -> Result<FrontOutcome, ScenarioError> {
        let (flavour, settings) = self.settings[unit];
        let r = run(
            &self.base.with_engine(flavour, settings).resolve()?,
            RunOptions::default(),
        )?;
        let diverged = r.divergence.as_ref().map(|d| d.t);
        Ok(FrontOutcome {
            verdict: r.band_verdict,
            error: diverged
                .is_none()
                .then_some(r.metrics.trust.judged_error_max),
            energy_drift: r.metrics.engine.energy_drift.map(|d| d.max),
            diverged_at: diverged,
            timings: OutcomeTimings {
                engine_us_per_simulated_second: 1e6 * r.timings.engine / r.scenario.horizon,
            },
        })
    }

    fn header(&self) -> FrontHeader {
        FrontHeader {
            base: self.base.clone(),
            settings: self
                .settings
                .iter()
                .map(|(f, engine)| FrontSetting {
                    flavour: f.name.to_string(),
                    engine: *engine,
                })
                .collect(),
        }
    }

    fn from_header(h: FrontHeader) -> Result<Self, ScenarioError> {
        let system = crate::registry::find(&h.base.system)?;
        let settings = h
            .settings
            .iter()
            .map(|s| Ok((system.flavour(&s.flavour)?, s.engine)))
            .collect::<Result<_, ScenarioError>>()?;
        Self::build(h.base, settings)
    }

    fn assemble(
        &self,
        outcomes: Vec<FrontOutcome>,
        seconds: f64,
    ) -> Result<FrontReport, ScenarioError> {
        let mut points: Vec<FrontPoint> = self
            .settings
            .iter()
            .zip(&outcomes)
            .map(|(&(flavour, s), outcome)| FrontPoint::of(flavour, s, outcome))
            .collect();
        mark_pareto(&mut points);
        let measured: Vec<f64> = outcomes
            .iter()
            .map(|o| o.timings.engine_us_per_simulated_second)
            .collect();
        let work: Vec<f64> = points.iter().map(|p| p.work).collect();
        let cheapest_passing_measured = (0..points.len())
            .filter(|&k| points[k].verdict == Verdict::Pass)
            .min_by(|&a, &b| measured[a].total_cmp(&measured[b]));
        let r = &self.resolved;
        let info = r.model.info();
        Ok(FrontReport {
            system: info.id,
            exercise: info.exercise,
            horizon: r.horizon,
            tolerance_state: r.tolerances.state,
            tolerance_energy: r.tolerances.energy,
            points,
            timings: FrontTimings {
                total: seconds,
                work_rank_correlation: spearman(&work, &measured),
                cheapest_passing_measured,
                engine_us_per_simulated_second: measured,
            },
        })
    }
}

impl FrontPoint {
    /// The table cells of a point: setting, work, error, drift, verdict.
    fn cells(&self) -> Vec<String> {
        vec![
            self.flavour.to_string(),
            format!("{:.3e}", self.dt),
            self.substeps.to_string(),
            self.stabilization_iterations.to_string(),
            self.pgs_iterations.to_string(),
            format!("{:.0}", self.work),
            match (self.error, self.diverged_at) {
                (Some(e), _) => sci(Some(e)),
                (None, Some(t)) => format!("diverged at {t:.3} s"),
                (None, None) => "—".to_string(),
            },
            sci(self.energy_drift),
            verdict_word(self.verdict).to_string(),
        ]
    }
}

const POINT_HEADER: [&str; 9] = [
    "flavour",
    "dt",
    "substeps",
    "stab",
    "pgs",
    "work",
    "error",
    "energy drift",
    "verdict",
];

fn verdict_word(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "pass",
        Verdict::Fail => "fail",
        Verdict::Diverged => "diverged",
    }
}

impl FrontReport {
    /// The Pareto front, then every point.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): speed–accuracy over {} settings, horizon {} s, state tolerance \
             {:e}\nwork = solver passes per simulated second, (1/dt)·substeps·(pgs + 1 + stab); \
             error = engine state error within the trust horizon\n\nPareto front\n",
            self.system,
            self.exercise,
            self.points.len(),
            self.horizon,
            self.tolerance_state
        );
        let front: Vec<Vec<String>> = self
            .points
            .iter()
            .filter(|p| p.pareto)
            .map(FrontPoint::cells)
            .collect();
        out.push_str(&table(&POINT_HEADER, &front));
        out.push_str("\nevery setting, cheapest first\n");
        let mut header = POINT_HEADER.to_vec();
        header.push("µs per simulated s");
        let rows: Vec<Vec<String>> = self
            .points
            .iter()
            .zip(&self.timings.engine_us_per_simulated_second)
            .map(|(p, us)| {
                let mut row = p.cells();
                row.push(format!("{us:.0}"));
                row
            })
            .collect();
        out.push_str(&table(&header, &rows));
        if let Some(rho) = self.timings.work_rank_correlation {
            out.push_str(&format!(
                "rank correlation of work with measured cost: {rho:.3}\n"
            ));
        }
        if let Some(k) = self.timings.cheapest_passing_measured {
            let p = &self.points[k];
            out.push_str(&format!(
                "cheapest passing setting in measured time on this machine: {} dt = {:.3e}, {} substeps, stab {}, pgs {}\n",
                p.flavour, p.dt, p.substeps, p.stabilization_iterations, p.pgs_iterations
            ));
        }
        out
    }
}

/// What `tune` found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneReport {
    pub system: &'static str,
    pub exercise: &'static str,
    pub horizon: f64,
    pub tolerance_state: f64,
    pub tolerance_energy: Option<f64>,
    /// Settings in the grid.
    pub grid_size: usize,
    /// The cheapest passing setting; `None` when none in the grid passes.
    pub chosen: Option<Chosen>,
    /// Every setting run, cheapest first (the search stops at the first that passes).
    pub evaluated: Vec<FrontPoint>,
    pub timings: TuneTimings,
}

/// The chosen setting, ready to paste.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Chosen {
    pub point: FrontPoint,
    /// Rapier's `IntegrationParameters`, as Rust.
    pub integration_parameters: String,
    /// How the scene's joints are made, as Rust, and what the flavour is.
    pub joints: String,
    /// `xval run` arguments that reproduce the run (`argv[1..]`).
    pub args: Vec<String>,
    /// The same, as one shell command.
    pub command: String,
}

/// Wall-clock figures of a tune.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneTimings {
    pub total: f64,
    /// Measured engine µs per simulated second, in the order of `evaluated`.
    pub engine_us_per_simulated_second: Vec<f64>,
}

impl TuneReport {
    /// The choice as Rust to paste, then what was tried.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{} (exercise {}): cheapest setting with state error ≤ {:e} over {} s{} ({} of {} settings run)\n\n",
            self.system,
            self.exercise,
            self.tolerance_state,
            self.horizon,
            self.tolerance_energy
                .map_or(String::new(), |e| format!(" and energy drift ≤ {e:e}")),
            self.evaluated.len(),
            self.grid_size
        );
        match &self.chosen {
            None => out.push_str(
                "no setting in the grid meets the tolerance: widen the grid (--dt, --substeps)\n",
            ),
            Some(c) => {
                out.push_str(&format!(
                    "chosen: {} (work {:.0} passes/s, error {})\n\n{}\n{}\n\nreproduce: {}\n",
                    c.point.flavour,
                    c.point.work,
                    sci(c.point.error),
                    c.integration_parameters,
                    c.joints,
                    c.command
                ));
            }
        }
        out.push_str("\ntried, cheapest first\n");
        let rows: Vec<Vec<String>> = self.evaluated.iter().map(FrontPoint::cells).collect();
        out.push_str(&table(&POINT_HEADER, &rows));
        out
    }
}

/// The cheapest setting of `grid` whose run of `base` passes (state error within
/// `base.tolerances.state` inside the trust horizon, energy drift within its tolerance).
///
/// Settings are run in order of solver work (ties: the larger `dt`, then the grid's order:
/// flavours as listed); the first that passes is chosen, and the search stops there.
pub fn tune(
    base: &Scenario,
    grid: &Grid,
    progress: &dyn Progress,
) -> Result<TuneReport, ScenarioError> {
    let started = Instant::now();
    let plan = FrontPlan::new(base, grid)?;
    let info = plan.resolved.model.info();
    let mut evaluated: Vec<FrontPoint> = Vec::new();
    let mut measured = Vec::new();
    let mut chosen = None;
    progress.begin(plan.settings.len());
    for (k, &(flavour, s)) in plan.settings.iter().enumerate() {
        let outcome = shard::Plan::run_unit(&plan, k)?;
        progress.done(&plan.ids[k]);
        measured.push(outcome.timings.engine_us_per_simulated_second);
        evaluated.push(FrontPoint::of(flavour, s, &outcome));
        if outcome.verdict == Verdict::Pass {
            chosen = Some((k, flavour));
            break;
        }
    }
    let chosen = chosen.map(|(k, flavour)| {
        let point: FrontPoint = evaluated[k].clone();
        let args = run_args(base, flavour, &point);
        Chosen {
            integration_parameters: point.settings().as_rust(),
            joints: joints_as_rust(flavour),
            command: shell_command(&args),
            args,
            point,
        }
    });
    Ok(TuneReport {
        system: info.id,
        exercise: info.exercise,
        horizon: plan.resolved.horizon,
        tolerance_state: plan.resolved.tolerances.state,
        tolerance_energy: plan.resolved.tolerances.energy,
        grid_size: plan.settings.len(),
        chosen,
        evaluated,
        timings: TuneTimings {
            total: started.elapsed().as_secs_f64(),
            engine_us_per_simulated_second: measured,
        },
    })
}

/// How a flavour's joints are made, as Rust, with its one-line description.
fn joints_as_rust(flavour: &Flavour) -> String {
    let how = match flavour.joints {
        Some(Joints::Impulse) => {
            "world.insert_impulse_joint(parent, child, joint); // Joints::Impulse".to_string()
        }
        Some(Joints::Multibody) => {
            "let h = world.insert_multibody_joint(parent, child, joint).unwrap(); \
             // Joints::Multibody; then multibody.damping_mut().fill(0.0) (Rapier's default DoF \
             damping is 0.1)"
                .to_string()
        }
        None => "// no joints: an independent formulation".to_string(),
    };
    format!("// flavour {}: {}\n{how}", flavour.name, flavour.doc)
}

/// The `xval run` arguments that reproduce `point` on `base`.
fn run_args(base: &Scenario, flavour: &Flavour, point: &FrontPoint) -> Vec<String> {
    let mut args = vec!["run".to_string(), base.system.clone()];
    let mut push = |flag: &str, value: String| {
        args.push(flag.to_string());
        args.push(value);
    };
    if let Some(v) = &base.variant {
        push("--variant", v.clone());
    }
    for (name, value) in &base.params {
        push("--param", format!("{name}={}", analytic::Num(*value)));
    }
    let state: Vec<String> = base
        .initial_state
        .iter()
        .map(|v| analytic::Num(*v).to_string())
        .collect();
    push("--state", state.join(","));
    for signal in &base.input {
        push("--input-signal", signal.to_string());
    }
    push("--t-end", base.horizon.to_string());
    push("--flavour", flavour.name.to_string());
    push("--dt", point.dt.to_string());
    push("--substeps", point.substeps.to_string());
    push(
        "--stabilization-iterations",
        point.stabilization_iterations.to_string(),
    );
    push("--pgs-iterations", point.pgs_iterations.to_string());
    push("--state-tol", base.tolerances.state.to_string());
    args
}

/// `xval a b …`, quoting what a shell would split.
fn shell_command(args: &[String]) -> String {
    let quote = |a: &String| {
        if a.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,=:/+".contains(c))
        {
            a.clone()
        } else {
            format!("'{}'", a.replace('\'', r"'\''"))
        }
    };
    std::iter::once("xval".to_string())
        .chain(args.iter().map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Spearman rank correlation; `None` with fewer than 3 points or no spread.
fn spearman(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() < 3 || a.len() != b.len() {
        return None;
    }
    let ranks = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        let mut k = 0;
        while k < idx.len() {
            // Ties share their mean rank.
            let mut end = k;
            while end + 1 < idx.len() && v[idx[end + 1]] == v[idx[k]] {
                end += 1;
            }
            for &i in &idx[k..=end] {
                r[i] = (k + end) as f64 / 2.0;
            }
            k = end + 1;
        }
        r
    };
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let (ma, mb) = (ra.iter().sum::<f64>() / n, rb.iter().sum::<f64>() / n);
    let cov: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = ra.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = rb.iter().map(|y| (y - mb).powi(2)).sum();
    (va > 0.0 && vb > 0.0).then(|| cov / (va * vb).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(work: f64, error: Option<f64>) -> FrontPoint {
        FrontPoint {
            flavour: "f",
            joints: None,
            dt: 1.0 / work,
            substeps: 1,
            stabilization_iterations: 0,
            pgs_iterations: 1,
            work,
            verdict: Verdict::Pass,
            error,
            energy_drift: None,
            diverged_at: None,
            pareto: false,
        }
    }

    #[test]
    fn pareto_keeps_the_undominated() {
        let mut p = vec![
            point(1.0, Some(1e-2)),
            point(2.0, Some(1e-3)),
            point(2.0, Some(2e-3)), // same work, worse error
            point(3.0, Some(5e-3)), // more work, worse error than 2.0
            point(4.0, None),       // diverged
            point(5.0, Some(1e-4)),
        ];
        mark_pareto(&mut p);
        let on: Vec<bool> = p.iter().map(|p| p.pareto).collect();
        assert_eq!(on, [true, true, false, false, false, true]);
    }

    #[test]
    fn spearman_of_monotone_data_is_one() {
        assert_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0], &[10.0, 20.0, 35.0, 99.0]),
            Some(1.0)
        );
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
    }

    #[test]
    fn shell_command_quotes_what_needs_it() {
        let args = vec![
            "run".to_string(),
            "a b".to_string(),
            "sine:amplitude=1".to_string(),
        ];
        assert_eq!(shell_command(&args), "xval run 'a b' sine:amplitude=1");
    }
}
