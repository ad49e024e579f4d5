//! The DC motor of exercise 1.14 (alone, and driving a fan) as a Rapier rotor co-simulated
//! with its armature.
//!
//! The rotor (moment of inertia `J`) turns on a revolute joint about its centre, fast
//! rotation allowed (near the no-load 200 rad/s at 60 Hz it turns 3.3 rad per step, past
//! Rapier's π/4 cap). Each engine step the harness applies the torque `K_Φ·i − ρ·ω − T_r` —
//! with `T_r = α·ω²` for the fan — computed at the start of the step and held over it, Rapier
//! turns the rotor, and the current is advanced exactly over the step along the rotor's speed
//! ([`DcMotor::current_after`]). See [`crate::lockstep`] for the exchange and
//! [`analytic::cosim`] for how its coupling error is measured.

use analytic::systems::dc_motor::{DcMotor, DcMotorFan};

use crate::flavour::Flavour;
use crate::lockstep;

/// The motor's `impulse` flavour.
pub const DC_MOTOR_IMPULSE: Flavour = lockstep::impulse::<DcMotor, 2, 2>(
    "rotor on an impulse revolute joint; torque K_phi·i − ρω − T_r held per step, current \
     advanced exactly in lockstep",
);

/// The motor's `multibody` flavour.
pub const DC_MOTOR_MULTIBODY: Flavour = lockstep::multibody::<DcMotor, 2, 2>(
    "rotor as a multibody link (damping zeroed); torque held per step, current advanced \
     exactly in lockstep",
);

/// The motor-with-fan's `impulse` flavour.
pub const DC_MOTOR_FAN_IMPULSE: Flavour = lockstep::impulse::<DcMotorFan, 2, 1>(
    "rotor on an impulse revolute joint; torque K_phi·i − ρω − αω² held per step, current \
     advanced exactly in lockstep",
);

/// The motor-with-fan's `multibody` flavour.
pub const DC_MOTOR_FAN_MULTIBODY: Flavour = lockstep::multibody::<DcMotorFan, 2, 1>(
    "rotor as a multibody link (damping zeroed); torque held per step, current advanced \
     exactly in lockstep",
);
