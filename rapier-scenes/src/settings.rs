//! Engine settings a comparison can vary, and the joint flavour of a scene (the types are
//! shared with the Box2D scenes, see [`analytic::engine`]), turned into Rapier's parameters.

use rapier2d_f64::prelude::IntegrationParameters;

pub use analytic::engine::{EngineSettings, Joints, MIN_DT};

/// The `IntegrationParameters` the settings stand for (the Box2D joint tuning has no Rapier
/// counterpart and is ignored).
pub fn integration_parameters(s: &EngineSettings) -> IntegrationParameters {
    IntegrationParameters {
        dt: s.dt,
        num_solver_iterations: s.substeps,
        num_internal_stabilization_iterations: s.stabilization_iterations,
        num_internal_pgs_iterations: s.pgs_iterations,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `EngineSettings::default()` promises Rapier's own defaults; analytic cannot ask Rapier,
    /// so this checks the numbers it wrote down.
    #[test]
    fn default_settings_are_rapiers_defaults() {
        let p = IntegrationParameters::default();
        let s = EngineSettings::default();
        assert_eq!(s.dt, p.dt);
        assert_eq!(s.substeps, p.num_solver_iterations);
        assert_eq!(
            s.stabilization_iterations,
            p.num_internal_stabilization_iterations
        );
        assert_eq!(s.pgs_iterations, p.num_internal_pgs_iterations);
    }
}
