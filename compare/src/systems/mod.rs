//! The systems, one file each (`<id>.rs` with the id's dashes as underscores), each holding its
//! [`System`](crate::System) value: model, flavours of every engine, default scenario with
//! tolerances, studies and example file. `studies/` holds the study functions several systems
//! share, `toolkit` the helpers their default scenarios and studies share.
//!
//! Tolerances are the measured errors × a margin ≥ 3, measured with `xval run <id> --flavour
//! <f> --json` at the default scenario (numbers beside each).

pub mod bus_network;
pub mod car;
pub mod car_trailer;
pub mod cart_pole;
pub mod cart_pole_high_gain;
pub mod cart_pole_kinematic;
pub mod dc_motor;
pub mod dc_motor_fan;
pub mod fibonacci;
pub mod hamilton_pendulum;
pub mod integrator;
pub mod mass_spring;
pub mod omni_robot;
pub mod omni_tank;
pub mod pendulum;
pub mod pneumatic_cylinder;
pub mod rlc;
pub mod sailboat;
pub mod second_order;
pub mod segway;
pub mod servo_acceleration;
pub mod servo_position;
pub mod servo_velocity;
pub mod studies;
pub mod tank;
pub mod three_tanks;
pub mod toolkit;
