//! The car with a trailer (exercise 1.12).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{GRIP_TITLE, car_trailer_grip};
use super::toolkit::car_inputs;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::car as scene;

/// The car with a trailer (exercise 1.12): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::car_trailer::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "grip-order",
        title: GRIP_TITLE,
        run: car_trailer_grip,
    }],
    example: "car-trailer.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::CAR_TRAILER_IMPULSE,
    scene::CAR_TRAILER_RAIL,
];

/// The car's slalom (same inputs) with the trailer in line behind it.
pub fn default_scenario() -> Scenario {
    scenario(
        "car-trailer",
        &[0.0, 0.0, 0.0, 0.0, 5.0, 0.0],
        car_inputs(),
        20.0,
        EngineSettings::default(),
        CAR_TRAILER_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): impulse 1.140e-1
/// (2.176e-1 before the car's steps started at the book's twist; the trailer's axle still
/// starts at its constraint of the start pose: `θ_r`'s error 1.19e-2, 16× the car's `θ`'s;
/// starting it along its chord too, measured, brings `θ_r` to 4.7e-3 but the max error to
/// 1.16e-1: what remains is the car's own `x`, `y`, `θ` — 4.2e-3 in `θ` against 9.2e-4 without
/// the trailer — the hitch's pull within the free step), rail 1.731e-1.
const CAR_TRAILER_TOLERANCES: Tolerances = Tolerances {
    state: 0.7,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
