//! A co-simulation scene: one Rapier body on a one-degree-of-freedom joint to the ground (a
//! rotor on a revolute joint, a piston on a prismatic one), driven by a model whose other
//! state components the harness advances in lockstep, one exchange per engine step.
//!
//! The exchange is [`analytic::cosim::exchange`] — the one the analytic twin
//! [`analytic::cosim::Lockstep`] runs with semi-implicit Euler in place of the engine — so
//! `scene − lockstep` is what Rapier does beyond its class, and nothing else (see the module
//! doc of [`analytic::cosim`]): the held generalised force is applied as a user torque or
//! force for the step, Rapier steps, the mechanical coordinates are read back (from the
//! joint coordinates for a multibody), and the model advances the rest.
//!
//! * Impulse flavour: a free body held by an impulse joint (maximal coordinates).
//! * Multibody flavour: a link of a reduced-coordinate multibody rooted at the ground, its
//!   default DoF damping zeroed.
//!
//! The rotor turns about its centre: its mass (1 kg) is irrelevant. The piston's rotation is
//! locked by the joint; it gets the rotational inertia of a disc of the piston's mass and a
//! radius of 1 cm, any positive value doing (a zero one is *infinite* for an impulse body).
//! The constraint residual is the joint's drift: the rotor centre's distance from the axis,
//! the piston's distance from its line.

use analytic::cosim::{CoSimulated, Dof, exchange};
use analytic::stepper::Clock;
use analytic::stepper::check_reached;
use analytic::{AuditFlag, Params, StepError, Stepper};
use nalgebra::SVector;
use rapier2d_f64::prelude::*;

use crate::audit::Audit;
use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::settings::{EngineSettings, Joints};
use crate::world::{compared_body, dof, new_world, set_dofs, zero_multibody_damping};

/// Mass of a rotor, kg: its centre is pinned and no force acts on it, so any value does.
const ROTOR_MASS: f64 = 1.0;

/// Radius of gyration given to a piston, m (its rotation is locked by the joint).
const PISTON_GYRATION: f64 = 0.01;

/// The impulse flavour of the co-simulated model `T` (its default variant), with its one-line
/// doc: the body on an impulse joint.
pub const fn impulse<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    doc: &'static str,
) -> Flavour {
    Flavour {
        name: "impulse",
        doc,
        joints: Some(Joints::Impulse),
        engine: analytic::Engine::Rapier,
        build: build::<T, N, M, false>,
    }
}

/// The multibody flavour of the co-simulated model `T` (its default variant), with its
/// one-line doc: the body as a multibody link.
pub const fn multibody<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    doc: &'static str,
) -> Flavour {
    Flavour {
        name: "multibody",
        doc,
        joints: Some(Joints::Multibody),
        engine: analytic::Engine::Rapier,
        build: build::<T, N, M, true>,
    }
}

fn build<T: CoSimulated<N, M>, const N: usize, const M: usize, const MULTIBODY: bool>(
    params: &Params,
    settings: &EngineSettings,
) -> Result<Box<dyn Stepper>, SceneError> {
    let joints = if MULTIBODY {
        Joints::Multibody
    } else {
        Joints::Impulse
    };
    Ok(Box::new(LockstepScene::<T, N, M>::new(
        T::new(params, 0)?,
        settings,
        joints,
    )?))
}

/// A body on a 1-DoF joint, co-simulated with the rest of model `T`'s state.
pub struct LockstepScene<T, const N: usize, const M: usize> {
    model: T,
    settings: EngineSettings,
    joints: Joints,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    /// The multibody joint, in the multibody flavour.
    link: Option<MultibodyJointHandle>,
    /// The book state at the current tick (its mechanical part as last read from the engine).
    x: SVector<f64, N>,
    clock: Clock,
    audit: Audit,
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> LockstepScene<T, N, M> {
    /// A scene of `model` at rest; [`Stepper::reset`] puts it in any state.
    pub fn new(model: T, settings: &EngineSettings, joints: Joints) -> Result<Self, SceneError> {
        settings.validate()?;
        let mut scene = LockstepScene {
            model,
            settings: *settings,
            joints,
            world: PhysicsWorld::default(),
            body: RigidBodyHandle::invalid(),
            link: None,
            x: SVector::zeros(),
            clock: Clock::new(0.0, settings.dt),
            audit: Audit::new(settings),
        };
        let mut x = SVector::zeros();
        if let Some(p) = T::POSITION {
            // A rest state inside every domain (the piston's chamber needs z > 0).
            x[p] = 1.0;
        }
        scene.build(x);
        Ok(scene)
    }

    /// Builds the world afresh with the mechanical part of `x`.
    fn build(&mut self, x: SVector<f64, N>) {
        let mut world = new_world(&self.settings, Vector::ZERO);
        let ground = world.insert_body(RigidBodyBuilder::fixed());
        let q = T::POSITION.map_or(0.0, |p| x[p]);
        let v = x[T::VELOCITY];
        let inertia = self.model.inertia();
        let (body, joint): (RigidBodyBuilder, GenericJoint) = match T::DOF {
            Dof::Rotation => (
                compared_body(Pose::new(Vector::ZERO, q), ROTOR_MASS, inertia).angvel(v),
                RevoluteJointBuilder::new().into(),
            ),
            Dof::Translation => (
                compared_body(
                    Pose::new(Vector::new(q, 0.0), 0.0),
                    inertia,
                    inertia * PISTON_GYRATION * PISTON_GYRATION,
                )
                .linvel(Vector::new(v, 0.0)),
                PrismaticJointBuilder::new(Vector::X).into(),
            ),
        };
        let body = world.insert_body(body);
        self.link = match self.joints {
            Joints::Impulse => {
                world.insert_impulse_joint(ground, body, joint);
                None
            }
            Joints::Multibody => {
                let h = world
                    .insert_multibody_joint(ground, body, joint)
                    .expect("a single link cannot form a cycle");
                zero_multibody_damping(&mut world, h);
                set_dofs(&mut world, &[(h, q, v)]);
                Some(h)
            }
        };
        self.world = world;
        self.body = body;
        self.x = x;
        self.audit = Audit::new(&self.settings);
        self.audit.uses_explicit_forces();
    }

    /// The engine's `(position, velocity)` of the mechanical degree of freedom.
    fn mechanical(&self) -> (f64, f64) {
        read(&self.world, self.body, self.link, T::DOF)
    }
}

/// `(position, velocity)` of the degree of freedom: the joint coordinates of a multibody
/// link, else the body's (its rotation angle is not needed: no book state holds it).
fn read(
    world: &PhysicsWorld,
    body: RigidBodyHandle,
    link: Option<MultibodyJointHandle>,
    kind: Dof,
) -> (f64, f64) {
    if let Some(h) = link {
        return dof(world, h);
    }
    let b = &world.bodies[body];
    match kind {
        Dof::Rotation => (b.rotation().angle(), b.angvel()),
        Dof::Translation => (b.translation().x, b.linvel().x),
    }
}

impl<T: CoSimulated<N, M>, const N: usize, const M: usize> Stepper for LockstepScene<T, N, M> {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.clock = Clock::new(t, self.settings.dt);
        self.build(SVector::from_column_slice(x));
        Ok(())
    }

    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        let u = SVector::from_column_slice(u);
        let (world, body, link) = (&mut self.world, self.body, self.link);
        self.x = exchange(&self.model, &self.x, &u, self.settings.dt, |force| {
            let b = &mut world.bodies[body];
            match T::DOF {
                Dof::Rotation => {
                    b.reset_torques(false);
                    b.add_torque(force, false);
                }
                Dof::Translation => {
                    b.reset_forces(false);
                    b.add_force(Vector::new(force, 0.0), false);
                }
            }
            world.step();
            read(world, body, link, T::DOF)
        });
        self.clock.tick();
        self.audit.observe(&self.world);
        check_reached(&self.model, self.time(), &self.x)
    }

    fn state(&self, x: &mut [f64]) {
        x.copy_from_slice(self.x.as_slice());
        let (q, v) = self.mechanical();
        x[T::VELOCITY] = v;
        if let Some(p) = T::POSITION {
            x[p] = q;
        }
    }

    fn time(&self) -> f64 {
        self.clock.time()
    }

    fn dt(&self) -> f64 {
        self.settings.dt
    }

    fn constraint_residual(&self) -> Option<f64> {
        let b = &self.world.bodies[self.body];
        Some(match T::DOF {
            Dof::Rotation => b.translation().length(),
            Dof::Translation => b.translation().y.abs(),
        })
    }

    fn residual_unit(&self) -> &'static str {
        match T::DOF {
            Dof::Rotation => "rotor centre off the axis, m",
            Dof::Translation => "piston off its line, m",
        }
    }

    fn audit(&self) -> Vec<AuditFlag> {
        self.audit.flags()
    }
}
