//! The car (exercise 1.11).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::vehicles::{GRIP_TITLE, car_grip};
use super::toolkit::car_inputs;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::car as scene;

/// The car (exercise 1.11): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::car::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "grip-order",
        title: GRIP_TITLE,
        run: car_grip,
    }],
    example: "car.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::CAR_IMPULSE,
    scene::CAR_RAIL,
];

/// At 5 m/s with the wheels straight, steering `δ̇ = 0.3 cos(2π·0.1 t)` rad/s and accelerating
/// `u1 = 0.5 sin(2π·0.2 t)` m/s² for 20 s: a slalom of two turns each way.
pub fn default_scenario() -> Scenario {
    scenario(
        "car",
        &[0.0, 0.0, 0.0, 5.0, 0.0],
        car_inputs(),
        20.0,
        EngineSettings::default(),
        CAR_TOLERANCES,
    )
}

/// ≥ 3× the measured max state error (`xval run <id> --flavour impulse|rail`): rail 1.731e-1,
/// impulse 7.107e-3. (6.25e-2 and 1.30e-1 before the impulses were re-applied after each step
/// and the steering rate set at each step's start; then 1.728e-1 and 1.731e-1, one shared
/// first-order error — the yaw rate of the start of the step, the rear axle along its tangent
/// rather than its chord, the free chassis' straight centre-of-mass path — which the impulse
/// flavour no longer makes: each step starts at the twist the book gives over it.)
const CAR_TOLERANCES: Tolerances = Tolerances {
    state: 0.55,
    energy: None,
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};
