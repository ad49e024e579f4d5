//! The DC motor (exercise 1.14, part 1).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cosim;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use analytic::systems::dc_motor::DcMotor;
use rapier_scenes::EngineSettings;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::dc_motor as scene;

/// The DC motor (exercise 1.14, part 1): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::dc_motor::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "coupling",
        title: cosim::MOTOR_COUPLING,
        run: |_| {
            cosim::coupling::<DcMotor, 2, 2>(
                "dc-motor",
                cosim::MOTOR_COUPLING,
                default_scenario,
                FLAVOURS,
                &cosim::MOTOR_CONFIGS,
            )
        },
    }],
    example: "dc-motor.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::DC_MOTOR_IMPULSE,
    scene::DC_MOTOR_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::dc_motor::DC_MOTOR,
];

/// DC motor (1.14 part 1): from rest, 100 V applied; a 20 N·m load from t = 0.5 s; 1 s at
/// Rapier's defaults (1/60 s, 4 substeps).
///
/// Measured (`xval run dc-motor --flavour impulse|multibody --json`): state error 17.0 for
/// both flavours, in ω (rad/s) at t = 0.033 s: the current rises in L/R = 10 ms, within the
/// first engine step, while the torque is held from the step's start (the `coupling` study);
/// the same-class integrator's is 17.1 (in i). Tolerance 52.
pub fn default_scenario() -> Scenario {
    scenario(
        "dc-motor",
        &[0.0, 0.0],
        vec![
            Signal::Constant { value: 100.0 },
            Signal::Step {
                at: 0.5,
                before: 0.0,
                after: 20.0,
            },
        ],
        1.0,
        EngineSettings::default(),
        Tolerances {
            state: 52.0,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
