//! The second-order system (exercise 1.2).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::linear::energy_by_realisation;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::second_order as scene;

/// The second-order system (exercise 1.2): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::second_order::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "energy-by-realisation",
        title: "energy of the spring by realisation",
        run: |quick| {
            energy_by_realisation(
                "second-order",
                "a1",
                &["explicit-forces", "motor-spring", "multibody-spring"],
                quick,
            )
        },
    }],
    example: "second-order.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::SECOND_ORDER_EXPLICIT_FORCES,
    scene::SECOND_ORDER_MOTOR_SPRING,
    scene::SECOND_ORDER_MULTIBODY_SPRING,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::held_force::SECOND_ORDER,
];

/// From 1 m at rest, driven by a unit sine at 0.25 Hz (below the 0.32 Hz resonance), 20 s.
///
/// Tolerance ≥ 3× the largest error measured (`xval run second-order --flavour F`): 1.86e-1
/// (explicit-forces, in ẏ), 1.15e-1 (motor-spring and multibody-spring, identical); semi-implicit
/// Euler at the substep: 1.48e-2.
pub fn default_scenario() -> Scenario {
    scenario(
        "second-order",
        &[1.0, 0.0],
        vec![Signal::Sine {
            amplitude: 1.0,
            frequency: 0.25,
            phase: 0.0,
            offset: 0.0,
        }],
        20.0,
        EngineSettings::default(),
        Tolerances {
            state: 0.6,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
