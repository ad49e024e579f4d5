//! The integrator (exercise 1.1) as a body on a rail whose velocity is the input.
//!
//! * `kinematic` (default): a velocity-based kinematic body, its velocity set to `u` each step.
//!   This *is* `ẋ = u`: Rapier moves a kinematic body by its velocity and nothing else, so under
//!   the held input the position advances by exactly `u·dt` per step (up to round-off). A joint
//!   would constrain nothing — a kinematic body does not feel constraints — so there is none;
//!   the body moves along x because its velocity does.
//! * `velocity-motor`: a dynamic 1 kg body on a prismatic joint whose velocity motor has the
//!   target `u` and the factor [`MOTOR_FACTOR`] (acceleration-based: mass-independent). This is
//!   the servo version of exercise 1.6's kinematic input: the motor is an implicit damper
//!   `c·(u − v)` per substep, so the velocity approaches `u` with the time constant `1/c`
//!   and the position lags by about `Δu/c` after every change `Δu` of the input.
//!
//! Zero gravity: the rail is horizontal.

use analytic::systems::integrator::Integrator;
use analytic::{AuditFlag, Model, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{Clock, compared_body, new_world, rail};

/// Damping factor of the velocity motor, 1/s: a 1 ms time constant, a stiff servo.
pub const MOTOR_FACTOR: f64 = 1000.0;

/// The integrator's `kinematic` flavour.
pub const INTEGRATOR_KINEMATIC: Flavour = Flavour {
    name: "kinematic",
    doc: "velocity-based kinematic body, velocity = u (exactly ẋ = u)",
    joints: None,
    engine: analytic::Engine::Rapier,
    build: |_, s| Ok(Box::new(IntegratorScene::new(s, Drive::Kinematic)?)),
};

/// The integrator's `velocity-motor` flavour.
pub const INTEGRATOR_VELOCITY_MOTOR: Flavour = Flavour {
    name: "velocity-motor",
    doc: "1 kg body on a prismatic joint, velocity motor target u, factor 1000/s",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |_, s| Ok(Box::new(IntegratorScene::new(s, Drive::Motor)?)),
};

/// How the body's velocity follows the input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drive {
    Kinematic,
    Motor,
}

/// `ẋ = u` in Rapier, state `x`.
pub struct IntegratorScene {
    drive: Drive,
    settings: EngineSettings,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    joint: Option<ImpulseJointHandle>,
    clock: Clock,
    audit: Audit,
}

impl IntegratorScene {
    fn new(settings: &EngineSettings, drive: Drive) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = IntegratorScene {
            drive,
            settings: *settings,
            world: PhysicsWorld::default(),
            body: RigidBodyHandle::invalid(),
            joint: None,
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(0.0);
        Ok(scene)
    }

    fn build(&mut self, x: f64) {
        let mut world = new_world(&self.settings, Vector::ZERO);
        let pose = Pose::from_translation(Vector::new(x, 0.0));
        match self.drive {
            Drive::Kinematic => {
                self.body = world.insert_body(
                    RigidBodyBuilder::kinematic_velocity_based()
                        .pose(pose)
                        .can_sleep(false),
                );
                self.joint = None;
            }
            Drive::Motor => {
                let ground = world.insert_body(RigidBodyBuilder::fixed());
                self.body = world.insert_body(compared_body(pose, 1.0, 0.0));
                let joint = rail().motor_velocity(0.0, MOTOR_FACTOR);
                self.joint = Some(world.insert_impulse_joint(ground, self.body, joint));
            }
        }
        self.world = world;
        self.audit = Audit::new(&self.settings);
    }
}

impl Stepper for IntegratorScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        match self.joint {
            None => self.world.bodies[self.body].set_linvel(Vector::new(u[0], 0.0), false),
            Some(h) => {
                let joint = self
                    .world
                    .impulse_joints
                    .get_mut(h, false)
                    .expect("scene joints are never removed");
                joint
                    .data
                    .set_motor_velocity(JointAxis::LinX, u[0], MOTOR_FACTOR);
            }
        }
        self.world.step();
        self.clock.tick();
        self.audit.observe(&self.world);
        let mut x = [0.0];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, Integrator::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        x[0] = self.world.bodies[self.body].translation().x;
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}
