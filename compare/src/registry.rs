//! The one table of systems: each model with its second formulations and default scenario.
//! `xval list`, the report and the tests all iterate over it, so a system is added here once.

use analytic::ModelError;
use analytic::systems::{
    bus_network, car, car_trailer, cart_pole, cart_pole_high_gain, cart_pole_kinematic, dc_motor,
    fibonacci, integrator, mass_spring, omni_robot, omni_tank, pneumatic_cylinder, rlc, sailboat,
    second_order, segway, servo, tank, three_tanks,
};
use analytic::systems::{hamilton_pendulum, pendulum};
use rapier_scenes::scenes::pendulum as pendulum_scene;
use rapier_scenes::scenes::{
    car as car_scene, cart_pole as cart_pole_scene, dc_motor as dc_motor_scene,
    integrator as integrator_scene, mass_spring as mass_spring_scene, omni_robot as omni_scene,
    pneumatic_cylinder as cylinder_scene, sailboat as sailboat_scene,
    second_order as second_order_scene, segway as segway_scene, servo as servo_scene,
    tank as tank_scene,
};

use crate::study::Study;
use crate::system::System;
use crate::systems;
use crate::systems::beyond_rigid::{self, cosim, discrete, tanks};

/// Every system, in the chapter's order.
pub static SYSTEMS: &[System] = &[
    System {
        model: &integrator::SPEC,
        flavours: integrator_scene::INTEGRATOR_FLAVOURS,
        default_scenario: systems::linear::integrator,
        studies: &[],
    },
    System {
        model: &second_order::SPEC,
        flavours: second_order_scene::SECOND_ORDER_FLAVOURS,
        default_scenario: systems::linear::second_order,
        studies: systems::linear::SECOND_ORDER_STUDIES,
    },
    System {
        model: &mass_spring::SPEC,
        flavours: mass_spring_scene::MASS_SPRING_FLAVOURS,
        default_scenario: systems::linear::mass_spring,
        studies: systems::linear::MASS_SPRING_STUDIES,
    },
    System {
        model: &servo::POSITION_SPEC,
        flavours: servo_scene::POSITION_FLAVOURS,
        default_scenario: systems::servo::position,
        studies: systems::servo::POSITION_STUDIES,
    },
    System {
        model: &servo::VELOCITY_SPEC,
        flavours: servo_scene::VELOCITY_FLAVOURS,
        default_scenario: systems::servo::velocity,
        studies: systems::servo::VELOCITY_STUDIES,
    },
    System {
        model: &servo::ACCELERATION_SPEC,
        flavours: servo_scene::ACCELERATION_FLAVOURS,
        default_scenario: systems::servo::acceleration,
        studies: systems::servo::ACCELERATION_STUDIES,
    },
    System {
        model: &pendulum::SPEC,
        flavours: pendulum_scene::PENDULUM_FLAVOURS,
        default_scenario: systems::pendulum::pendulum,
        studies: &[],
    },
    System {
        model: &cart_pole::SPEC,
        flavours: cart_pole_scene::CART_POLE_FLAVOURS,
        default_scenario: systems::cart_pole::cart_pole,
        studies: systems::cart_pole::CART_POLE_STUDIES,
    },
    System {
        model: &cart_pole_kinematic::SPEC,
        flavours: cart_pole_scene::KINEMATIC_FLAVOURS,
        default_scenario: systems::cart_pole::kinematic,
        studies: systems::cart_pole::KINEMATIC_STUDIES,
    },
    System {
        model: &cart_pole_high_gain::SPEC,
        flavours: cart_pole_scene::HIGH_GAIN_FLAVOURS,
        default_scenario: systems::cart_pole::high_gain,
        studies: systems::cart_pole::HIGH_GAIN_STUDIES,
    },
    System {
        model: &segway::SPEC,
        flavours: segway_scene::SEGWAY_FLAVOURS,
        default_scenario: systems::segway::segway,
        studies: systems::segway::SEGWAY_STUDIES,
    },
    System {
        model: &hamilton_pendulum::SPEC,
        flavours: pendulum_scene::HAMILTON_FLAVOURS,
        default_scenario: systems::pendulum::hamilton_pendulum,
        studies: &[],
    },
    System {
        model: &omni_robot::SPEC,
        flavours: omni_scene::OMNI_ROBOT_FLAVOURS,
        default_scenario: systems::vehicles::omni_robot,
        studies: systems::vehicles::OMNI_ROBOT_STUDIES,
    },
    System {
        model: &omni_tank::SPEC,
        flavours: omni_scene::OMNI_TANK_FLAVOURS,
        default_scenario: systems::vehicles::omni_tank,
        studies: systems::vehicles::OMNI_TANK_STUDIES,
    },
    System {
        model: &tank::SPEC,
        flavours: tank_scene::TANK_FLAVOURS,
        default_scenario: systems::vehicles::tank,
        studies: systems::vehicles::TANK_STUDIES,
    },
    System {
        model: &car::SPEC,
        flavours: car_scene::CAR_FLAVOURS,
        default_scenario: systems::vehicles::car,
        studies: systems::vehicles::CAR_STUDIES,
    },
    System {
        model: &car_trailer::SPEC,
        flavours: car_scene::CAR_TRAILER_FLAVOURS,
        default_scenario: systems::vehicles::car_trailer,
        studies: systems::vehicles::CAR_TRAILER_STUDIES,
    },
    System {
        model: &sailboat::SPEC,
        flavours: sailboat_scene::SAILBOAT_FLAVOURS,
        default_scenario: systems::vehicles::sailboat,
        studies: systems::vehicles::SAILBOAT_STUDIES,
    },
    System {
        model: &dc_motor::SPEC,
        flavours: &dc_motor_scene::DC_MOTOR_FLAVOURS,
        default_scenario: beyond_rigid::dc_motor,
        studies: &[Study {
            name: "coupling",
            title: cosim::MOTOR_COUPLING,
            run: |_| {
                cosim::coupling::<dc_motor::DcMotor, 2, 2>(
                    "dc-motor",
                    cosim::MOTOR_COUPLING,
                    beyond_rigid::dc_motor,
                    &dc_motor_scene::DC_MOTOR_FLAVOURS,
                    &cosim::MOTOR_CONFIGS,
                )
            },
        }],
    },
    System {
        model: &dc_motor::FAN_SPEC,
        flavours: &dc_motor_scene::DC_MOTOR_FAN_FLAVOURS,
        default_scenario: beyond_rigid::dc_motor_fan,
        studies: &[Study {
            name: "coupling",
            title: cosim::MOTOR_COUPLING,
            run: |_| {
                cosim::coupling::<dc_motor::DcMotorFan, 2, 1>(
                    "dc-motor-fan",
                    cosim::MOTOR_COUPLING,
                    beyond_rigid::dc_motor_fan,
                    &dc_motor_scene::DC_MOTOR_FAN_FLAVOURS,
                    &cosim::MOTOR_CONFIGS,
                )
            },
        }],
    },
    System {
        model: &rlc::SPEC,
        flavours: beyond_rigid::RLC_FLAVOURS,
        default_scenario: beyond_rigid::rlc,
        studies: &[],
    },
    System {
        model: &three_tanks::SPEC,
        flavours: beyond_rigid::THREE_TANKS_FLAVOURS,
        default_scenario: beyond_rigid::three_tanks,
        studies: &[
            Study {
                name: "equilibria",
                title: tanks::EQUILIBRIA,
                run: tanks::equilibria,
            },
            Study {
                name: "order",
                title: tanks::ORDER,
                run: tanks::orders,
            },
        ],
    },
    System {
        model: &pneumatic_cylinder::SPEC,
        flavours: &cylinder_scene::PNEUMATIC_CYLINDER_FLAVOURS,
        default_scenario: beyond_rigid::pneumatic_cylinder,
        studies: &[
            Study {
                name: "coupling",
                title: cosim::CYLINDER_COUPLING,
                run: |_| {
                    cosim::coupling::<pneumatic_cylinder::PneumaticCylinder, 3, 1>(
                        "pneumatic-cylinder",
                        cosim::CYLINDER_COUPLING,
                        beyond_rigid::pneumatic_cylinder,
                        &cylinder_scene::PNEUMATIC_CYLINDER_FLAVOURS,
                        &cosim::CYLINDER_CONFIGS,
                    )
                },
            },
            Study {
                name: "invariants",
                title: cosim::INVARIANTS,
                run: cosim::pneumatic_invariants,
            },
        ],
    },
    System {
        model: &fibonacci::SPEC,
        flavours: beyond_rigid::FIBONACCI_FLAVOURS,
        default_scenario: beyond_rigid::fibonacci,
        studies: &[Study {
            name: "exactness",
            title: discrete::EXACTNESS,
            run: discrete::exactness,
        }],
    },
    System {
        model: &bus_network::SPEC,
        flavours: beyond_rigid::BUS_NETWORK_FLAVOURS,
        default_scenario: beyond_rigid::bus_network,
        studies: &[Study {
            name: "eigenvalue",
            title: discrete::EIGENVALUE,
            run: discrete::eigenvalue,
        }],
    },
];

/// The system with this id.
pub fn find(id: &str) -> Result<&'static System, ModelError> {
    SYSTEMS
        .iter()
        .find(|s| s.id() == id)
        .ok_or_else(|| ModelError::unknown_system(id, SYSTEMS.iter().map(System::id)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_model_is_a_system_and_every_default_resolves() {
        for spec in analytic::registry::MODELS {
            let system = find(spec.info.id).expect("every model has a system entry");
            assert!(!system.flavours.is_empty(), "{}: no flavour", system.id());
            let scenario = (system.default_scenario)();
            assert_eq!(scenario.system, system.id());
            scenario
                .resolve()
                .unwrap_or_else(|e| panic!("{}: default scenario refused: {e}", system.id()));
        }
        assert_eq!(SYSTEMS.len(), analytic::registry::MODELS.len());
    }
}
