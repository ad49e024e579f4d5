//! The mass-spring system (exercise 1.3).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::linear::{energy_by_realisation, linear_damping};
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::mass_spring as scene;

/// The mass-spring system (exercise 1.3): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::mass_spring::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[
        Study {
            name: "energy-by-realisation",
            title: "energy of the springs by realisation",
            run: |quick| {
                energy_by_realisation(
                    "mass-spring",
                    "alpha",
                    &["explicit-forces", "motor-spring"],
                    quick,
                )
            },
        },
        Study {
            name: "linear-damping",
            title: "linear_damping against −α·v",
            run: linear_damping,
        },
    ],
    example: "mass-spring.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::MASS_SPRING_EXPLICIT_FORCES,
    scene::MASS_SPRING_MOTOR_SPRING,
    scene::MASS_SPRING_LINEAR_DAMPING,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::mass_spring::MASS_SPRING,
];

/// Carriage 1 released from 0.5 m, carriage 2 from −0.5 m, a 1 N sine force at 0.5 Hz on
/// carriage 2, 20 s.
///
/// Tolerance ≥ 3× the largest error measured (`xval run mass-spring --flavour F`): 5.47e-1
/// (explicit-forces, in q̇₂), 2.51e-1 (motor-spring), 5.44e-1 (linear-damping); semi-implicit
/// Euler at the substep: 9.7e-3.
pub fn default_scenario() -> Scenario {
    scenario(
        "mass-spring",
        &[0.5, -0.5, 0.0, 0.0],
        vec![Signal::Sine {
            amplitude: 1.0,
            frequency: 0.5,
            phase: 0.0,
            offset: 0.0,
        }],
        20.0,
        EngineSettings::default(),
        Tolerances {
            state: 1.7,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
