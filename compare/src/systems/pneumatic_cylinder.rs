//! The pneumatic cylinder (exercise 1.17).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::cosim;
use super::toolkit::scenario;
use super::toolkit::stepping;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use analytic::systems::pneumatic_cylinder::PneumaticCylinder;
use rapier_scenes::Flavour;
use rapier_scenes::scenes::pneumatic_cylinder as scene;

/// The pneumatic cylinder (exercise 1.17): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::pneumatic_cylinder::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[
        Study {
            name: "coupling",
            title: cosim::CYLINDER_COUPLING,
            run: |_| {
                cosim::coupling::<PneumaticCylinder, 3, 1>(
                    "pneumatic-cylinder",
                    cosim::CYLINDER_COUPLING,
                    default_scenario,
                    FLAVOURS,
                    &cosim::CYLINDER_CONFIGS,
                )
            },
        },
        Study {
            name: "invariants",
            title: cosim::INVARIANTS,
            run: |quick| cosim::pneumatic_invariants(FLAVOURS, quick),
        },
    ],
    example: "pneumatic-cylinder.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::PNEUMATIC_CYLINDER_IMPULSE,
    scene::PNEUMATIC_CYLINDER_MULTIBODY,
    // Box2D
    #[cfg(feature = "box2d")]
    box2d_scenes::scenes::pneumatic_cylinder::PNEUMATIC_CYLINDER,
];

/// Pneumatic cylinder (1.17): from z = 0.1 m at rest, p = 1 bar, no flow: the piston
/// oscillates on the gas spring; 5 s at dt = 1/240 s, **1 substep** (with Rapier's 4 the held
/// spring and gas forces pump energy in until the piston leaves the domain at 60 Hz; see the
/// `coupling` study).
///
/// Measured (`xval run pneumatic-cylinder --flavour impulse|multibody --json`): state error
/// 1.07e3 (in p, Pa: 1 % of the pressure; z's 1.8e-3 m), energy drift 3.2e-2 J, for both
/// flavours; tolerances 3.5e3 Pa, 0.1 J. The same-class integrator (semi-implicit Euler,
/// coupled) loses p·z and gains 15 J: its p error is 2.9e5 Pa.
pub fn default_scenario() -> Scenario {
    scenario(
        "pneumatic-cylinder",
        &[0.1, 0.0, 1e5],
        vec![Signal::Zero],
        5.0,
        stepping(1.0 / 240.0, 1),
        Tolerances {
            state: 3.5e3,
            energy: Some(0.1),
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
