//! Runs both formulations of a system from one state, streams divergence and invariant
//! metrics, judges them against tolerances and writes reports.
//!
//! ```
//! use compare::{Scenario, run::{run, RunOptions, Verdict}};
//!
//! let mut scenario = Scenario::default_for("pendulum")?;
//! scenario.horizon = 1.0;
//! let report = run(&scenario.resolve()?, RunOptions::default())?;
//! assert_eq!(report.verdict, Verdict::Pass);
//! assert!(report.metrics.engine.error.max < 1e-2);
//! # Ok::<(), compare::ScenarioError>(())
//! ```
//!
//! Beyond one run: [`sweep`] (convergence orders and floors), [`local`] (one-step error over
//! sampled states), [`trust`] (Lyapunov exponents and trust horizons, in every run), [`front`]
//! (speed–accuracy fronts and `tune`), [`shard`] (sweeps and fronts cut into units run on many
//! machines and merged), [`audit`] (run-level engine traps), [`baseline`] (committed regression
//! baselines), [`report`] (all of it over every system) and [`bench`](mod@bench) (what each side of a run
//! costs).

pub mod accuracy;
pub mod agreement;
pub mod audit;
pub mod baseline;
pub mod bench;
pub mod cpu;
pub mod error;
pub mod eval;
pub mod files;
pub mod front;
pub mod html;
pub mod listing;
pub mod local;
pub mod metrics;
pub mod plot;
pub mod registry;
pub mod report;
pub mod run;
pub mod scenario;
pub mod scenario_file;
pub mod shard;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod system;
pub mod systems;
pub mod trust;

pub use error::ScenarioError;
pub use registry::{SYSTEMS, System};
pub use run::{RunOptions, RunReport, Verdict, run};
pub use scenario::{Resolved, Scenario, Tolerances};
