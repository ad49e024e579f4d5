//! The position servo (exercise 1.5).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::servo::POSITION_SWEEP;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::servo as scene;

/// The position servo (exercise 1.5): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::servo::POSITION_SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "gain-sweep",
        title: "position servo: error against the gain",
        run: |quick| POSITION_SWEEP.run(quick),
    }],
    example: "servo-position.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::POSITION_MOTOR,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::held_force::SERVO_POSITION,
];

/// Tracking a 1 rad, 0.5 Hz sine from on its path (x = 0, ẋ = π rad/s), 10 s.
///
/// Tolerance ≥ 3× the error measured (`xval run servo-position`): 5.94e-2 rad/s (in ẋ);
/// semi-implicit Euler at the substep: 3.92e-2.
pub fn default_scenario() -> Scenario {
    scenario(
        "servo-position",
        &[0.0, std::f64::consts::PI],
        vec![Signal::Sine {
            amplitude: 1.0,
            frequency: 0.5,
            phase: 0.0,
            offset: 0.0,
        }],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 0.18,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
