//! The pendulum (exercise 1.4).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::pendulum as scene;

/// The pendulum (exercise 1.4): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::pendulum::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[],
    example: "pendulum.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::PENDULUM_IMPULSE,
    scene::PENDULUM_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::pendulum::PENDULUM,
];

/// Swinging from 0.5 rad for 20 s (ten periods) at Rapier's default settings
/// (dt = 1/60 s, 4 substeps), free.
///
/// Tolerances ≥ 3× what was measured (`xval run pendulum --flavour impulse|multibody`): state
/// error 7.2e-2 (impulse, in q̇) and 3.4e-3 (multibody); energy drift 9.0e-3 and 7.9e-4.
pub fn default_scenario() -> Scenario {
    scenario(
        "pendulum",
        &[0.5, 0.0],
        vec![Signal::Zero],
        20.0,
        EngineSettings::default(),
        PENDULUM_TOLERANCES,
    )
}

pub(crate) const PENDULUM_TOLERANCES: Tolerances = Tolerances {
    state: 0.25,
    energy: Some(0.03),
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
