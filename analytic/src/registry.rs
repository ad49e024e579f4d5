//! Every model of the chapter, by id.

use crate::error::ModelError;
use crate::model::ModelSpec;
use crate::systems::{
    bus_network, car, car_trailer, cart_pole, cart_pole_high_gain, cart_pole_kinematic, dc_motor,
    fibonacci, integrator, mass_spring, omni_robot, omni_tank, pneumatic_cylinder, rlc, sailboat,
    second_order, segway, servo, tank, three_tanks,
};
use crate::systems::{hamilton_pendulum, pendulum};

/// All models, in the chapter's order.
pub static MODELS: &[&ModelSpec] = &[
    &integrator::SPEC,
    &second_order::SPEC,
    &mass_spring::SPEC,
    &servo::POSITION_SPEC,
    &servo::VELOCITY_SPEC,
    &servo::ACCELERATION_SPEC,
    &pendulum::SPEC,
    &cart_pole::SPEC,
    &cart_pole_kinematic::SPEC,
    &cart_pole_high_gain::SPEC,
    &segway::SPEC,
    &hamilton_pendulum::SPEC,
    &omni_robot::SPEC,
    &omni_tank::SPEC,
    &tank::SPEC,
    &car::SPEC,
    &car_trailer::SPEC,
    &sailboat::SPEC,
    &dc_motor::SPEC,
    &dc_motor::FAN_SPEC,
    &rlc::SPEC,
    &three_tanks::SPEC,
    &pneumatic_cylinder::SPEC,
    &fibonacci::SPEC,
    &bus_network::SPEC,
];

/// The model with this id.
pub fn find(id: &str) -> Result<&'static ModelSpec, ModelError> {
    MODELS
        .iter()
        .copied()
        .find(|s| s.info.id == id)
        .ok_or_else(|| ModelError::unknown_system(id, MODELS.iter().map(|s| s.info.id)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn ids_are_unique_kebab_case_and_defaults_valid() {
        for (k, spec) in MODELS.iter().enumerate() {
            let info = spec.info;
            assert!(
                MODELS[..k].iter().all(|s| s.info.id != info.id),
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
