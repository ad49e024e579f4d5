//! The mass-spring system (exercise 1.3) as two carriages on prismatic joints.
//!
//! Carriage 1 (mass `m₁`) runs at `q₁`, carriage 2 (mass `m₂`) at `D + q₂` with the rest gap
//! `D` = [`GAP`]; both on prismatic joints to the fixed ground along x, zero gravity (the rail is
//! horizontal). The force `u` is a user force on carriage 2. The springs and frictions are made
//! three ways:
//!
//! * `explicit-forces` (default): `−k₁q₁ + k₂(q₂ − q₁) − αq̇₁` and `u − k₂(q₂ − q₁) − αq̇₂`
//!   computed at the start of each step, held as user forces for its substeps.
//! * `motor-spring`: Rapier's implicit springs, force-based — the ground–carriage-1 joint's
//!   position motor (target 0, stiffness `k₁`, damping `α`), the ground–carriage-2 joint's
//!   velocity motor (target 0, factor `α`: the friction; none when `α = 0`, for a motor with
//!   neither stiffness nor damping is a rigid lock in Rapier), and a spring joint of rest length `D`
//!   and stiffness `k₂` between the carriages (`SpringJoint`, a motor on their distance).
//! * `linear-damping`: the springs as explicit forces, the friction as Rapier's
//!   `linear_damping` with `c = α/mᵢ` — which Rapier applies once per step as `v ← v/(1 + dt·c)`,
//!   not as the force `−α·v` of the book (the harness measures the difference).

use analytic::systems::mass_spring::MassSpring;
use analytic::{AuditFlag, Model, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{Clock, compared_body, new_world, rail};

/// Distance between the carriages at rest, m (any positive value: only `q₂ − q₁` matters).
pub const GAP: f64 = 1.0;

/// The mass-spring system's `explicit-forces` flavour.
pub const MASS_SPRING_EXPLICIT_FORCES: Flavour = Flavour {
    name: "explicit-forces",
    doc: "two carriages on prismatic joints, springs and friction as user forces held per step",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(MassSpringScene::new(p, s, Realisation::Explicit)?)),
};

/// The mass-spring system's `motor-spring` flavour.
pub const MASS_SPRING_MOTOR_SPRING: Flavour = Flavour {
    name: "motor-spring",
    doc: "springs and friction as joint motors and a spring joint (implicit, per substep)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(MassSpringScene::new(p, s, Realisation::Motor)?)),
};

/// The mass-spring system's `linear-damping` flavour.
pub const MASS_SPRING_LINEAR_DAMPING: Flavour = Flavour {
    name: "linear-damping",
    doc: "springs as user forces, friction as Rapier's linear_damping α/m (v ← v/(1 + dt·c))",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| {
        Ok(Box::new(MassSpringScene::new(
            p,
            s,
            Realisation::LinearDamping,
        )?))
    },
};

/// How springs and friction are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Realisation {
    Explicit,
    Motor,
    LinearDamping,
}

/// The two carriages of exercise 1.3 in Rapier, state `(q₁, q₂, q̇₁, q̇₂)`.
pub struct MassSpringScene {
    model: MassSpring,
    realisation: Realisation,
    settings: EngineSettings,
    world: PhysicsWorld,
    carriages: [RigidBodyHandle; 2],
    clock: Clock,
    audit: Audit,
}

impl MassSpringScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        realisation: Realisation,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = MassSpringScene {
            model: MassSpring::from_params(params),
            realisation,
            settings: *settings,
            world: PhysicsWorld::default(),
            carriages: [RigidBodyHandle::invalid(); 2],
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let MassSpring {
            m1,
            m2,
            k1,
            k2,
            alpha,
            ..
        } = self.model;
        let mut world = new_world(&self.settings, Vector::ZERO);
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let carriage = |at: f64, v: f64, mass: f64| {
            let body = compared_body(Pose::from_translation(Vector::new(at, 0.0)), mass, 0.0)
                .linvel(Vector::new(v, 0.0));
            match self.realisation {
                Realisation::LinearDamping => body.linear_damping(alpha / mass),
                _ => body,
            }
        };
        let c1 = world.insert_body(carriage(x[0], x[2], m1));
        let c2 = world.insert_body(carriage(GAP + x[1], x[3], m2));
        self.audit = Audit::new(&self.settings);
        match self.realisation {
            Realisation::Explicit | Realisation::LinearDamping => {
                world.insert_impulse_joint(ground, c1, rail());
                world.insert_impulse_joint(ground, c2, rail());
                self.audit.uses_explicit_forces();
            }
            Realisation::Motor => {
                let wall = rail()
                    .motor_model(MotorModel::ForceBased)
                    .motor_position(0.0, k1, alpha);
                // A motor with zero stiffness and zero damping is a rigid lock in Rapier (its
                // softness is 1/(dt·0) → 0): without friction, carriage 2's rail has no motor.
                let friction = if alpha > 0.0 {
                    rail()
                        .motor_model(MotorModel::ForceBased)
                        .motor_velocity(0.0, alpha)
                } else {
                    rail()
                };
                world.insert_impulse_joint(ground, c1, wall);
                world.insert_impulse_joint(ground, c2, friction);
                world.insert_impulse_joint(c1, c2, SpringJoint::new(GAP, k2, 0.0));
            }
        }
        self.world = world;
        self.carriages = [c1, c2];
    }

    /// The user forces on the carriages for this step.
    fn forces(&self, x: &[f64; 4], u: f64) -> [f64; 2] {
        let MassSpring { k1, k2, alpha, .. } = self.model;
        let stretch = x[1] - x[0];
        match self.realisation {
            Realisation::Explicit => [
                -k1 * x[0] + k2 * stretch - alpha * x[2],
                u - alpha * x[3] - k2 * stretch,
            ],
            Realisation::LinearDamping => [-k1 * x[0] + k2 * stretch, u - k2 * stretch],
            Realisation::Motor => [0.0, u],
        }
    }
}

impl Stepper for MassSpringScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let mut x = [0.0; 4];
        self.state(&mut x);
        let forces = self.forces(&x, u[0]);
        for (h, f) in self.carriages.into_iter().zip(forces) {
            let body = &mut self.world.bodies[h];
            body.reset_forces(false);
            body.add_force(Vector::new(f, 0.0), false);
        }
        self.world.step();
        self.clock.tick();
        self.audit.observe(&self.world);
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, MassSpring::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        let [c1, c2] = self.carriages.map(|h| &self.world.bodies[h]);
        x[0] = c1.translation().x;
        x[1] = c2.translation().x - GAP;
        x[2] = c1.linvel().x;
        x[3] = c2.linvel().x;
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
