//! The velocity servo (exercise 1.5).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::servo::VELOCITY_SWEEP;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::servo as scene;

/// The velocity servo (exercise 1.5): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::servo::VELOCITY_SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "gain-sweep",
        title: "velocity servo: error against the gain",
        run: |quick| VELOCITY_SWEEP.run(quick),
    }],
    example: "servo-velocity.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::VELOCITY_MOTOR,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::held_force::SERVO_VELOCITY,
];

/// Holding 5 rad/s from 5 rad/s, with a 2 rad/s, 0.5 Hz ripple on the setpoint, 10 s.
///
/// Tolerance ≥ 3× the error measured (`xval run servo-velocity`): 2.78e-2 rad/s; semi-implicit
/// Euler at the substep: 3.35e-2.
pub fn default_scenario() -> Scenario {
    scenario(
        "servo-velocity",
        &[0.0, 5.0],
        vec![Signal::Sine {
            amplitude: 2.0,
            frequency: 0.5,
            phase: 0.0,
            offset: 5.0,
        }],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 0.09,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
