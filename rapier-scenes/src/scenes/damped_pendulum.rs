//! The damped pendulum (the pendulum of exercise 1.4 with viscous friction `b` at the pivot,
//! `analytic::systems::damped_pendulum`) as the pendulum's multibody scene with the friction
//! made two ways:
//!
//! * `joint-damping`: the multibody joint's own DoF damping `b`. Rapier 0.36 applies it as the
//!   generalised force `−d·q̇` on the joint coordinate (`Multibody::update_acceleration`:
//!   `accelerations −= damping ∘ velocities`) made implicit by adding `dt·d` to the mass
//!   matrix's diagonal (`update_inertias`: "a velocity-proportional force made implicit"),
//!   which is a linear viscous damper on the relative velocity, integrated by backward Euler.
//!   The impulse joint's motor with zero target velocity is not: its damping sets a soft
//!   velocity constraint (`MotorModel::combine_coefficients`: `cfm = 1/(dt²·k + dt·d)`, scaled
//!   by the effective mass in the default acceleration-based model) solved by the PGS
//!   iterations, so the torque it makes is not `−b·q̇`.
//! * `explicit-torque`: the joint undamped, and the torque `−b·q̇` added to `u` on the bob,
//!   computed from the state at the start of each step and held over its substeps (the audit's
//!   `explicit-force-substeps`).

use analytic::{Params, Stepper};

use crate::error::SceneError;
use crate::flavour::Flavour;
use crate::scenes::pendulum::{PendulumScene, Pivot};
use crate::settings::{EngineSettings, Joints};

/// The pendulum's multibody scene with friction `b` (the parameter) made as `pivot`.
fn scene(
    p: &Params,
    s: &EngineSettings,
    pivot: fn(f64) -> Pivot,
) -> Result<Box<dyn Stepper>, SceneError> {
    let scene = PendulumScene::with_pivot(p, s, Joints::Multibody, pivot(p.get("b")))?;
    Ok(Box::new(scene))
}

/// The damped pendulum's `joint-damping` flavour.
pub const DAMPED_PENDULUM_JOINT_DAMPING: Flavour = Flavour {
    name: "joint-damping",
    doc: "bob as a multibody link whose DoF damping is b (implicit −b·q̇ on the joint)",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene(p, s, Pivot::JointDamping),
};

/// The damped pendulum's `explicit-torque` flavour.
pub const DAMPED_PENDULUM_EXPLICIT_TORQUE: Flavour = Flavour {
    name: "explicit-torque",
    doc: "bob as an undamped multibody link; torque −b·q̇ from the step's start held over it",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: |p, s| scene(p, s, Pivot::Torque),
};
