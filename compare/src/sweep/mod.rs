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

pub mod fit;
pub mod passes;
pub mod plan;
pub mod results;
pub mod spec;
pub mod table;

pub use fit::{
    EQUAL_H_SPREAD, FLAT, FLOOR_MARGIN, MIN_POINTS, SATURATION, SLOPE_AGREEMENT, converge,
};
pub use plan::{SweepHeader, SweepOutput, SweepPlan, UnitTimings, sweep};
pub use results::{Convergence, FloorCause, SideKind, SweepPoint, SweepReport, SweepTimings};
pub use spec::{MODEST_HORIZON, MODEST_LADDER, SweepSpec, applicable_methods, modest_base};
pub use table::trust_line;
