//! Helpers every scene needs: a world with the scenario's settings, reading and writing the
//! coordinates of 1-DoF multibody joints, and unwrapping body angles.

use rapier2d_f64::prelude::*;

pub use analytic::engine::UnwrappedAngle;
pub use analytic::stepper::Clock;

use crate::settings::EngineSettings;

/// An empty world with `gravity` and the integration parameters of `settings`.
pub fn new_world(settings: &EngineSettings, gravity: Vector) -> PhysicsWorld {
    PhysicsWorld {
        gravity,
        integration_parameters: crate::settings::integration_parameters(settings),
        ..Default::default()
    }
}

/// A dynamic body as every compared body must be: never asleep, never angle-clamped
/// (Rapier caps rotation at π/4 per step unless told otherwise), with the given mass
/// properties and no collider-derived mass.
pub fn compared_body(pose: Pose, mass: f64, inertia: f64) -> RigidBodyBuilder {
    compared_body_with(pose, MassProperties::new(Vector::ZERO, mass, inertia))
}

/// [`compared_body`] with a centre of mass off the body's origin (`props` in the body's frame;
/// Rapier's linear velocity is then the centre of mass's).
pub fn compared_body_with(pose: Pose, props: MassProperties) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(pose)
        .additional_mass_properties(props)
        .can_sleep(false)
        .allow_fast_rotation(true)
}

/// Computes the mass properties of every body now: Rapier does it at the first step, so a
/// body just inserted has zero inverse mass, and impulses applied before that step (a scene's
/// grip, see [`crate::grip`]) would do nothing.
pub fn ready_mass_properties(world: &mut PhysicsWorld) {
    let PhysicsWorld {
        bodies, colliders, ..
    } = world;
    for (_, body) in bodies.iter_mut() {
        body.recompute_mass_properties_from_colliders(colliders);
    }
}

/// The index, in a joint's spatial coordinates, of the one free axis of a 1-DoF joint (the
/// `axis` of a [`MultibodyDofCoupling`]).
pub fn free_axis(joint: &MultibodyJoint) -> usize {
    let locked = joint.data.locked_axes.bits();
    (0..3)
        .find(|i| locked & (1 << i) == 0)
        .expect("a 1-DoF joint has one free axis")
}

/// Generalised position and velocity of the 1-DoF multibody joint `h`.
///
/// Read these, not the link's rigid body: after a step the body's velocity is that of the
/// last-but-one substep (measured: −0.0147 instead of −0.0196 rad/s after one step of a
/// pendulum at rest at 0.5 rad, dt = 1/240).
pub fn dof(world: &PhysicsWorld, h: MultibodyJointHandle) -> (f64, f64) {
    let (mb, link_id) = world
        .multibody_joints
        .get(h)
        .expect("scene joints are never removed");
    let link = mb.link(link_id).expect("link of a live joint");
    let q = link.joint().coords()[free_axis(link.joint())];
    (q, mb.joint_velocity(link)[0])
}

/// Sets the generalised position and velocity of 1-DoF multibody joints, then moves the
/// rigid bodies to match (a multibody link's pose comes from its joint coordinates; setting
/// the body pose alone is overwritten at the next step).
pub fn set_dofs(world: &mut PhysicsWorld, dofs: &[(MultibodyJointHandle, f64, f64)]) {
    for &(h, q, qdot) in dofs {
        let (mb, link_id) = world
            .multibody_joints
            .get_mut(h)
            .expect("scene joints are never removed");
        let link = mb.link(link_id).expect("link of a live joint");
        let axis = free_axis(link.joint());
        let current = link.joint().coords()[axis];
        let start = link.assembly_id();
        let mut displacement = vec![0.0; mb.ndofs()];
        displacement[start] = q - current;
        mb.apply_displacements(&displacement);
        mb.generalized_velocity_mut()[start] = qdot;
    }
    let indices: Vec<_> = dofs
        .iter()
        .filter_map(|&(h, ..)| world.multibody_joints.get(h).map(|_| h))
        .collect();
    for h in indices {
        let (mb, _) = world
            .multibody_joints
            .get_mut(h)
            .expect("scene joints are never removed");
        mb.forward_kinematics(&world.bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, true);
    }
}

/// Sets all damping of the multibody holding `h` to zero: Rapier gives every free DoF a
/// default damping of 0.1, which costs a pendulum ~10 % of its energy in 20 s.
pub fn zero_multibody_damping(world: &mut PhysicsWorld, h: MultibodyJointHandle) {
    if let Some((mb, _)) = world.multibody_joints.get_mut(h) {
        mb.damping_mut().fill(0.0);
    }
}

/// A prismatic joint along the world x axis, anchored at the first body's origin and at the
/// second body's centre: a carriage on a horizontal rail, whose joint coordinate is its `x`.
pub fn rail() -> PrismaticJointBuilder {
    PrismaticJointBuilder::new(Vector::X)
        .local_anchor1(Vector::ZERO)
        .local_anchor2(Vector::ZERO)
}

/// Sets the damping of the 1-DoF multibody joint `h` (a viscous generalised force `−d·q̇`,
/// integrated by backward Euler).
///
/// Call it after [`set_dofs`]: until the multibody's root is settled (which `set_dofs` does), its
/// damping vector still holds the root's free DoFs in front, and Rapier drops them — with
/// whatever was written there — when it settles (measured: a damping written at index 0 before
/// `set_dofs` was gone after it).
pub fn set_dof_damping(world: &mut PhysicsWorld, h: MultibodyJointHandle, damping: f64) {
    let (mb, link_id) = world
        .multibody_joints
        .get_mut(h)
        .expect("scene joints are never removed");
    let start = mb
        .link(link_id)
        .expect("link of a live joint")
        .assembly_id();
    mb.damping_mut()[start] = damping;
}
