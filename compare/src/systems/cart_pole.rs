//! The cart-pole (exercise 1.6).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cart_pole::invariants;
use super::toolkit::HANGING;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::cart_pole as scene;

/// The cart-pole (exercise 1.6): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::cart_pole::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "invariants",
        title: "energy and momentum by integrator and engine",
        run: invariants,
    }],
    example: "cart-pole.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::CART_POLE_IMPULSE,
    scene::CART_POLE_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::cart_pole::CART_POLE,
];

/// Released at rest 0.5 rad from hanging, free, 10 s (about five swings).
///
/// Why not the inverted pendulum: the upright is unstable (errors grow as `e^(t·√((M + m)g/(Mℓ)))`,
/// from round-off alone), and a large swing from near it passes fast through the bottom and
/// slowly through its turning points, where the period depends sharply on the energy — a
/// first-order integrator's energy error then becomes a phase error as large as the swing
/// (measured from 1 rad off upright: semi-implicit Euler at the substep 0.44 rad/s after 10 s).
/// The hanging swing's errors grow steadily, so they measure the engines.
///
/// Tolerances ≥ 3× what was measured (`xval run cart-pole --flavour impulse|multibody`): state
/// 4.55e-2 (impulse, in θ̇) and 5.62e-3 (multibody); energy drift 5.62e-3 and 1.48e-3 of mgℓ.
pub fn default_scenario() -> Scenario {
    scenario(
        "cart-pole",
        &[0.0, HANGING - 0.5, 0.0, 0.0],
        vec![Signal::Zero],
        10.0,
        EngineSettings::default(),
        Tolerances {
            state: 0.14,
            energy: Some(0.017),
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
