//! The chapter's systems, one file each, named after the system.

pub mod bus_network;
pub mod car;
pub mod car_trailer;
pub mod cart_pole;
pub mod cart_pole_high_gain;
pub mod cart_pole_kinematic;
pub mod damped_pendulum;
pub mod dc_motor;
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
pub mod servo;
pub mod tank;
pub mod three_tanks;
