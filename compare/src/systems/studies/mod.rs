//! The studies the systems share: each function here is run by one or more `Study` entries
//! that the system files (`compare/src/systems/<id>.rs`) list.
//!
//! * `linear`, `servo`, `cart_pole`, `segway`, `vehicles`: the mechanical systems' studies;
//! * `cosim` (`dc-motor`, `dc-motor-fan`, `pneumatic-cylinder`): a Rapier body on a joint, the
//!   rest of the state advanced in lockstep ([`rapier_scenes::lockstep`]); the `coupling`
//!   studies separate the exchange's error from the engine's and the integrator's;
//! * `tanks` (`three-tanks`) and `discrete` (`fibonacci`, `bus-network`): the independent
//!   formulations of [`analytic::formulations`], which ignore the Rapier settings but `dt`
//!   (and, for the continuous ones, `substeps`: they are integrated by the same-class method at
//!   `dt/substeps`, so `engine vs sie` is the formulations' disagreement alone). A discrete
//!   system's tick is one event: `dt` must be 1.

pub mod cart_pole;
pub mod cosim;
pub mod discrete;
pub mod linear;
pub mod segway;
pub mod servo;
pub mod tanks;
pub mod vehicles;
