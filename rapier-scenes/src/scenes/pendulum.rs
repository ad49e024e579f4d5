//! The simple pendulum (exercise 1.4) as a point mass on a revolute joint, and the Hamiltonian
//! pendulum (exercise 1.8) through the same scene.
//!
//! The pivot is a fixed body at the origin; the bob is a dynamic body of mass `m` whose frame
//! is built turning with the rod (rotation `q`, the angle from the downward vertical) at
//! position `ℓ·(sin q, −cos q)`. The joint's anchor on the bob is `(0, ℓ)` in the bob frame.
//! The torque `u` is applied to the bob as a pure torque (a couple has the same moment about
//! the pivot as about the bob).
//!
//! * Impulse flavour: the bob is a free body held by an impulse joint. Rapier treats a zero
//!   angular inertia as *infinite* (the bob would freeze), so the bob gets
//!   `J = 1e-9·mℓ²` about its centre, which changes the model's inertia by one part in 10⁹.
//! * Multibody flavour: the bob is a link of a reduced-coordinate multibody rooted at the
//!   pivot; a point mass (zero inertia) is accepted. The default DoF damping is zeroed.
//!
//! The state is read back from the joint coordinate and velocity (multibody) or from the
//! bob's centre `r` and velocity `v` (impulse): `q` = the unwrapped `atan2(r_x, −r_y)`,
//! `q̇ = (r × v)/|r|²` — the rod's angle and rate. *Not* from the bob's own rotation: a torque
//! on the near-zero-inertia bob spins it relative to the rod within a substep, and the soft
//! joint takes the spin back over the next ones, so the bob's angular velocity is not the
//! rod's. Measured with `xval local pendulum --flavour impulse` (200 states, 4 substeps): with
//! the rotation read back, the one-step error *grew* as dt fell (max 6.3e-3, 2.4e-2, 9.7e-2 at
//! dt = 1/60, 1/240, 1/960; the effective field diverged as dt⁻²); with the centre read
//! back it falls as dt² (5.8e-4, 3.4e-5, 2.0e-6). The constraint residual is
//! `| |bob − pivot| − ℓ |`, the joint's drift.

use analytic::stepper::Clock;
use analytic::systems::{hamilton_pendulum::ThroughMomentum, pendulum::Pendulum};
use analytic::{AuditFlag, Params, StepError, Stepper};
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{
    UnwrappedAngle, compared_body, dof, new_world, set_dof_damping, set_dofs,
    zero_multibody_damping,
};

/// Angular inertia of the impulse-joint bob about its centre, as a fraction of `mℓ²`.
pub const IMPULSE_BOB_INERTIA: f64 = 1e-9;

/// The pendulum's `impulse` flavour.
pub const PENDULUM_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "bob held by an impulse revolute joint (maximal coordinates, J = 1e-9·mℓ²)",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(PendulumScene::new(p, s, Joints::Impulse)?)),
};

/// The pendulum's `multibody` flavour.
pub const PENDULUM_MULTIBODY: Flavour = Flavour {
    name: "multibody",
    doc: "bob as a multibody link (reduced coordinates, damping zeroed)",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(PendulumScene::new(p, s, Joints::Multibody)?)),
};

/// The Hamiltonian pendulum's `impulse` flavour: the pendulum's, through `p = mℓ²q̇`.
pub const HAMILTON_IMPULSE: Flavour = Flavour {
    name: "impulse",
    doc: "the pendulum's impulse scene through p = mℓ²q̇",
    joints: Some(Joints::Impulse),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(hamilton_scene(p, s, Joints::Impulse)?)),
};

/// The Hamiltonian pendulum's `multibody` flavour: the pendulum's, through `p = mℓ²q̇`.
pub const HAMILTON_MULTIBODY: Flavour = Flavour {
    name: "multibody",
    doc: "the pendulum's multibody scene through p = mℓ²q̇",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| Ok(Box::new(hamilton_scene(p, s, Joints::Multibody)?)),
};

/// What acts at the pivot besides the joint: nothing (the book's pendulum), or a viscous
/// friction `−b·q̇` (the damped pendulum, `scenes::damped_pendulum`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pivot {
    /// A frictionless pivot.
    Free,
    /// Friction `b` as the multibody joint's own DoF damping (implicit, backward Euler).
    JointDamping(f64),
    /// Friction `b` as a torque `−b·q̇` on the bob, computed at the start of each step and
    /// held over its substeps.
    Torque(f64),
}

/// The pendulum of exercise 1.4 in Rapier, state `(q, q̇)`, input torque `u`.
pub struct PendulumScene {
    pendulum: Pendulum,
    pivot: Pivot,
    settings: EngineSettings,
    joints: Joints,
    world: PhysicsWorld,
    bob: RigidBodyHandle,
    /// The multibody joint, in the multibody flavour.
    link: Option<MultibodyJointHandle>,
    angle: UnwrappedAngle,
    clock: Clock,
    audit: Audit,
}

impl PendulumScene {
    /// A scene in the pendulum's rest state; [`Stepper::reset`] puts it in any state.
    pub fn new(
        params: &Params,
        settings: &EngineSettings,
        joints: Joints,
    ) -> Result<Self, SceneError> {
        Self::with_pivot(params, settings, joints, Pivot::Free)
    }

    /// A scene with friction `pivot` at the pivot (the damped pendulum); friction as joint
    /// damping needs a multibody joint.
    pub fn with_pivot(
        params: &Params,
        settings: &EngineSettings,
        joints: Joints,
        pivot: Pivot,
    ) -> Result<Self, SceneError> {
        settings.validate()?;
        let pendulum = Pendulum::from_params(params);
        assert!(
            joints == Joints::Multibody || !matches!(pivot, Pivot::JointDamping(_)),
            "joint damping is a multibody joint's"
        );
        let mut scene = PendulumScene {
            pendulum,
            pivot,
            settings: *settings,
            joints,
            world: PhysicsWorld::default(),
            bob: RigidBodyHandle::invalid(),
            link: None,
            angle: UnwrappedAngle::new(0.0),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        scene.build(0.0, 0.0);
        Ok(scene)
    }

    /// Builds the world afresh with the bob at angle `q`, turning at `qdot`.
    fn build(&mut self, q: f64, qdot: f64) {
        let Pendulum { m, l, g } = self.pendulum;
        let mut world = new_world(&self.settings, Vector::new(0.0, -g));
        let pivot = world.insert_body(RigidBodyBuilder::fixed());
        let r = Vector::new(l * q.sin(), -l * q.cos());
        let inertia = match self.joints {
            Joints::Impulse => IMPULSE_BOB_INERTIA * m * l * l,
            Joints::Multibody => 0.0,
        };
        // v = ω × r for a bob at r from the pivot.
        let bob = world.insert_body(
            compared_body(Pose::new(r, q), m, inertia)
                .linvel(Vector::new(-qdot * r.y, qdot * r.x))
                .angvel(qdot),
        );
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::new(0.0, l));
        self.link = match self.joints {
            Joints::Impulse => {
                world.insert_impulse_joint(pivot, bob, joint);
                None
            }
            Joints::Multibody => {
                let h = world
                    .insert_multibody_joint(pivot, bob, joint)
                    .expect("a single link cannot form a cycle");
                zero_multibody_damping(&mut world, h);
                set_dofs(&mut world, &[(h, q, qdot)]);
                if let Pivot::JointDamping(b) = self.pivot {
                    set_dof_damping(&mut world, h, b);
                }
                Some(h)
            }
        };
        self.world = world;
        self.bob = bob;
        self.angle = UnwrappedAngle::new(q);
        self.audit = Audit::new(&self.settings);
        match self.pivot {
            Pivot::Free => {}
            Pivot::JointDamping(b) => self.audit.intends_multibody_damping(b),
            Pivot::Torque(_) => self.audit.uses_explicit_forces(),
        }
    }

    /// The bob's body (for tests and the audit).
    pub fn bob(&self) -> &RigidBody {
        &self.world.bodies[self.bob]
    }
}

impl Stepper for PendulumScene {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(x[0], x[1]);
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let torque = match self.pivot {
            Pivot::Torque(b) => {
                let mut x = [0.0; 2];
                self.state(&mut x);
                u[0] - b * x[1]
            }
            Pivot::Free | Pivot::JointDamping(_) => u[0],
        };
        let bob = &mut self.world.bodies[self.bob];
        bob.reset_torques(false);
        bob.add_torque(torque, false);
        self.world.step();
        self.clock.tick();
        if self.link.is_none() {
            let r = self.world.bodies[self.bob].translation();
            self.angle.follow(r.x.atan2(-r.y));
        }
        self.audit.observe(&self.world);
        let mut x = [0.0; 2];
        self.state(&mut x);
        analytic::stepper::check_finite(
            self.time(),
            &x,
            <Pendulum as analytic::Model<2, 1>>::INFO.states,
        )
    }

    fn state(&self, x: &mut [f64]) {
        match self.link {
            Some(h) => {
                let (q, qdot) = dof(&self.world, h);
                x[0] = q;
                x[1] = qdot;
            }
            None => {
                x[0] = self.angle.get();
                let (r, v) = (self.bob().translation(), self.bob().linvel());
                x[1] = (r.x * v.y - r.y * v.x) / r.length_squared();
            }
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.settings.dt
    }

    fn constraint_residual(&self) -> Option<f64> {
        Some((self.bob().translation().length() - self.pendulum.l).abs())
    }

    fn residual_unit(&self) -> &'static str {
        "| |r| − ℓ |, m"
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}

/// The Hamiltonian pendulum of exercise 1.8, state `(q, p)`: the pendulum scene seen through
/// `p = mℓ²·q̇`.
pub type HamiltonPendulumScene = ThroughMomentum<PendulumScene>;

fn hamilton_scene(
    params: &Params,
    settings: &EngineSettings,
    joints: Joints,
) -> Result<HamiltonPendulumScene, SceneError> {
    Ok(ThroughMomentum::new(
        params,
        PendulumScene::new(params, settings, joints)?,
    ))
}
