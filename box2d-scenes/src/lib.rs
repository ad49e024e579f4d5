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

#[cfg(test)]
mod tests {
    use analytic::systems::{
        cart_pole::CartPole, cart_pole_kinematic::CartPoleKinematic, dc_motor::DcMotor,
        dc_motor::DcMotorFan, hamilton_pendulum::HamiltonPendulum, integrator::Integrator,
        mass_spring::MassSpring, pendulum::Pendulum, pneumatic_cylinder::PneumaticCylinder,
        second_order::SecondOrder, segway::Segway, servo::ServoAcceleration, servo::ServoPosition,
        servo::ServoVelocity, tank::Tank,
    };
    use analytic::{EngineSettings, Flavour, ModelInfo, Params};

    use crate::scenes::*;
    use crate::testing::round_trip;
    use crate::world::ROUND_TRIP;

    /// Every flavour with its model and a state inside the model's domain, away from zero.
    fn all() -> Vec<(&'static ModelInfo, Flavour, Vec<f64>)> {
        use analytic::Model;
        vec![
            (&Pendulum::INFO, pendulum::PENDULUM, vec![0.5, -1.3]),
            (&HamiltonPendulum::INFO, pendulum::HAMILTON, vec![0.5, -1.3]),
            (
                &CartPole::INFO,
                cart_pole::CART_POLE,
                vec![0.3, 2.6, -0.7, 1.1],
            ),
            (
                &CartPoleKinematic::INFO,
                cart_pole::KINEMATIC,
                vec![0.3, 2.6, -0.7, 1.1],
            ),
            (&Integrator::INFO, integrator::INTEGRATOR, vec![0.7]),
            (
                &MassSpring::INFO,
                mass_spring::MASS_SPRING,
                vec![0.1, -0.2, 0.3, 0.4],
            ),
            (
                &SecondOrder::INFO,
                held_force::SECOND_ORDER,
                vec![0.2, -0.3],
            ),
            (
                &ServoPosition::INFO,
                held_force::SERVO_POSITION,
                vec![0.2, -0.3],
            ),
            (
                &ServoVelocity::INFO,
                held_force::SERVO_VELOCITY,
                vec![0.2, -0.3],
            ),
            (
                &ServoAcceleration::INFO,
                held_force::SERVO_ACCELERATION,
                vec![0.2, -0.3],
            ),
            (&DcMotor::INFO, dc_motor::DC_MOTOR, vec![3.0, 120.0]),
            (&DcMotorFan::INFO, dc_motor::DC_MOTOR_FAN, vec![3.0, 120.0]),
            (
                &PneumaticCylinder::INFO,
                pneumatic_cylinder::PNEUMATIC_CYLINDER,
                vec![0.1, 0.2, 1e5],
            ),
            (&Segway::INFO, segway::SEGWAY, vec![0.4, 2.6, -1.0, 0.5]),
            (&Tank::INFO, tank::TANK, vec![0.5, -0.5, 0.3, 1.0, 1.5]),
        ]
    }

    /// Every flavour builds from its model's default parameters, takes a state and gives it
    /// back to f32 ([`ROUND_TRIP`]), and steps once to a finite state.
    #[test]
    fn every_flavour_round_trips_its_state_to_f32_and_steps() {
        for (info, flavour, x) in all() {
            let params = Params::defaults(info);
            let settings = EngineSettings::with_dt(1.0 / 240.0);
            let mut scene = (flavour.build)(&params, &settings).unwrap();
            let worst = round_trip(scene.as_mut(), &x);
            assert!(worst < ROUND_TRIP, "{}: {worst:e}", info.id);
            scene.step(&vec![0.0; info.inputs.len()]).unwrap();
            assert_eq!(flavour.name, "box2d");
        }
    }
}
