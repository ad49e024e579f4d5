//! The systems, one file each (`<id>.rs` with the id's dashes as underscores), each holding its
//! [`System`](crate::System) value: model, flavours of every engine, default scenario with
//! tolerances, studies and example file. `studies/` holds the study functions several systems
//! share, `toolkit` the helpers their default scenarios and studies share.
//!
//! A system is added by one line of the `systems!` list below (its module, and its place in
//! the registry's order).
//!
//! Tolerances are the measured errors × a margin ≥ 3, measured with `xval run <id> --flavour
//! <f> --json` at the default scenario (numbers beside each).

pub mod studies;
pub mod toolkit;

/// Declares each system's module and lists their `SYSTEM` values in the given order.
macro_rules! systems {
    ($($id:ident),* $(,)?) => {
        $(pub mod $id;)*

        /// Every system, in the chapter's order (`crate::registry::SYSTEMS`).
        pub(crate) const ALL: &[crate::system::System] = &[$($id::SYSTEM),*];
    };
}

systems![
    integrator,
    second_order,
    mass_spring,
    servo_position,
    servo_velocity,
    servo_acceleration,
    pendulum,
    cart_pole,
    cart_pole_kinematic,
    cart_pole_high_gain,
    segway,
    hamilton_pendulum,
    omni_robot,
    omni_tank,
    tank,
    car,
    car_trailer,
    sailboat,
    dc_motor,
    dc_motor_fan,
    rlc,
    three_tanks,
    pneumatic_cylinder,
    fibonacci,
    bus_network,
    damped_pendulum,
];
