//! The pneumatic cylinder of exercise 1.17 as a Box2D piston co-simulated with its air.
//!
//! The piston (mass `m`) slides along x, its y and rotation locked; its position *is* the
//! chamber length `z`. Each engine step the harness applies the force `p·a − k·z` (gas and
//! return spring) computed at the start of the step and held over it, Box2D moves the piston,
//! and the pressure is advanced exactly along the piston's path, so that `p·z` stays constant to
//! round-off when no air flows. A step that ends with `z ≤ 0` leaves the model's domain and is
//! reported as such. See [`crate::lockstep`].

use analytic::Flavour;
use analytic::systems::pneumatic_cylinder::PneumaticCylinder;

use crate::lockstep::flavour;

/// The cylinder's Box2D flavour.
pub const PNEUMATIC_CYLINDER: Flavour = flavour::<PneumaticCylinder, 3, 1>(
    "Box2D v3: piston with locked y and rotation; force p·a − k·z held per step, pressure \
     advanced exactly in lockstep",
);
