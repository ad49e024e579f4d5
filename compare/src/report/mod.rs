//! The report over every system: each default scenario in each flavour, as a table,
//! `index.html` (plots; see [`html`]), `report.json` (deterministic: no wall-clock
//! figures, no trajectories; fields documented in `docs/report-json.md`), `timings.json`,
//! `summary.md` and, on request, one CSV of trajectories per run.

pub mod build;
pub mod html;
pub mod markdown;
pub mod model;
pub mod tables;
pub mod write;

pub use build::{build, plan};
pub use markdown::summary_markdown;
pub use model::{
    Budget, BuildTimings, CHECK_SAMPLES, CHECK_SEED, PieceTiming, REPORT_SAMPLES, Report,
    ReportOptions, SCHEMA_VERSION, SectionBudget,
};
pub use tables::{agreement_cell, human_table, worst_component};
pub use write::{json, strip_timings, trajectory_csv, write};
