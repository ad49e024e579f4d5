//! The segway (exercise 1.7): a wheel rolling on the ground with a body pinned at its axle.
//!
//! The wheel's centre is `A = (−aα, a)` and its rotation *is* `α` (the point `C` sits at `(a, 0)`
//! in the wheel's frame); the body's frame turns with it, so its rotation is `θ` and its centre is
//! `B = A + ℓ(−sin θ, cos θ)` (the pin's anchor on the body is `(0, −ℓ)`). The motor torque `u`
//! is applied as `+u` on the wheel and `−u` on the body. Gravity is `(0, −g)`. The body has no
//! collider (it swings through the ground, as the model lets it).
//!
//! * `contact` (scene A, impulse joints): the wheel is a disk collider on a ground collider, both
//!   with friction [`FRICTION`]; rolling without slipping comes from friction alone (the default
//!   swing needs a friction coefficient of 0.043 at most, by the model's `|F_x|/N` along the
//!   reference trajectory; the study `rolling-under-torque` finds the contact slipping anyway
//!   under a torque at Rapier's default dt). The body hangs
//!   on an impulse revolute joint at the wheel's centre. A body with `J_p = 0` gets
//!   `J = 1e-9·mℓ²` (Rapier would freeze a point mass).
//! * `coupled` (scene B, multibody): ground → a massless slider (prismatic along x at height `a`)
//!   → the wheel (revolute, mass `M`, inertia `J_M`) and the body (revolute); the no-slip
//!   condition `x_A = −a·α` is a DoF coupling between slider and wheel
//!   (`Multibody::add_dof_coupling`, a velocity-level equality with drift correction). A wheel
//!   with `J_M = 0` gets `1e-9·Ma²` (its DoF would have no inertia of its own).
//!
//! The state is read from the bodies (A) or the joint coordinates (B). The constraint residual
//! is the wheel's slip: the velocity of its contact point, `|v_A,x + a·ω|`, m/s.

use analytic::systems::segway::Segway;
use analytic::{AuditFlag, Model, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{
    Clock, UnwrappedAngle, compared_body, dof, free_axis, new_world, rail, set_dofs,
    zero_multibody_damping,
};

/// Friction coefficient of tyre and ground: 1, dry rubber on asphalt.
pub const FRICTION: f64 = 1.0;

/// Inertia given to a point-mass body or an inertia-less wheel, relative to `mℓ²` or `Ma²`.
pub const TINY_INERTIA: f64 = 1e-9;

/// Half-length of the ground, m: far beyond where any scenario rolls.
const GROUND_HALF_LENGTH: f64 = 1.0e4;

/// The segway's `contact` flavour.
pub const SEGWAY_CONTACT: Flavour = Flavour {
    name: "contact",
    doc: "disk collider on a ground collider, friction 1 (rolling from friction), body on an impulse pin",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(SegwayScene::new(p, s, Joints::Impulse)?)),
};

/// The segway's `coupled` flavour.
pub const SEGWAY_COUPLED: Flavour = Flavour {
    name: "coupled",
    doc: "multibody slider → wheel, body; no-slip x_A = −aα as a DoF coupling",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(SegwayScene::new(p, s, Joints::Multibody)?)),
};

/// The multibody joints of scene B.
#[derive(Debug, Clone, Copy)]
struct Links {
    slider: MultibodyJointHandle,
    wheel: MultibodyJointHandle,
    body: MultibodyJointHandle,
}

/// The segway of exercise 1.7 in Rapier, state `(α, θ, α̇, θ̇)`, torque `u`.
pub struct SegwayScene {
    model: Segway,
    settings: EngineSettings,
    joints: Joints,
    world: PhysicsWorld,
    wheel: RigidBodyHandle,
    body: RigidBodyHandle,
    /// Scene B's joints; `None` in scene A.
    links: Option<Links>,
    wheel_angle: UnwrappedAngle,
    body_angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl SegwayScene {
    pub(crate) fn new(
        params: &Params,
        settings: &EngineSettings,
        joints: Joints,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = SegwayScene {
            model: Segway::from_params(params),
            settings: *settings,
            joints,
            world: PhysicsWorld::default(),
            wheel: RigidBodyHandle::invalid(),
            body: RigidBodyHandle::invalid(),
            links: None,
            wheel_angle: UnwrappedAngle::new(0.0),
            body_angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(&[0.0; 4]);
        Ok(scene)
    }

    fn build(&mut self, x: &[f64]) {
        let Segway {
            M,
            a,
            J_M,
            m,
            J_p,
            l,
            g,
            ..
        } = self.model;
        let (alpha, theta, alphadot, thetadot) = (x[0], x[1], x[2], x[3]);
        let (s, c) = theta.sin_cos();
        let centre = Vector::new(-a * alpha, a);
        let centre_v = Vector::new(-a * alphadot, 0.0);
        let mut world = new_world(&self.settings, Vector::new(0.0, -g));
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let wheel_inertia = J_M.max(TINY_INERTIA * M * a * a);
        let body_inertia = J_p.max(TINY_INERTIA * m * l * l);
        let wheel = world.insert_body(
            compared_body(Pose::new(centre, alpha), M, wheel_inertia)
                .linvel(centre_v)
                .angvel(alphadot),
        );
        let body = world.insert_body(
            compared_body(
                Pose::new(centre + Vector::new(-l * s, l * c), theta),
                m,
                body_inertia,
            )
            .linvel(centre_v + Vector::new(-l * thetadot * c, -l * thetadot * s))
            .angvel(thetadot),
        );
        let pin = RevoluteJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::new(0.0, -l));
        self.links = match self.joints {
            Joints::Impulse => {
                world.insert_collider(
                    ColliderBuilder::cuboid(GROUND_HALF_LENGTH, 1.0)
                        .translation(Vector::new(0.0, -1.0))
                        .friction(FRICTION),
                    Some(ground),
                );
                world.insert_collider(
                    ColliderBuilder::ball(a).density(0.0).friction(FRICTION),
                    Some(wheel),
                );
                world.insert_impulse_joint(wheel, body, pin);
                None
            }
            Joints::Multibody => {
                let slider = world.insert_body(
                    compared_body(Pose::from_translation(centre), 0.0, 0.0).linvel(centre_v),
                );
                let mut insert = |parent, child, joint: GenericJoint| {
                    world
                        .insert_multibody_joint(parent, child, joint)
                        .expect("a tree cannot form a cycle")
                };
                let links = Links {
                    slider: insert(
                        ground,
                        slider,
                        rail().local_anchor1(Vector::new(0.0, a)).into(),
                    ),
                    wheel: insert(slider, wheel, RevoluteJointBuilder::new().into()),
                    body: insert(slider, body, pin.into()),
                };
                zero_multibody_damping(&mut world, links.slider);
                set_dofs(
                    &mut world,
                    &[
                        (links.slider, centre.x, centre_v.x),
                        (links.wheel, alpha, alphadot),
                        (links.body, theta, thetadot),
                    ],
                );
                let link_id = |world: &PhysicsWorld, h| {
                    let (mb, id) = world.multibody_joints.get(h).expect("live joint");
                    (id, free_axis(mb.link(id).expect("live link").joint()))
                };
                let (wheel_id, wheel_axis) = link_id(&world, links.wheel);
                let (slider_id, slider_axis) = link_id(&world, links.slider);
                let (mb, _) = world
                    .multibody_joints
                    .get_mut(links.slider)
                    .expect("live joint");
                // x_A − (−a)·α − 0 = 0: rolling without slipping.
                mb.add_dof_coupling(MultibodyDofCoupling {
                    link1: wheel_id,
                    dof1: 0,
                    axis1: wheel_axis,
                    link2: slider_id,
                    dof2: 0,
                    axis2: slider_axis,
                    coeff: -a,
                    offset: 0.0,
                });
                Some(links)
            }
        };
        self.world = world;
        self.wheel = wheel;
        self.body = body;
        self.wheel_angle = UnwrappedAngle::new(alpha);
        self.body_angle = UnwrappedAngle::new(theta);
        self.audit = Audit::new(&self.settings);
    }
}

impl Stepper for SegwayScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        for (h, torque) in [(self.wheel, u[0]), (self.body, -u[0])] {
            let b = &mut self.world.bodies[h];
            b.reset_torques(false);
            b.add_torque(torque, false);
        }
        self.world.step();
        self.clock.tick();
        if self.links.is_none() {
            let bodies = &self.world.bodies;
            self.wheel_angle
                .follow(bodies[self.wheel].rotation().angle());
            self.body_angle.follow(bodies[self.body].rotation().angle());
        }
        self.audit.observe(&self.world);
        let mut x = [0.0; 4];
        self.state(&mut x);
        analytic::stepper::check_finite(self.time(), &x, Segway::INFO.states)
    }

    fn state(&self, x: &mut [f64]) {
        match self.links {
            Some(links) => {
                (x[0], x[2]) = dof(&self.world, links.wheel);
                (x[1], x[3]) = dof(&self.world, links.body);
            }
            None => {
                x[0] = self.wheel_angle.get();
                x[1] = self.body_angle.get();
                x[2] = self.world.bodies[self.wheel].angvel();
                x[3] = self.world.bodies[self.body].angvel();
            }
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.clock.dt()
    }

    /// The contact point's velocity `v_A,x + a·ω` (zero when rolling without slipping).
    fn constraint_residual(&self) -> Option<f64> {
        let a = self.model.a;
        Some(match self.links {
            Some(links) => {
                let (_, xdot) = dof(&self.world, links.slider);
                let (_, alphadot) = dof(&self.world, links.wheel);
                (xdot + a * alphadot).abs()
            }
            None => {
                let wheel = &self.world.bodies[self.wheel];
                (wheel.linvel().x + a * wheel.angvel()).abs()
            }
        })
    }

    fn residual_unit(&self) -> &'static str {
        "wheel slip |v_A,x + a·α̇|, m/s"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}
