//! The second-order system (exercise 1.2) as a unit mass on a rail with a spring and a damper.
//!
//! `ÿ + a₁ẏ + a₀y = bu` is a mass `m = 1 kg` at `y` with a spring of stiffness `a₀·m`, a damper
//! `a₁·m` and the force `b·u·m`; the rail is horizontal (zero gravity). The spring and the
//! damper are made three ways, which the harness compares:
//!
//! * `explicit-forces` (default): the force `−a₀y − a₁ẏ + bu` computed from the state at the
//!   start of each step and applied as a user force, held for the step's substeps — explicit in
//!   the spring and the damper.
//! * `motor-spring`: the prismatic joint's position motor (target 0, stiffness `a₀`, damping
//!   `a₁`, force-based) — Rapier's implicit soft constraint, solved every substep; `bu` stays a
//!   user force (it is the held input).
//! * `multibody-spring`: the carriage is a multibody link; the spring is the joint's passive
//!   spring (`MultibodyJoint::set_spring`) and the damper the DoF damping, both integrated by
//!   backward Euler in the generalised coordinates.
//!
//! The implicit forms need `a₀ ≥ 0`, `a₁ ≥ 0` (a soft constraint cannot be a negative spring);
//! the explicit form takes any real coefficients.

use analytic::systems::second_order::SecondOrder;
use analytic::{AuditFlag, Model, ModelError, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{
    Clock, compared_body, dof, new_world, rail, set_dof_damping, set_dofs, zero_multibody_damping,
};

/// The second-order system's `explicit-forces` flavour.
pub const SECOND_ORDER_EXPLICIT_FORCES: Flavour = Flavour {
    name: "explicit-forces",
    doc: "unit mass on a prismatic joint, spring and damper as user forces held per step",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(SecondOrderScene::new(p, s, Spring::Explicit)?)),
};

/// The second-order system's `motor-spring` flavour.
pub const SECOND_ORDER_MOTOR_SPRING: Flavour = Flavour {
    name: "motor-spring",
    doc: "spring and damper as the prismatic joint's position motor (implicit, per substep)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(SecondOrderScene::new(p, s, Spring::Motor)?)),
};

/// The second-order system's `multibody-spring` flavour.
pub const SECOND_ORDER_MULTIBODY_SPRING: Flavour = Flavour {
    name: "multibody-spring",
    doc: "multibody link with the joint's passive spring and DoF damping (backward Euler)",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(SecondOrderScene::new(p, s, Spring::Multibody)?)),
};

/// How the spring and the damper are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spring {
    /// User forces computed at the start of each step.
    Explicit,
    /// The joint's position motor.
    Motor,
    /// A multibody joint's passive spring and DoF damping.
    Multibody,
}

/// Refuses a negative coefficient for an implicit spring or damper.
fn check_implicit(name: &str, value: f64) -> Result<(), SceneError> {
    if value < 0.0 {
        return Err(ModelError::OutOfDomain {
            field: format!("parameter {name}"),
            value,
            allowed: "must be >= 0 for an implicit spring or damper (use flavour explicit-forces)"
                .to_string(),
        }
        .into());
    }
    Ok(())
}

/// The mass of the carriage, kg: the model is per unit mass.
const MASS: f64 = 1.0;

/// `ÿ + a₁ẏ + a₀y = bu` in Rapier, state `(y, ẏ)`.
pub struct SecondOrderScene {
    model: SecondOrder,
    spring: Spring,
    settings: EngineSettings,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    link: Option<MultibodyJointHandle>,
    clock: Clock,
    audit: Audit,
}

impl SecondOrderScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        spring: Spring,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let model = SecondOrder::from_params(params);
        if spring != Spring::Explicit {
            check_implicit("a0", model.a0)?;
            check_implicit("a1", model.a1)?;
        }
        let mut scene = SecondOrderScene {
            model,
            spring,
            settings: *settings,
            world: PhysicsWorld::default(),
            body: RigidBodyHandle::invalid(),
            link: None,
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(0.0, 0.0);
        Ok(scene)
    }

    fn build(&mut self, y: f64, ydot: f64) {
        let SecondOrder { a0, a1, .. } = self.model;
        let mut world = new_world(&self.settings, Vector::ZERO);
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let body = world.insert_body(
            compared_body(Pose::from_translation(Vector::new(y, 0.0)), MASS, 0.0)
                .linvel(Vector::new(ydot, 0.0)),
        );
        self.audit = Audit::new(&self.settings);
        self.link = None;
        match self.spring {
            Spring::Explicit => {
                world.insert_impulse_joint(ground, body, rail());
                self.audit.uses_explicit_forces();
            }
            // A motor with zero stiffness and zero damping is a rigid lock in Rapier (its
            // softness is 1/(dt·0) → 0): with neither spring nor damper, a plain rail.
            Spring::Motor if a0 == 0.0 && a1 == 0.0 => {
                world.insert_impulse_joint(ground, body, rail());
            }
            Spring::Motor => {
                let joint = rail().motor_model(MotorModel::ForceBased).motor_position(
                    0.0,
                    a0 * MASS,
                    a1 * MASS,
                );
                world.insert_impulse_joint(ground, body, joint);
            }
            Spring::Multibody => {
                let h = world
                    .insert_multibody_joint(ground, body, rail())
                    .expect("a single link cannot form a cycle");
                let (mb, link) = world
                    .multibody_joints
                    .get_mut(h)
                    .expect("the joint was just inserted");
                mb.link_mut(link)
                    .expect("link of a live joint")
                    .joint
                    .set_spring(0, a0 * MASS, 0.0);
                set_dofs(&mut world, &[(h, y, ydot)]);
                zero_multibody_damping(&mut world, h);
                set_dof_damping(&mut world, h, a1 * MASS);
                self.audit.intends_multibody_damping(a1 * MASS);
                self.link = Some(h);
            }
        }
        self.world = world;
        self.body = body;
    }
}

impl Stepper for SecondOrderScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0], x[1]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let SecondOrder { a0, a1, b, .. } = self.model;
        let mut x = [0.0; 2];
        self.state(&mut x);
        let mut per_mass = b * u[0];
        if self.spring == Spring::Explicit {
            per_mass += -a0 * x[0] - a1 * x[1];
        }
        let body = &mut self.world.bodies[self.body];
        body.reset_forces(false);
        body.add_force(Vector::new(per_mass * MASS, 0.0), false);
        self.world.step();
        self.clock.tick();
        self.audit.observe(&self.world);
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, SecondOrder::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        match self.link {
            Some(h) => (x[0], x[1]) = dof(&self.world, h),
            None => {
                let body = &self.world.bodies[self.body];
                x[0] = body.translation().x;
                x[1] = body.linvel().x;
            }
        }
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
