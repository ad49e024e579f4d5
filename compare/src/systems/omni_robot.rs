//! The omni robot (exercise 1.9).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{GRIP_TITLE, omni_robot_grip};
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

/// The omni robot (exercise 1.9): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::omni_robot::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "grip-order",
        title: GRIP_TITLE,
        run: omni_robot_grip,
    }],
    example: "omni-robot.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::OMNI_ROBOT_IMPULSE,
    scene::OMNI_ROBOT_RAIL,
];

/// From rest at the origin, the wheels at `ω = (5 + 10 sin(2π·0.1 t), −8, 3 ± 4)` rad/s
/// (square wave of period 5 s) for 20 s: the robot translates and turns at once, along loops.
pub fn default_scenario() -> Scenario {
    scenario(
        "omni-robot",
        &[0.0, 0.0, 0.0],
        vec![
            sine(10.0, 0.1, 5.0),
            Signal::Constant { value: -8.0 },
            Signal::Square {
                amplitude: 4.0,
                period: 5.0,
                duty: 0.5,
                offset: 3.0,
            },
        ],
        20.0,
        EngineSettings::default(),
        OMNI_ROBOT_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): impulse 2.61e-2,
/// rail 1.01e-1 (x, y, θ; the rail's three coupled pin-slots converge slowly in one PGS pass per
/// substep).
const OMNI_ROBOT_TOLERANCES: Tolerances = Tolerances {
    state: 0.35,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
