//! A front cut into units ([`FrontPlan`]), one setting each, and the shard protocol
//! ([`crate::shard::Plan`]) that runs them anywhere and merges them.

use rapier_scenes::{EngineSettings, Flavour};
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::run::{RunOptions, run};
use crate::scenario::Scenario;
use crate::shard;
use crate::stats::spearman;
use crate::verdict::Verdict;

use super::grid::Grid;
use super::points::{
    FrontOutcome, FrontPoint, FrontReport, FrontTimings, OutcomeTimings, mark_pareto,
};

/// Runs every setting of `grid` on `base`: the [`FrontPlan`]'s every unit, assembled (see
/// [`crate::shard`] to run it on many machines).
pub fn front(base: &Scenario, grid: &Grid) -> Result<FrontReport, ScenarioError> {
    shard::run_whole(&FrontPlan::new(base, grid)?, &())
}

/// A front cut into units: one full run per setting of the grid, cheapest first.
pub struct FrontPlan {
    base: Scenario,
    pub(super) resolved: Resolved,
    pub(super) settings: Vec<(&'static Flavour, EngineSettings)>,
    pub(super) ids: Vec<String>,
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
