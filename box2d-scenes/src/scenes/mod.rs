//! One file per system of the chapter.

pub mod cart_pole;
pub mod dc_motor;
pub mod held_force;
pub mod integrator;
pub mod mass_spring;
pub mod pendulum;
pub mod pneumatic_cylinder;
pub mod segway;
pub mod tank;
