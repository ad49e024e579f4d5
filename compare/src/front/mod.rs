//! Speed–accuracy fronts over engine settings (dt × substeps × stabilisation iterations ×
//! velocity iterations × flavour), and `tune`: the cheapest setting that meets a tolerance.
//!
//! Every setting is a full [`run`](crate::run::run) of the scenario — the same code path,
//! tolerances and trust horizon as `xval run` — so a setting `tune` returns passes `xval run` with those flags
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

pub mod command;
pub mod cost;
pub mod grid;
pub mod plan;
pub mod points;
pub mod table;
pub mod tune;

pub use grid::{Grid, LADDER, MODEST_LADDER};
pub use plan::{FrontHeader, FrontPlan, FrontSetting, front};
pub use points::{FrontOutcome, FrontPoint, FrontReport, FrontTimings, OutcomeTimings};
pub use tune::{Chosen, TuneReport, TuneTimings, tune};
