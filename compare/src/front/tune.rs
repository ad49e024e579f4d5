//! `tune`: the cheapest setting of a grid that meets the scenario's tolerance, with the flags
//! and the Rust that reproduce it.

use std::time::Instant;

use serde::Serialize;

use crate::error::ScenarioError;
use crate::progress::Progress;
use crate::scenario::Scenario;
use crate::shard;
use crate::text::{sci, table};
use crate::verdict::Verdict;

use super::command::{joints_as_rust, run_args, shell_command};
use super::grid::Grid;
use super::plan::FrontPlan;
use super::points::FrontPoint;
use super::table::POINT_HEADER;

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
