//! The sailboat (exercise 1.13).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{GRIP_TITLE, MOTOR_TITLE, sailboat_grip, sailboat_motor_gain};
use super::toolkit::scenario;
use super::toolkit::sine;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::sailboat as scene;

/// The sailboat (exercise 1.13): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::sailboat::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[
        Study {
            name: "grip-order",
            title: GRIP_TITLE,
            run: sailboat_grip,
        },
        Study {
            name: "motor-gain",
            title: MOTOR_TITLE,
            run: sailboat_motor_gain,
        },
    ],
    example: "sailboat.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::SAILBOAT_IMPULSE,
    scene::SAILBOAT_RAIL,
];

/// Heading east at 1 m/s across the wind (which blows towards −y), sail out at δv = 0.7 rad,
/// rudder put over by `δ̇g = 0.1 sin(2π·0.05 t)` rad/s (`δg = 0.64·sin²(π·0.05 t)`, up to
/// 0.64 rad and back, three times) and the sail eased by `δ̇v = 0.05 sin(2π·0.025 t)` rad/s
/// (δv from 0.7 to 1.34 rad and back), for 60 s, at the author's parameters.
///
/// (Not the symmetric `cos` rates of the cars: with `δ̇g = 0.1 cos(2π·0.05 t)` the boat's
/// trajectory is so sensitive that the engines' 1.3e-2 rad errors in the sail and rudder
/// angles grow to 11.6 m at dt = 1/60 s, 5.2 m at 1/120, 2.3 m at 1/240, while semi-implicit
/// Euler stays within 9e-2 m: measured with `xval run sailboat --flavour rail --dt …`
/// and that input.)
pub fn default_scenario() -> Scenario {
    scenario(
        "sailboat",
        &[0.0, 0.0, 0.0, 0.7, 0.0, 1.0, 0.0],
        vec![sine(0.05, 0.025, 0.0), sine(0.1, 0.05, 0.0)],
        60.0,
        EngineSettings::default(),
        SAILBOAT_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): impulse 1.68e-1,
/// rail 9.85e-2.
const SAILBOAT_TOLERANCES: Tolerances = Tolerances {
    state: 0.55,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
