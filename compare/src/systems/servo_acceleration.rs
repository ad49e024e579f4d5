//! The acceleration servo (exercise 1.5).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::servo::ACCELERATION_SWEEP;
use super::toolkit::one_substep;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::servo as scene;

/// The acceleration servo (exercise 1.5): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::servo::ACCELERATION_SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "gain-sweep",
        title: "acceleration servo: error against the gain",
        run: |quick| ACCELERATION_SWEEP.run(quick),
    }],
    example: "servo-acceleration.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::ACCELERATION_MOTOR,
    scene::ACCELERATION_SAMPLED,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::held_force::SERVO_ACCELERATION,
];

/// From rest, a 10 rad/s², 0.5 Hz sine acceleration setpoint, 10 s, at one substep per step
/// of 1/240 s (Rapier's default substep): see [`one_substep`].
///
/// Tolerance 3× the motor's error measured (`xval run servo-acceleration --flavour motor`):
/// 6.59e-3 rad/s; semi-implicit Euler: 1.11e-2. The `sampled` flavour diverges (k = 10·J > J).
pub fn default_scenario() -> Scenario {
    scenario(
        "servo-acceleration",
        &[0.0, 0.0],
        vec![Signal::Sine {
            amplitude: 10.0,
            frequency: 0.5,
            phase: 0.0,
            offset: 0.0,
        }],
        10.0,
        one_substep(),
        Tolerances {
            state: 0.02,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
