//! The Hamiltonian pendulum (exercise 1.8).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::pendulum::PENDULUM_TOLERANCES;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::pendulum as scene;

/// The Hamiltonian pendulum (exercise 1.8): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::hamilton_pendulum::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[],
    example: "hamilton-pendulum.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::HAMILTON_IMPULSE,
    scene::HAMILTON_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::pendulum::HAMILTON,
];

/// The pendulum's default through `p = mℓ²q̇` (with m = ℓ = 1, p = q̇: same numbers).
pub fn default_scenario() -> Scenario {
    scenario(
        "hamilton-pendulum",
        &[0.5, 0.0],
        vec![],
        20.0,
        EngineSettings::default(),
        PENDULUM_TOLERANCES,
    )
}
