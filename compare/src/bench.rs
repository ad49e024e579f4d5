//! `xval bench`: the benchmark report users quote — per system and flavour, what a tick of the
//! engine costs, what the analytic side costs, what the converged reference costs beside the
//! engine, and what the harness adds on top.
//!
//! Measured by the command itself, on the binary being used: `cargo bench` results exist only
//! where someone ran the benches from the source tree, for whatever build that was, and
//! criterion's files are not an interface. Each scenario runs [`BenchSpec::repeat`] times, one
//! after the other on one thread (runs in parallel would compete for the cores they time), and
//! each figure is its smallest over the repetitions: preemption only ever adds time, and it
//! strikes one stretch of one run (taking the run with the smallest total still let a
//! preempted reference read 1.2× the engine where its twin, the same work, read 0.3×). The
//! harness's share is the smallest total less the smallest of each part.
//!
//! Columns (from [`Timings`] of `xval run --json`):
//!
//! | column | what |
//! |---|---|
//! | total ms | the whole run, setup included |
//! | engine µs/step | the second formulation's step (a Rapier step, a formulation's tick) |
//! | sie ns/tick | the same-class integrator of every run (semi-implicit Euler, `substeps` per tick) |
//! | rk4 ns/step | the harness's RK4 at the scenario's `dt`, one step per tick, timed alone |
//! | reference / engine | DOP853 landing on every tick, over the engine's time |
//! | twin / engine | the trust horizon's twin reference (a second DOP853), over the engine's time |
//! | harness % | `total − engine − sie − reference − twin`, of `total`: metrics, input, bookkeeping, setup |
//! | harness+twin % | the same with the twin counted as harness (the literal `total − (engine + analytic + reference)`) |

use std::time::Instant;

use analytic::Method;
use serde::Serialize;

use crate::error::ScenarioError;
use crate::report::{Progress, table};
use crate::run::{RunOptions, Timings, run};
use crate::scenario::{Resolved, Scenario};

/// How a benchmark runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BenchSpec {
    /// Runs of each scenario; each figure is its smallest over them.
    pub repeat: usize,
}

impl Default for BenchSpec {
    fn default() -> Self {
        BenchSpec { repeat: 5 }
    }
}

/// One system × flavour.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchRow {
    pub system: &'static str,
    pub flavour: &'static str,
    pub ticks: u64,
    pub engine_us_per_step: f64,
    /// The same-class integrator, per tick (`substeps` semi-implicit Euler steps).
    pub same_class_ns_per_tick: f64,
    /// The harness's RK4 at `dt`, per step.
    pub rk4_ns_per_step: f64,
    pub reference_over_engine: f64,
    pub twin_over_engine: f64,
    /// `(total − engine − same_class − reference − twin) / total`.
    pub harness_fraction: f64,
    /// `(total − engine − same_class − reference) / total`: the twin counted as harness.
    pub harness_with_twin_fraction: f64,
    /// Each figure's smallest over the repetitions.
    pub timings: Timings,
}

/// Every row, with the worst of each column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    pub repeat: usize,
    pub rows: Vec<BenchRow>,
}

/// Benchmarks the planned scenarios (see [`crate::report::plan`]), one after the other.
pub fn bench(
    plan: &[Scenario],
    spec: BenchSpec,
    progress: &dyn Progress,
) -> Result<BenchReport, ScenarioError> {
    let repeat = spec.repeat.max(1);
    progress.begin(plan.len());
    let mut rows = Vec::new();
    for scenario in plan {
        let resolved = scenario.resolve()?;
        let mut t = run(&resolved, RunOptions::default())?.timings;
        for _ in 1..repeat {
            let again = run(&resolved, RunOptions::default())?.timings;
            t = Timings {
                engine: t.engine.min(again.engine),
                reference: t.reference.min(again.reference),
                analytic: t.analytic.min(again.analytic),
                metrics: t.metrics.min(again.metrics),
                twin: t.twin.min(again.twin),
                total: t.total.min(again.total),
                engine_us_per_step: t.engine_us_per_step.min(again.engine_us_per_step),
                agreement: None,
            };
        }
        let ticks = resolved.ticks.max(1);
        let per_tick = |seconds: f64| seconds / ticks as f64;
        let engine = t.engine.max(f64::MIN_POSITIVE);
        let rk4 = (0..repeat)
            .map(|_| rk4_seconds(&resolved))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        rows.push(BenchRow {
            system: resolved.system.id(),
            flavour: resolved.flavour.name,
            ticks,
            engine_us_per_step: 1e6 * per_tick(t.engine),
            same_class_ns_per_tick: 1e9 * per_tick(t.analytic),
            rk4_ns_per_step: 1e9 * per_tick(rk4),
            reference_over_engine: t.reference / engine,
            twin_over_engine: t.twin / engine,
            harness_fraction: (t.total - t.engine - t.analytic - t.reference - t.twin).max(0.0)
                / t.total,
            harness_with_twin_fraction: (t.total - t.engine - t.analytic - t.reference).max(0.0)
                / t.total,
            timings: t,
        });
        progress.done(&format!(
            "{} ({})",
            resolved.system.id(),
            resolved.flavour.name
        ));
    }
    Ok(BenchReport { repeat, rows })
}

/// Seconds the harness's RK4 takes over the scenario's ticks, with its input held.
fn rk4_seconds(s: &Resolved) -> Result<f64, ScenarioError> {
    let mut stepper = s.model.integrator(Method::Rk4, s.engine.dt, 1);
    let start_error =
        |e: analytic::StepError| ScenarioError::field("initial_state", "", e.to_string());
    stepper.reset(0.0, &s.initial_state).map_err(start_error)?;
    let mut u = vec![0.0; s.model.info().m()];
    let mut spent = 0.0;
    for k in 0..s.ticks {
        s.sample_input(k as f64 * s.engine.dt, &mut u);
        let start = Instant::now();
        let stepped = stepper.step(&u);
        spent += start.elapsed().as_secs_f64();
        // RK4 may leave the domain where the engine does not (a coarse dt): time what it did.
        if stepped.is_err() {
            break;
        }
    }
    Ok(spent)
}

impl BenchReport {
    /// The table, then the worst of each column in words.
    pub fn table(&self) -> String {
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| {
                vec![
                    r.system.to_string(),
                    r.flavour.to_string(),
                    r.ticks.to_string(),
                    format!("{:.3}", 1e3 * r.timings.total),
                    format!("{:.2}", r.engine_us_per_step),
                    format!("{:.0}", r.same_class_ns_per_tick),
                    format!("{:.0}", r.rk4_ns_per_step),
                    format!("{:.2}", r.reference_over_engine),
                    format!("{:.2}", r.twin_over_engine),
                    format!("{:.1}", 100.0 * r.harness_fraction),
                    format!("{:.1}", 100.0 * r.harness_with_twin_fraction),
                ]
            })
            .collect();
        let mut out = table(
            &[
                "system",
                "flavour",
                "ticks",
                "total ms",
                "engine µs/step",
                "sie ns/tick",
                "rk4 ns/step",
                "reference/engine",
                "twin/engine",
                "harness %",
                "harness+twin %",
            ],
            &rows,
        );
        let worst = |key: fn(&BenchRow) -> f64| {
            self.rows
                .iter()
                .max_by(|a, b| key(a).total_cmp(&key(b)))
                .map(|r| (format!("{} ({})", r.system, r.flavour), key(r)))
        };
        let reference_cost = |r: &BenchRow| r.reference_over_engine + r.twin_over_engine;
        let cheaper = self.rows.iter().filter(|r| r.reference_over_engine <= 1.0);
        let with_twin = self.rows.iter().filter(|r| reference_cost(r) <= 1.0);
        out.push_str(&format!(
            "\neach figure the smallest of {} runs, one at a time on one thread (wall clock)\n",
            self.repeat
        ));
        out.push_str(&format!(
            "reference ≤ engine in {} of {} runs ({} with the twin)\n",
            cheaper.count(),
            self.rows.len(),
            with_twin.count()
        ));
        if let Some((row, v)) = worst(|r| r.reference_over_engine) {
            out.push_str(&format!("worst reference/engine: {v:.2}, {row}\n"));
        }
        if let Some((row, v)) = worst(|r| r.harness_fraction) {
            out.push_str(&format!("worst harness share: {:.1} %, {row}\n", 100.0 * v));
        }
        if let Some((row, v)) = worst(|r| r.harness_with_twin_fraction) {
            out.push_str(&format!(
                "worst harness share, twin counted as harness: {:.1} %, {row}\n",
                100.0 * v
            ));
        }
        out
    }
}
