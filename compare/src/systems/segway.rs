//! The segway (exercise 1.7).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::segway::rolling_under_torque;
use super::toolkit::HANGING;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::segway as scene;

/// The segway (exercise 1.7): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::segway::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "rolling-under-torque",
        title: "slip of the friction contact under a torque",
        run: rolling_under_torque,
    }],
    example: "segway.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::SEGWAY_CONTACT,
    scene::SEGWAY_COUPLED,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::segway::SEGWAY,
];

/// Released at rest with the body 0.5 rad from hanging, motor off, 10 s (the reasons of the
/// cart-pole's default: from 1 rad off upright, semi-implicit Euler at the substep is 25 rad/s
/// off in α̇ after 10 s, the whole amplitude).
///
/// Tolerances ≥ 3× what was measured (`xval run segway --flavour contact|coupled`): state
/// 2.51e-1 (contact, in α̇) and 9.54e-1 (coupled); energy drift 6.68e-3 and 1.16e-2 of mgℓ;
/// semi-implicit Euler at the substep: 7.18e-1.
pub fn default_scenario() -> Scenario {
    scenario(
        "segway",
        &[0.0, HANGING - 0.5, 0.0, 0.0],
        vec![Signal::Zero],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 2.9,
            energy: Some(0.035),
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
