//! The cart-pole under a high-gain loop (exercise 1.6).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cart_pole::high_gain_sweep;
use super::toolkit::HANGING;
use super::toolkit::one_substep;
use super::toolkit::scenario;
use super::toolkit::shaking;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::cart_pole as scene;

/// The cart-pole under a high-gain loop (exercise 1.6): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::cart_pole_high_gain::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "gain-sweep",
        title: "looped dynamic model against the kinematic model",
        run: high_gain_sweep,
    }],
    example: "cart-pole-high-gain.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::HIGH_GAIN_IMPULSE,
    scene::HIGH_GAIN_MULTIBODY,
    scene::HIGH_GAIN_SAMPLED,
];

/// The kinematic scenario, with the acceleration imposed by the loop u = K(a − ẍ), at one
/// substep per step of 1/240 s: the rail motor closes the loop exactly once per step (see
/// [`one_substep`]).
///
/// Tolerance ≥ 3× the largest motor-loop error measured (`xval run cart-pole-high-gain
/// --flavour impulse|multibody`): 5.50e-1 (impulse, in θ̇; 1.96e-2 without stabilisation) and
/// 1.01e-2 (multibody); semi-implicit Euler: 1.02e-2. The `sampled` flavour fails (K > M + m).
pub fn default_scenario() -> Scenario {
    scenario(
        "cart-pole-high-gain",
        &[0.0, HANGING - 0.5, 0.0, 0.0],
        vec![shaking()],
        10.0,
        one_substep(),
        Tolerances {
            state: 1.7,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
