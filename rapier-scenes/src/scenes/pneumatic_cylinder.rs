//! The pneumatic cylinder of exercise 1.17 as a Rapier piston co-simulated with its air.
//!
//! The piston (mass `m`) slides on a prismatic joint along x, its position *is* the chamber
//! length `z`. Each engine step the harness applies the force `p·a − k·z` (gas and return
//! spring) computed at the start of the step and held over it, Rapier moves the piston, and
//! the pressure is advanced exactly along the piston's path
//! ([`PneumaticCylinder::pressure_after`](analytic::systems::pneumatic_cylinder::PneumaticCylinder::pressure_after)),
//! so that `p·z` stays constant to round-off when no air flows. A step that ends with
//! `z ≤ 0` leaves the model's domain and is reported as such. See [`crate::lockstep`].
//!
//! The spring and gas forces are state-dependent user forces held over all the substeps of a
//! step (the audit's `explicit-force-substeps`): with Rapier's 4 substeps the held forces pump
//! energy into the oscillation; the default scenario runs 1 substep (the audit's fix).

use analytic::systems::pneumatic_cylinder::PneumaticCylinder;

use crate::flavour::Flavour;
use crate::lockstep;

/// The cylinder's `impulse` flavour.
pub const PNEUMATIC_CYLINDER_IMPULSE: Flavour = lockstep::impulse::<PneumaticCylinder, 3, 1>(
    "piston on an impulse prismatic joint; force p·a − k·z held per step, pressure advanced \
     exactly in lockstep",
);

/// The cylinder's `multibody` flavour.
pub const PNEUMATIC_CYLINDER_MULTIBODY: Flavour = lockstep::multibody::<PneumaticCylinder, 3, 1>(
    "piston as a multibody prismatic link (damping zeroed); force held per step, pressure \
         advanced exactly in lockstep",
);
