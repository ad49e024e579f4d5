//! The tank (exercise 1.10).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{GRIP_TITLE, SERVO_TITLE, tank_grip, tank_servo_gain};
use super::toolkit::scenario;
use super::toolkit::sine;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::tank as scene;

/// The tank (exercise 1.10): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::tank::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[
        Study {
            name: "grip-order",
            title: GRIP_TITLE,
            run: tank_grip,
        },
        Study {
            name: "servo-gain",
            title: SERVO_TITLE,
            run: tank_servo_gain,
        },
    ],
    example: "tank.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::TANK_IMPULSE,
    scene::TANK_RAIL,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::tank::TANK,
];

/// Both crawlers at 1 m/s, then driven in opposition, `u1 = −u2 = 1.5 sin(2π·0.1 t)` rad/s²
/// (crawler accelerations ±0.15 m/s²) for 20 s: the tank turns right ever more sharply and
/// back, its turn rate swinging between 0 and −1.9 rad/s, twice (loops).
pub fn default_scenario() -> Scenario {
    scenario(
        "tank",
        &[0.0, 0.0, 0.0, 1.0, 1.0],
        vec![sine(1.5, 0.1, 0.0), sine(-1.5, 0.1, 0.0)],
        20.0,
        EngineSettings::default(),
        TANK_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): impulse 5.43e-1,
/// rail 5.43e-1 (the same to 1e-15: one contact at the centre of mass, no lateral force).
const TANK_TOLERANCES: Tolerances = Tolerances {
    state: 1.7,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
