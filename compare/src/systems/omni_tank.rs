//! The omni robot under the tank loop (exercise 1.9).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{LOOP_TITLE, omni_tank_printed_loop};
use super::toolkit::scenario;
use super::toolkit::sine;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::omni_robot as scene;

/// The omni robot under the tank loop (exercise 1.9): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::omni_tank::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "printed-loop",
        title: LOOP_TITLE,
        run: omni_tank_printed_loop,
    }],
    example: "omni-tank.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::OMNI_TANK_IMPULSE,
    scene::OMNI_TANK_RAIL,
];

/// Moving at 0.5 m/s, turning at `u1 = 0.8 sin(2π·0.1 t)` rad/s (left by up to 2.5 rad and
/// back, twice) while accelerating and braking at `u2 = ±0.1` m/s² (square wave of period 8 s)
/// for 20 s.
pub fn default_scenario() -> Scenario {
    scenario(
        "omni-tank",
        &[0.0, 0.0, 0.0, 0.5],
        vec![
            sine(0.8, 0.1, 0.0),
            Signal::Square {
                amplitude: 0.1,
                period: 8.0,
                duty: 0.5,
                offset: 0.0,
            },
        ],
        20.0,
        EngineSettings::default(),
        OMNI_TANK_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): impulse 2.18e-2,
/// rail 2.38e-1.
const OMNI_TANK_TOLERANCES: Tolerances = Tolerances {
    state: 0.75,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
