//! The integrator (exercise 1.1).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::integrator as scene;

/// The integrator (exercise 1.1): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::integrator::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[],
    example: "integrator.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::INTEGRATOR_KINEMATIC,
    scene::INTEGRATOR_VELOCITY_MOTOR,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::integrator::INTEGRATOR,
];

/// A 1 m/s, 0.5 Hz sine velocity for 10 s at Rapier's default settings.
///
/// Tolerance 3× the largest error measured (`xval run integrator --flavour kinematic|velocity-motor`):
/// 2.7e-15 m (kinematic: exact) and 1.0e-3 m (the velocity motor's 1 ms lag behind u).
pub fn default_scenario() -> Scenario {
    scenario(
        "integrator",
        &[0.0],
        vec![Signal::Sine {
            amplitude: 1.0,
            frequency: 0.5,
            phase: 0.0,
            offset: 0.0,
        }],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 3e-3,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
