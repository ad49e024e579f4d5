//! The cost model of an engine setting: solver passes over the bodies per simulated second
//! (see the module doc of `front`). The scenario limits ([`crate::scenario::MAX_PASSES`]) and
//! the fronts count work with it.

use rapier_scenes::EngineSettings;

/// Solver passes over the bodies per simulated second (see the module doc of `front`).
pub fn work(s: &EngineSettings) -> f64 {
    s.substeps as f64 * (s.pgs_iterations + 1 + s.stabilization_iterations) as f64 / s.dt
}
