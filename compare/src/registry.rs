//! The one table of systems, in the chapter's order: each entry is the `SYSTEM` value of its
//! file `compare/src/systems/<id>.rs` (model, flavours, default scenario, studies, example).
//! `xval list`, the report and the tests all iterate over it, so a system is added here once.

use analytic::{ModelError, ModelSpec};

pub use crate::system::System;
use crate::systems;

/// Every system, in the chapter's order.
pub static SYSTEMS: &[System] = &[
    systems::integrator::SYSTEM,
    systems::second_order::SYSTEM,
    systems::mass_spring::SYSTEM,
    systems::servo_position::SYSTEM,
    systems::servo_velocity::SYSTEM,
    systems::servo_acceleration::SYSTEM,
    systems::pendulum::SYSTEM,
    systems::cart_pole::SYSTEM,
    systems::cart_pole_kinematic::SYSTEM,
    systems::cart_pole_high_gain::SYSTEM,
    systems::segway::SYSTEM,
    systems::hamilton_pendulum::SYSTEM,
    systems::omni_robot::SYSTEM,
    systems::omni_tank::SYSTEM,
    systems::tank::SYSTEM,
    systems::car::SYSTEM,
    systems::car_trailer::SYSTEM,
    systems::sailboat::SYSTEM,
    systems::dc_motor::SYSTEM,
    systems::dc_motor_fan::SYSTEM,
    systems::rlc::SYSTEM,
    systems::three_tanks::SYSTEM,
    systems::pneumatic_cylinder::SYSTEM,
    systems::fibonacci::SYSTEM,
    systems::bus_network::SYSTEM,
];

/// The system with this id.
pub fn find(id: &str) -> Result<&'static System, ModelError> {
    SYSTEMS
        .iter()
        .find(|s| s.id() == id)
        .ok_or_else(|| ModelError::unknown_system(id, SYSTEMS.iter().map(System::id)))
}

/// The model of the system with this id.
pub fn model(id: &str) -> Result<&'static ModelSpec, ModelError> {
    Ok(find(id)?.model)
}

#[cfg(test)]
mod tests {
    use analytic::Params;

    use super::*;

    #[test]
    fn every_default_resolves_and_every_system_has_a_flavour() {
        for system in SYSTEMS {
            assert!(!system.flavours.is_empty(), "{}: no flavour", system.id());
            let scenario = (system.default_scenario)();
            assert_eq!(scenario.system, system.id());
            scenario
                .resolve()
                .unwrap_or_else(|e| panic!("{}: default scenario refused: {e}", system.id()));
        }
    }

    #[test]
    fn ids_are_unique_kebab_case_and_defaults_valid() {
        for (k, system) in SYSTEMS.iter().enumerate() {
            let spec = system.model;
            let info = spec.info;
            assert!(
                SYSTEMS[..k].iter().all(|s| s.id() != info.id),
                "duplicate id {}",
                info.id
            );
            assert!(
                info.id
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
                "{} is not kebab-case",
                info.id
            );
            assert!(!info.variants.is_empty(), "{} has no variant", info.id);
            for p in info.params {
                assert!(
                    p.domain.check(p.default).is_ok(),
                    "{}: default of {} outside its domain",
                    info.id,
                    p.name
                );
            }
            for &i in info.positions {
                assert!(i < info.n(), "{}: position index {i} out of range", info.id);
            }
            spec.build(&Params::defaults(info), 0)
                .unwrap_or_else(|e| panic!("{}: defaults refused: {e}", info.id));
        }
    }

    #[test]
    fn unknown_id_lists_the_known_ones() {
        let e = find("pendulm").err().unwrap().to_string();
        assert!(e.contains("pendulm") && e.contains("pendulum"), "{e}");
    }
}
