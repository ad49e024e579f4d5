//! `xval bench`: the benchmark report users quote — per system and flavour, what a tick of the
//! engine costs, what the analytic side costs, what the converged reference costs beside the
//! engine, and what the harness adds on top.
//!
//! Measured by the command itself, on the binary being used: `cargo bench` results exist only
//! where someone ran the benches from the source tree, for whatever build that was, and
//! criterion's files are not an interface. Each scenario runs [`BenchSpec::repeat`] times, one
//! after the other on one thread (runs in parallel would compete for the cores they time). Every
//! part is the thread's CPU time ([`crate::cpu`]), which a preemption does not inflate, and a
//! row is the repetition with the smallest total, its parts as that run measured them: the
//! minimum of each part separately mixed runs, and a preemption that landed in every repeat of
//! the total but not in the parts' minima flipped the harness share between invocations
//! (car/rail 1.5 % ↔ 33 %, issue 17).
//!
//! The harness's cost is per tick against the engine's: `harness %` for runs of at least
//! [`SHARE_TICKS`] ticks; a shorter run (the 20- and 30-tick discrete systems) shows its harness
//! ns/tick instead, since there a tick's fixed costs (setup, the reports) are no share of
//! anything.
//!
//! Columns (from [`Timings`] of `xval run --json`):
//!
//! | column | what |
//! |---|---|
//! | total ms | the whole run's CPU time, setup included |
//! | engine µs/step | the second formulation's step (a Rapier step, a formulation's tick) |
//! | sie ns/tick | the same-class integrator of every run (semi-implicit Euler, `substeps` per tick) |
//! | rk4 ns/step | the harness's RK4 at the scenario's `dt`, one step per tick, timed alone |
//! | reference / engine | DOP853 landing on every tick, over the engine's time |
//! | twin / engine | the trust horizon's perturbation (the variational equation), over the engine's time |
//! | harness | `total − engine − sie − reference − twin` (metrics, input, bookkeeping, setup) per tick, over the engine's per tick, or ns/tick below [`SHARE_TICKS`] ticks |
//!
//! Two invocations under load (`yes > /dev/null` beside them on the shared 2-core machine, load
//! average 8–9 from other builds) agreed within ±20 % on 152 of 282 figures (the ratios best:
//! twin/engine 30 of 47, median 1.13×; absolute costs worst, engine µs/step median 1.33×): a
//! thread's CPU time leaves out the time it waits, not the slower caches and the shared core it
//! runs on. The measured table is in `docs/bench-under-load.md`.

use std::time::Duration;

use analytic::Method;
use serde::Serialize;

use crate::cpu::ThreadTime;
use crate::error::ScenarioError;
use crate::progress::Progress;
use crate::resolved::Resolved;
use crate::run::{RunOptions, Timings, add_agreement, run};
use crate::scenario::Scenario;
use crate::text::table;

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

/// The agreement verdict's cost the bench counts against, as a share of the engine's
/// (issue 17's target).
pub const AGREEMENT_TARGET: f64 = 0.25;

/// Runs of at least this many ticks report the harness as a share of the engine's cost.
pub const SHARE_TICKS: u64 = 1000;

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
    /// The agreement verdict's cost ([`crate::agreement::assess`]) over the run's engine time.
    pub agreement_over_engine: f64,
    /// `total − engine − same_class − reference − twin − agreement`, per tick, ns.
    pub harness_ns_per_tick: f64,
    /// The harness's per-tick cost over the engine's, for runs of at least [`SHARE_TICKS`]
    /// ticks (absent for shorter runs: see [`BenchRow::harness_ns_per_tick`]).
    pub harness_over_engine: Option<f64>,
    /// The repetition with the smallest total, every part as it measured it.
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
        // A run as `xval run` makes it, with its agreement verdict.
        let timed = || {
            run(&resolved, RunOptions::default()).map(|mut r| {
                add_agreement(&resolved, &mut r);
                r.timings
            })
        };
        let mut t = timed()?;
        for _ in 1..repeat {
            let again = timed()?;
            if again.total < t.total {
                t = again;
            }
        }
        let ticks = resolved.ticks.max(1);
        let per_tick = |seconds: f64| seconds / ticks as f64;
        let engine = t.engine.max(f64::MIN_POSITIVE);
        let agreement = t.agreement.unwrap_or(0.0);
        let harness = (t.total - t.engine - t.analytic - t.reference - t.twin - agreement).max(0.0);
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
            agreement_over_engine: agreement / engine,
            harness_ns_per_tick: 1e9 * per_tick(harness),
            harness_over_engine: (ticks >= SHARE_TICKS).then(|| harness / engine),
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

/// CPU seconds the harness's RK4 takes over the scenario's ticks, with its input held: the
/// inputs of a block of ticks are sampled first, then the block is stepped and timed once (a
/// read of the thread's clock costs about what a cheap model's step does).
fn rk4_seconds(s: &Resolved) -> Result<f64, ScenarioError> {
    const BLOCK: u64 = 64;
    let mut stepper = s.model.integrator(Method::Rk4, s.engine.dt, 1);
    let start_error =
        |e: analytic::StepError| ScenarioError::field("initial_state", "", e.to_string());
    stepper.reset(0.0, &s.initial_state).map_err(start_error)?;
    let m = s.model.info().m();
    let mut u = vec![0.0; BLOCK as usize * m];
    let mut spent = Duration::ZERO;
    let mut k0 = 0;
    while k0 < s.ticks {
        let len = (s.ticks - k0).min(BLOCK) as usize;
        for (j, uj) in u.chunks_mut(m.max(1)).take(len).enumerate() {
            s.sample_input((k0 + j as u64) as f64 * s.engine.dt, &mut uj[..m]);
        }
        let start = ThreadTime::now();
        // RK4 may leave the domain where the engine does not (a coarse dt): time what it did.
        let stepped = (0..len).try_for_each(|j| stepper.step(&u[j * m..(j + 1) * m]));
        spent += start.elapsed();
        if stepped.is_err() {
            break;
        }
        k0 += len as u64;
    }
    Ok(spent.as_secs_f64())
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
                    format!("{:.2}", r.agreement_over_engine),
                    match r.harness_over_engine {
                        Some(share) => format!("{:.1} %", 100.0 * share),
                        None => format!("{:.0} ns/tick", r.harness_ns_per_tick),
                    },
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
                "agreement/engine",
                "harness",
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
            "\neach row the run with the smallest total of {}, one at a time on one thread \
             (thread CPU time); harness as a share of the engine per tick for runs of ≥ {} \
             ticks, else ns/tick\n",
            self.repeat, SHARE_TICKS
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
        if let Some((row, v)) = worst(|r| r.harness_over_engine.unwrap_or(f64::NEG_INFINITY))
            .filter(|(_, v)| v.is_finite())
        {
            out.push_str(&format!(
                "worst harness share (runs of ≥ {SHARE_TICKS} ticks): {:.1} % of the engine, {row}\n",
                100.0 * v
            ));
        }
        if let Some((row, v)) = worst(|r| r.twin_over_engine) {
            out.push_str(&format!("worst twin/engine: {v:.3}, {row}\n"));
        }
        let cheap_agreement = self
            .rows
            .iter()
            .filter(|r| r.agreement_over_engine <= AGREEMENT_TARGET)
            .count();
        out.push_str(&format!(
            "agreement ≤ {:.0} % of the engine in {cheap_agreement} of {} runs\n",
            100.0 * AGREEMENT_TARGET,
            self.rows.len()
        ));
        if let Some((row, v)) = worst(|r| r.agreement_over_engine) {
            out.push_str(&format!("worst agreement/engine: {v:.2}, {row}\n"));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Structure and consistency only (no time is asserted: machines are noisy).
    #[test]
    fn rows_are_one_run_and_the_share_needs_enough_ticks() {
        let plan = crate::report::build::plan(Some(vec![
            Scenario::default_for("pendulum").unwrap(),
            Scenario::default_for("dc-motor").unwrap(),
        ]))
        .unwrap();
        let report = bench(&plan, BenchSpec { repeat: 3 }, &()).unwrap();
        // One row per flavour of each (Box2D's too, with the `box2d` feature).
        let flavours: usize = ["pendulum", "dc-motor"]
            .iter()
            .map(|id| crate::registry::find(id).unwrap().flavours.len())
            .sum();
        assert_eq!(report.rows.len(), flavours);
        for r in &report.rows {
            let t = r.timings;
            // The parts are those of one run: together they never exceed its total.
            let agreement = t.agreement.expect("every bench run decides its agreement");
            let parts = t.engine + t.reference + t.analytic + t.metrics + t.twin + agreement;
            assert!(
                parts <= t.total,
                "{} ({}): {parts} > {}",
                r.system,
                r.flavour,
                t.total
            );
            let harness = t.total - t.engine - t.analytic - t.reference - t.twin - agreement;
            assert!((r.agreement_over_engine - agreement / t.engine).abs() <= 1e-12);
            let ns = 1e9 * harness / r.ticks as f64;
            assert!((r.harness_ns_per_tick - ns).abs() <= 1e-9 * ns.abs().max(1.0));
            assert_eq!(r.harness_over_engine.is_some(), r.ticks >= SHARE_TICKS);
            if let Some(share) = r.harness_over_engine {
                assert!((share - harness / t.engine).abs() <= 1e-12 * share.max(1.0));
            }
        }
        let table = report.table();
        assert!(table.contains(" %"), "{table}");
        assert!(table.contains("ns/tick"), "{table}");
    }
}
