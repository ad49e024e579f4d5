//! Every mechanical system of the chapter as a Box2D v3 scene (double precision).
//!
//! The same contract as the Rapier scenes: a scene is built from a model's parameters and the
//! engine settings, takes the book's state vector (positions *and* velocities) through
//! [`analytic::Stepper::reset`], applies the input each step, held over the step, and reads
//! the book's state back. Box2D's defaults that would spoil a comparison are overridden in
//! [`world::World::new`]; what remains (soft joints, `f32` velocities and masses) is flagged
//! by the [`audit`]. A state written and read back holds to `f32`: see
//! [`world::ROUND_TRIP`].
//!
//! This crate depends on `analytic` only; the flavour type it exports is
//! [`analytic::Flavour`], shared with the Rapier scenes.

#![deny(missing_docs)]

pub mod audit;
pub mod lockstep;
pub mod scenes;
pub mod world;

#[cfg(test)]
mod testing;

pub use world::World;
