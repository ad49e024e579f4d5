//! The servomotors of section 1.3: a rotor (inertia `J`) on a revolute joint whose motor plays
//! the servo, driven by a controller that sets the motor's targets from the setpoint `w` and the
//! rotor's state at the start of each step.
//!
//! The plant is `J·ẍ = u − α·ẋ`; the motors are force-based, so their stiffness and damping are
//! the physical gains, applied implicitly at every substep. Each law of the default variant (the
//! stable sign, `u = k(w − ·)`) with its friction is one motor:
//!
//! * position: target angle `w`, stiffness `k`, damping `α`: `u − αẋ = k(w − x) − αẋ`. Rapier
//!   measures the angle error modulo 2π, so `|w − x|` must stay below π (it does in any
//!   tracking scenario; a larger step setpoint would be wrapped).
//! * velocity: target speed `kw/(k + α)`, damping `k + α`: `(k + α)(kw/(k + α) − ẋ) = k(w − ẋ) − αẋ`.
//! * acceleration: the motor closes `u = k(w − ẍ)` over each step: with the speed `ẋ₀` at the
//!   step's start, target `ẋ₀ + w·dt` and damping `c = k/dt`, the motor torque
//!   `c(ẋ₀ + w·dt − ẋ) = k(w − (ẋ − ẋ₀)/dt)` is the law with `ẍ` measured as the mean acceleration
//!   since the step began — an ideal accelerometer, solved implicitly by the engine. That holds
//!   exactly at one substep per step; with `N` substeps the motor re-closes the loop at every
//!   substep against `ẋ₀`, which raises the effective gain (the default scenario runs one). The
//!   friction is folded in as for the velocity servo: target `c(ẋ₀ + w·dt)/(c + α)`, damping
//!   `c + α`.
//!
//! The `sampled` flavour of the acceleration servo is what a digital loop does instead: it
//! measures `ẍ` as the velocity change over the *previous* step and applies `u = k(w − ẍ)` as a
//! torque held over the step. Its discrete loop `Jẍ_{n+1} = k(w − ẍ_n) − αẋ` has the pole
//! `−k/J`: it diverges as soon as `k > J` — the book's "large k" is out of its reach.

use analytic::systems::servo::{Servo, ServoAcceleration};
use analytic::{AuditFlag, Model, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{Clock, UnwrappedAngle, compared_body, new_world};

/// The position servo's `motor` flavour.
pub const POSITION_MOTOR: Flavour = Flavour {
    name: "motor",
    doc: "revolute joint motor: target angle w, stiffness k, damping α (force-based, implicit)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(ServoScene::new(p, s, Loop::Position)?)),
};

/// The velocity servo's `motor` flavour.
pub const VELOCITY_MOTOR: Flavour = Flavour {
    name: "motor",
    doc: "revolute joint motor: target speed kw/(k + α), damping k + α (force-based, implicit)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(ServoScene::new(p, s, Loop::Velocity)?)),
};

/// The acceleration servo's `motor` flavour.
pub const ACCELERATION_MOTOR: Flavour = Flavour {
    name: "motor",
    doc: "revolute joint motor closing u = k(w − ẍ) over each step: target ẋ₀ + w·dt, damping k/dt",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(ServoScene::new(p, s, Loop::Acceleration)?)),
};

/// The acceleration servo's `sampled` flavour.
pub const ACCELERATION_SAMPLED: Flavour = Flavour {
    name: "sampled",
    doc: "torque u = k(w − ẍ) with ẍ from the previous step's velocity change (diverges for k > J)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(ServoScene::new(p, s, Loop::SampledAcceleration)?)),
};

/// Which servo, and how its loop is closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Loop {
    Position,
    Velocity,
    Acceleration,
    SampledAcceleration,
}

/// A servomotor of section 1.3 in Rapier, state `(x, ẋ)`, setpoint `w`.
pub struct ServoScene {
    servo: Servo,
    kind: Loop,
    settings: EngineSettings,
    world: PhysicsWorld,
    rotor: RigidBodyHandle,
    joint: ImpulseJointHandle,
    angle: UnwrappedAngle,
    /// The rotor's speed one step ago (the sampled accelerometer's memory), `None` right after
    /// a reset: the first step measures no acceleration.
    previous_speed: Option<f64>,
    clock: Clock,
    audit: Audit,
}

impl ServoScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        kind: Loop,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = ServoScene {
            servo: Servo::from_params(params, 0),
            kind,
            settings: *settings,
            world: PhysicsWorld::default(),
            rotor: RigidBodyHandle::invalid(),
            joint: ImpulseJointHandle::invalid(),
            angle: UnwrappedAngle::new(0.0),
            previous_speed: None,
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(0.0, 0.0);
        Ok(scene)
    }

    fn build(&mut self, x: f64, xdot: f64) {
        let mut world = new_world(&self.settings, Vector::ZERO);
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        // The rotor's mass sits on the axle (the joint holds it); only J matters.
        self.rotor = world
            .insert_body(compared_body(Pose::new(Vector::ZERO, x), 1.0, self.servo.j).angvel(xdot));
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::ZERO)
            .motor_model(MotorModel::ForceBased);
        self.joint = world.insert_impulse_joint(ground, self.rotor, joint);
        self.world = world;
        self.angle = UnwrappedAngle::new(x);
        self.previous_speed = None;
        self.audit = Audit::new(&self.settings);
    }

    /// Sets the motor (or the torque) for one step from the setpoint and the state.
    fn control(&mut self, w: f64, xdot: f64) {
        let Servo { alpha, k, .. } = self.servo;
        let dt = self.settings.dt;
        // (target angle, target speed, stiffness, damping) of the motor.
        let motor = match self.kind {
            Loop::Position => (w, 0.0, k, alpha),
            Loop::Velocity => (0.0, k * w / (k + alpha), 0.0, k + alpha),
            Loop::Acceleration => {
                let c = k / dt;
                (0.0, c * (xdot + w * dt) / (c + alpha), 0.0, c + alpha)
            }
            Loop::SampledAcceleration => (0.0, 0.0, 0.0, alpha),
        };
        let torque = match (self.kind, self.previous_speed) {
            (Loop::SampledAcceleration, Some(v)) => k * (w - (xdot - v) / dt),
            (Loop::SampledAcceleration, None) => k * w,
            _ => 0.0,
        };
        // A motor with neither stiffness nor damping would lock the joint (the sampled loop
        // without friction): then there is none.
        if motor.2 > 0.0 || motor.3 > 0.0 {
            let joint = self
                .world
                .impulse_joints
                .get_mut(self.joint, false)
                .expect("scene joints are never removed");
            joint
                .data
                .set_motor(JointAxis::AngX, motor.0, motor.1, motor.2, motor.3);
        }
        let rotor = &mut self.world.bodies[self.rotor];
        rotor.reset_torques(false);
        rotor.add_torque(torque, false);
        self.previous_speed = Some(xdot);
    }
}

impl Stepper for ServoScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0], x[1]);
        Ok(())
    }

    fn step(&mut self, w: &[f64]) -> Result<(), StepError> {
        let mut x = [0.0; 2];
        self.state(&mut x);
        self.control(w[0], x[1]);
        self.world.step();
        self.clock.tick();
        self.angle
            .follow(self.world.bodies[self.rotor].rotation().angle());
        self.audit.observe(&self.world);
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, ServoAcceleration::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        x[0] = self.angle.get();
        x[1] = self.world.bodies[self.rotor].angvel();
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
