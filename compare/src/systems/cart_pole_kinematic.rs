//! The kinematic cart-pole (exercise 1.6).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cart_pole::stabilisation;
use super::toolkit::HANGING;
use super::toolkit::scenario;
use super::toolkit::shaking;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::cart_pole as scene;

/// The kinematic cart-pole (exercise 1.6): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::cart_pole_kinematic::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "stabilisation",
        title: "impulse joints with and without the stabilisation pass",
        run: stabilisation,
    }],
    example: "cart-pole-kinematic.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::KINEMATIC_CARRIAGE,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::cart_pole::KINEMATIC,
];

/// Released 0.5 rad from hanging while the carriage shakes at 2 m/s², 0.5 Hz, 10 s.
///
/// Tolerance ≥ 3× the error measured (`xval run cart-pole-kinematic`): 6.35e-1 rad/s (in θ̇)
/// at Rapier's defaults — 18.6× its error without the stabilisation pass (the `stabilisation`
/// study); semi-implicit Euler at the substep: 1.02e-2.
pub fn default_scenario() -> Scenario {
    scenario(
        "cart-pole-kinematic",
        &[0.0, HANGING - 0.5, 0.0, 0.0],
        vec![shaking()],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 1.9,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
