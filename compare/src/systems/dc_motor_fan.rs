//! The DC motor driving a fan (exercise 1.14, part 2).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cosim;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use analytic::systems::dc_motor::DcMotorFan;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::dc_motor as scene;

/// The DC motor driving a fan (exercise 1.14, part 2): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::dc_motor::FAN_SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "coupling",
        title: cosim::MOTOR_COUPLING,
        run: |_| {
            cosim::coupling::<DcMotorFan, 2, 1>(
                "dc-motor-fan",
                cosim::MOTOR_COUPLING,
                default_scenario,
                FLAVOURS,
                &cosim::MOTOR_CONFIGS,
            )
        },
    }],
    example: "dc-motor-fan.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::DC_MOTOR_FAN_IMPULSE,
    scene::DC_MOTOR_FAN_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::dc_motor::DC_MOTOR_FAN,
];

/// DC motor driving a fan (1.14 part 2): from rest, 100 V; 1 s at Rapier's defaults.
///
/// Measured (`xval run dc-motor-fan --flavour impulse|multibody --json`): state error 16.7
/// (ω, rad/s, at t = 0.017 s, the current's rise as for `dc-motor`); tolerance 51.
pub fn default_scenario() -> Scenario {
    scenario(
        "dc-motor-fan",
        &[0.0, 0.0],
        vec![Signal::Constant { value: 100.0 }],
        1.0,
        EngineSettings::default(),
        Tolerances {
            state: 51.0,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
