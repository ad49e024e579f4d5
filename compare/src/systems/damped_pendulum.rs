//! The damped pendulum: the pendulum of exercise 1.4 with viscous friction at the pivot (not
//! in the seed chapter; added by CONTRIBUTING.md's checklist).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use analytic::Signal;
use rapier_scenes::scenes::damped_pendulum as scene;
use rapier_scenes::{EngineSettings, Flavour};

use super::toolkit::scenario;
use crate::scenario::{Scenario, Tolerances};
use crate::system::System;

/// The damped pendulum: model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::damped_pendulum::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[],
    example: "damped-pendulum.toml",
};

/// Its second formulations, engine by engine; the first is the default.
pub const FLAVOURS: &[Flavour] = &[
    // Rapier
    scene::DAMPED_PENDULUM_JOINT_DAMPING,
    scene::DAMPED_PENDULUM_EXPLICIT_TORQUE,
];

/// Swinging from 0.5 rad for 20 s, free, at Rapier's default settings (dt = 1/60 s, 4
/// substeps): the swing decays as `exp(−b·t/(2mℓ²))`, by e² over the run.
///
/// Tolerance ≥ 3× what was measured (`xval run damped-pendulum --flavour F`): state error
/// 3.6e-3 (joint-damping, in q̇) and 1.5e-2 (explicit-torque, in q̇: the torque held over the
/// step). The scene without friction (`--scene-param b=0`) misses by 1.39, one with b 10 % low
/// (`b=0.18`) by 6.1e-2: both disagree. No energy tolerance: the model exposes no energy (its
/// `E_m` is dissipated, see `analytic::systems::damped_pendulum`).
pub fn default_scenario() -> Scenario {
    scenario(
        "damped-pendulum",
        &[0.5, 0.0],
        vec![Signal::Zero],
        20.0,
        EngineSettings::default(),
        Tolerances {
            state: 0.05,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
