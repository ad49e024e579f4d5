//! The DC motor of exercise 1.14 (alone, and driving a fan) as a Box2D rotor co-simulated with
//! its armature.
//!
//! The rotor (moment of inertia `J`) turns about its centre, its translation locked, fast
//! rotation allowed. Each engine step the harness applies the torque `K_Φ·i − ρ·ω − T_r` — with
//! `T_r = α·ω²` for the fan — computed at the start of the step and held over it, Box2D turns
//! the rotor, and the current is advanced exactly over the step along the rotor's speed. See
//! [`crate::lockstep`].

use analytic::Flavour;
use analytic::systems::dc_motor::{DcMotor, DcMotorFan};

use crate::lockstep::flavour;

/// The motor's Box2D flavour.
pub const DC_MOTOR: Flavour = flavour::<DcMotor, 2, 2>(
    "Box2D v3: rotor with locked translation; torque K_phi·i − ρω − T_r held per step, current \
     advanced exactly in lockstep",
);

/// The motor-with-fan's Box2D flavour.
pub const DC_MOTOR_FAN: Flavour = flavour::<DcMotorFan, 2, 1>(
    "Box2D v3: rotor with locked translation; torque K_phi·i − ρω − αω² held per step, current \
     advanced exactly in lockstep",
);
