//! The inverted rod pendulum on a carriage: the dynamic model (exercise 1.5), the kinematic
//! model (exercise 1.6, question 1) and the high-gain loop `u = K(a − ẍ)` (question 2).
//!
//! The carriage (mass `M`) runs on a prismatic joint along x through the origin; the rod is a
//! revolute joint at the carriage's centre `A`; the tip `B` is a body of mass `m` whose frame
//! turns with the rod, so its rotation *is* `θ` and its position is `A + ℓ(−sin θ, cos θ)` (the
//! joint's anchor on the tip is `(0, −ℓ)`). Gravity is `(0, −g)`.
//!
//! * Impulse flavour: free bodies held by impulse joints. The carriage gets no rotational
//!   inertia (Rapier reads 0 as infinite; the rail locks its rotation anyway); the tip gets
//!   `J = 1e-9·mℓ²` (Rapier would freeze a point mass — see the pendulum scene).
//! * Multibody flavour: ground → carriage (prismatic) → tip (revolute), reduced coordinates, the
//!   tip a point mass; the default DoF damping is zeroed.
//!
//! The force `u` is a user force on the carriage. The state is read from the bodies (impulse)
//! or the joint coordinates (multibody). The constraint residual is the joints' drift: the
//! larger of `| |AB| − ℓ |` and the carriage's distance from the rail, m.
//!
//! The kinematic model's scene imposes the carriage's motion instead: a velocity-based kinematic
//! body, its velocity set each step to `ẋ + a·dt/2` (so that it lands exactly on
//! `x + ẋ·dt + ½a·dt²`, the motion under the held `a`); the tip, free on its impulse joint, feels
//! the carriage's acceleration through the joint as one velocity jump `a·dt` per step (a midpoint
//! rule). The scene reports the carriage's `ẋ` as the imposed one at the tick. No multibody
//! flavour: a kinematic multibody DoF whose speed is changed between steps carries the tip along
//! with it, so the tip would never feel the acceleration.
//!
//! The high-gain loop's scenes wrap the dynamic scene with a controller that sets the carriage's
//! drive from `a` and the state at the start of each step:
//!
//! * `impulse`, `multibody`: the prismatic joint's velocity motor closes `u = K(a − ẍ)` over the
//!   step — target `ẋ₀ + a·dt`, damping `K/dt` (force-based): the motor force
//!   `(K/dt)(ẋ₀ + a·dt − ẋ) = K(a − (ẋ − ẋ₀)/dt)` is the law with `ẍ` the mean acceleration since
//!   the step began, solved implicitly by the engine — the ideal accelerometer (exactly so at one
//!   substep per step, which the default scenario runs; with `N` substeps the motor re-closes the
//!   loop at every substep against `ẋ₀`, a higher effective gain).
//! * `sampled`: a digital loop — `ẍ` measured as the previous step's velocity change, the force
//!   `K(a − ẍ)` held over the step. Its loop `(M + m·sin²θ)·ẍ_{n+1} = K(a − ẍ_n) + …` has the pole
//!   `−K/(M + m·sin²θ)`: it diverges as soon as `K > M + m·sin²θ`.

use analytic::systems::cart_pole::{CartPole, CartPoleParams};
use analytic::systems::cart_pole_kinematic::CartPoleKinematic;
use analytic::{AuditFlag, Model, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::scenes::pendulum::IMPULSE_BOB_INERTIA;
use crate::settings::{EngineSettings, Joints};
use crate::world::{
    Clock, UnwrappedAngle, compared_body, dof, new_world, rail, set_dofs, zero_multibody_damping,
};

/// The dynamic cart-pole's `impulse` flavour.
pub const CART_POLE_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "carriage on an impulse prismatic joint, tip on an impulse revolute joint (J = 1e-9·mℓ²)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(CartPoleScene::new(p, s, Joints::Impulse)?)),
};

/// The dynamic cart-pole's `multibody` flavour.
pub const CART_POLE_MULTIBODY: Flavour = Flavour {
    name: "multibody",
    doc: "ground → carriage (prismatic) → tip (revolute) multibody, damping zeroed",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(CartPoleScene::new(p, s, Joints::Multibody)?)),
};

/// The kinematic cart-pole's `kinematic-carriage` flavour.
pub const KINEMATIC_CARRIAGE: Flavour = Flavour {
    name: "kinematic-carriage",
    doc: "velocity-based kinematic carriage (speed ẋ + a·dt/2 per step), tip on an impulse joint",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(KinematicCartPoleScene::new(p, s)?)),
};

/// The high-gain loop's `impulse` flavour.
pub const HIGH_GAIN_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "impulse joints; rail motor closes u = K(a − ẍ) per step: target ẋ₀ + a·dt, damping K/dt",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(HighGainScene::new(p, s, Joints::Impulse, false)?)),
};

/// The high-gain loop's `multibody` flavour.
pub const HIGH_GAIN_MULTIBODY: Flavour = Flavour {
    name: "multibody",
    doc: "multibody; rail motor closes u = K(a − ẍ) per step: target ẋ₀ + a·dt, damping K/dt",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| {
        Ok(Box::new(HighGainScene::new(
            p,
            s,
            Joints::Multibody,
            false,
        )?))
    },
};

/// The high-gain loop's `sampled` flavour.
pub const HIGH_GAIN_SAMPLED: Flavour = Flavour {
    name: "sampled",
    doc: "impulse joints; force K(a − ẍ), ẍ from the previous step (diverges for K > M + m·sin²θ)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(HighGainScene::new(p, s, Joints::Impulse, true)?)),
};

/// The joints holding the carriage and the tip.
#[derive(Debug, Clone, Copy)]
enum Handles {
    Impulse {
        rail: ImpulseJointHandle,
    },
    Multibody {
        carriage: MultibodyJointHandle,
        tip: MultibodyJointHandle,
    },
}

/// The cart-pole of exercise 1.5 in Rapier, state `(x, θ, ẋ, θ̇)`, force `u` on the carriage.
pub struct CartPoleScene {
    params: CartPoleParams,
    settings: EngineSettings,
    joints: Joints,
    world: PhysicsWorld,
    carriage: RigidBodyHandle,
    tip: RigidBodyHandle,
    handles: Handles,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

/// The tip (mass `m` at the end of a rod of length `l`) in the book state `x`, with the
/// carriage at `(x, 0)` moving at `ẋ`.
fn tip_body(l: f64, m: f64, x: &[f64], inertia: f64) -> RigidBodyBuilder {
    let (theta, xdot, thetadot) = (x[1], x[2], x[3]);
    let (s, c) = theta.sin_cos();
    let at = Vector::new(x[0] - l * s, l * c);
    let v = Vector::new(xdot - l * thetadot * c, -l * thetadot * s);
    compared_body(Pose::new(at, theta), m, inertia)
        .linvel(v)
        .angvel(thetadot)
}

/// The revolute joint of the rod: at the carriage's centre, `(0, −ℓ)` in the tip's frame.
fn rod(l: f64) -> RevoluteJointBuilder {
    RevoluteJointBuilder::new()
        .local_anchor1(Vector::ZERO)
        .local_anchor2(Vector::new(0.0, -l))
}

/// `| |AB| − ℓ |` and the carriage's distance from the rail, whichever is larger.
fn joint_drift(
    world: &PhysicsWorld,
    carriage: RigidBodyHandle,
    tip: RigidBodyHandle,
    l: f64,
) -> f64 {
    let a = world.bodies[carriage].translation();
    let b = world.bodies[tip].translation();
    ((b - a).length() - l).abs().max(a.y.abs())
}

impl CartPoleScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        joints: Joints,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = CartPoleScene {
            params: CartPoleParams::from_params(params),
            settings: *settings,
            joints,
            world: PhysicsWorld::default(),
            carriage: RigidBodyHandle::invalid(),
            tip: RigidBodyHandle::invalid(),
            handles: Handles::Impulse {
                rail: ImpulseJointHandle::invalid(),
            },
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let p = self.params;
        let mut world = new_world(&self.settings, Vector::new(0.0, -p.g));
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let carriage = world.insert_body(
            compared_body(Pose::from_translation(Vector::new(x[0], 0.0)), p.M, 0.0)
                .linvel(Vector::new(x[2], 0.0)),
        );
        let tip_inertia = match self.joints {
            Joints::Impulse => IMPULSE_BOB_INERTIA * p.m * p.l * p.l,
            Joints::Multibody => 0.0,
        };
        let tip = world.insert_body(tip_body(p.l, p.m, x, tip_inertia));
        self.handles = match self.joints {
            Joints::Impulse => {
                let rail = world.insert_impulse_joint(ground, carriage, rail());
                world.insert_impulse_joint(carriage, tip, rod(p.l));
                Handles::Impulse { rail }
            }
            Joints::Multibody => {
                let on_rail = world
                    .insert_multibody_joint(ground, carriage, rail())
                    .expect("a chain cannot form a cycle");
                let rod = world
                    .insert_multibody_joint(carriage, tip, rod(p.l))
                    .expect("a chain cannot form a cycle");
                zero_multibody_damping(&mut world, on_rail);
                set_dofs(&mut world, &[(on_rail, x[0], x[2]), (rod, x[1], x[3])]);
                Handles::Multibody {
                    carriage: on_rail,
                    tip: rod,
                }
            }
        };
        self.world = world;
        self.carriage = carriage;
        self.tip = tip;
        self.angle = UnwrappedAngle::new(x[1]);
        self.audit = Audit::new(&self.settings);
    }

    /// Holds the force `u` on the carriage for the next step.
    fn push(&mut self, u: f64) {
        let carriage = &mut self.world.bodies[self.carriage];
        carriage.reset_forces(false);
        carriage.add_force(Vector::new(u, 0.0), false);
    }

    /// Sets the rail's velocity motor (force-based) for the next step.
    fn drive_rail(&mut self, target_speed: f64, damping: f64) {
        let data = match self.handles {
            Handles::Impulse { rail } => {
                &mut self
                    .world
                    .impulse_joints
                    .get_mut(rail, false)
                    .expect("scene joints are never removed")
                    .data
            }
            Handles::Multibody { carriage, .. } => {
                let (mb, link) = self
                    .world
                    .multibody_joints
                    .get_mut(carriage)
                    .expect("scene joints are never removed");
                &mut mb.link_mut(link).expect("link of a live joint").joint.data
            }
        };
        data.set_motor_model(JointAxis::LinX, MotorModel::ForceBased)
            .set_motor_velocity(JointAxis::LinX, target_speed, damping);
    }

    /// Steps the world once with whatever drive was set; checks the state.
    fn advance(&mut self) -> Result<(), StepError> {
        self.world.step();
        self.clock.tick();
        if let Handles::Impulse { .. } = self.handles {
            self.angle
                .follow(self.world.bodies[self.tip].rotation().angle());
        }
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, CartPole::INFO.states)
    }
}

impl Stepper for CartPoleScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.push(u[0]);
        self.advance()
    }

    fn state(&self, x: &mut [f64]) {
        match self.handles {
            Handles::Multibody { carriage, tip } => {
                (x[0], x[2]) = dof(&self.world, carriage);
                (x[1], x[3]) = dof(&self.world, tip);
            }
            Handles::Impulse { .. } => {
                let carriage = &self.world.bodies[self.carriage];
                x[0] = carriage.translation().x;
                x[1] = self.angle.get();
                x[2] = carriage.linvel().x;
                x[3] = self.world.bodies[self.tip].angvel();
            }
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        Some(joint_drift(
            &self.world,
            self.carriage,
            self.tip,
            self.params.l,
        ))
    }

    fn residual_unit(&self) -> &'static str {
        "max(| |AB| − ℓ |, |y_A|), m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

/// The high-gain loop `u = K(a − ẍ)` around the cart-pole scene, state `(x, θ, ẋ, θ̇)`, input
/// `a`.
pub struct HighGainScene {
    inner: CartPoleScene,
    /// Loop gain `K`.
    gain: f64,
    /// The digital loop (force from the previous step's acceleration) instead of the motor.
    sampled: bool,
    /// The carriage's speed one step ago (the sampled accelerometer's memory).
    previous_speed: Option<f64>,
}

impl HighGainScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        joints: Joints,
        sampled: bool,
    ) -> Result<Self, SceneError> {
        Ok(HighGainScene {
            inner: CartPoleScene::new(params, settings, joints)?,
            gain: params.get("K"),
            sampled,
            previous_speed: None,
        })
    }
}

impl Stepper for HighGainScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.previous_speed = None;
        self.inner.reset(t, x)
    }

    fn step(&mut self, a: &[f64]) -> Result<(), StepError> {
        let mut x = [0.0; 4];
        self.inner.state(&mut x);
        let (a, xdot, dt, k) = (a[0], x[2], self.inner.dt(), self.gain);
        if self.sampled {
            // The first step after a reset has no previous speed: it measures ẍ = 0.
            let measured = self.previous_speed.map_or(0.0, |v| (xdot - v) / dt);
            self.inner.push(k * (a - measured));
            self.previous_speed = Some(xdot);
        } else {
            self.inner.drive_rail(xdot + a * dt, k / dt);
        }
        self.inner.advance()
    }

    fn state(&self, x: &mut [f64]) {
        self.inner.state(x);
    }

    fn time(&self) -> f64 {
        self.inner.time()
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        self.inner.constraint_residual()
    }

    fn residual_unit(&self) -> &'static str {
        self.inner.residual_unit()
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.inner.audit()
    }
}

/// The kinematic cart-pole of exercise 1.6 in Rapier, state `(x, θ, ẋ, θ̇)`, input `a = ẍ`.
pub struct KinematicCartPoleScene {
    model: CartPoleKinematic,
    settings: EngineSettings,
    world: PhysicsWorld,
    carriage: RigidBodyHandle,
    tip: RigidBodyHandle,
    /// The carriage's imposed speed at the current tick.
    speed: f64,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

/// Mass of the tip in the kinematic scene, kg: the model has none (the masses drop out) and
/// the carriage is kinematic, so any positive mass gives the same motion.
const KINEMATIC_TIP_MASS: f64 = 1.0;

impl KinematicCartPoleScene {
    pub(crate) fn new(params: &Params, settings: &EngineSettings) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = KinematicCartPoleScene {
            model: CartPoleKinematic {
                l: params.get("l"),
                g: params.get("g"),
            },
            settings: *settings,
            world: PhysicsWorld::default(),
            carriage: RigidBodyHandle::invalid(),
            tip: RigidBodyHandle::invalid(),
            speed: 0.0,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let CartPoleKinematic { l, g } = self.model;
        let m = KINEMATIC_TIP_MASS;
        let mut world = new_world(&self.settings, Vector::new(0.0, -g));
        let carriage = world.insert_body(
            RigidBodyBuilder::kinematic_velocity_based()
                .pose(Pose::from_translation(Vector::new(x[0], 0.0)))
                .linvel(Vector::new(x[2], 0.0))
                .can_sleep(false),
        );
        let tip = world.insert_body(tip_body(l, m, x, IMPULSE_BOB_INERTIA * m * l * l));
        world.insert_impulse_joint(carriage, tip, rod(l));
        self.world = world;
        self.carriage = carriage;
        self.tip = tip;
        self.speed = x[2];
        self.angle = UnwrappedAngle::new(x[1]);
        self.audit = Audit::new(&self.settings);
    }
}

impl Stepper for KinematicCartPoleScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, a: &[f64]) -> Result<(), StepError> {
        let dt = self.settings.dt;
        let midpoint = self.speed + 0.5 * a[0] * dt;
        self.world.bodies[self.carriage].set_linvel(Vector::new(midpoint, 0.0), false);
        self.world.step();
        self.clock.tick();
        self.speed += a[0] * dt;
        self.angle
            .follow(self.world.bodies[self.tip].rotation().angle());
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, CartPoleKinematic::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        x[0] = self.world.bodies[self.carriage].translation().x;
        x[1] = self.angle.get();
        x[2] = self.speed;
        x[3] = self.world.bodies[self.tip].angvel();
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    fn constraint_residual(&self) -> Option<f64> {
        Some(joint_drift(
            &self.world,
            self.carriage,
            self.tip,
            self.model.l,
        ))
    }

    fn residual_unit(&self) -> &'static str {
        "| |AB| − ℓ |, m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}
