//! One file per system of the chapter.

pub mod car;
pub mod cart_pole;
pub mod damped_pendulum;
pub mod dc_motor;
pub mod integrator;
pub mod mass_spring;
pub mod omni_robot;
pub mod pendulum;
pub mod pneumatic_cylinder;
pub mod sailboat;
pub mod second_order;
pub mod segway;
pub mod servo;
pub mod tank;
