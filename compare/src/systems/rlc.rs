//! The RLC circuit (exercise 1.15).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::toolkit::scenario;
use super::toolkit::stepping;
use crate::run::SAME_CLASS;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::system::System;
use analytic::FixedStep;
use analytic::Signal;
use analytic::formulations::kirchhoff::KirchhoffRlc;
use analytic::systems::rlc::Rlc;
use rapier_scenes::Flavour;

/// The RLC circuit (exercise 1.15): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::rlc::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[],
    example: "rlc.toml",
};

/// The RLC circuit's independent formulation.
pub const FLAVOURS: &[Flavour] = &[Flavour {
    name: "kirchhoff",
    doc: "the two mesh equations and the node equation as they stand, a linear solve for i₁ per \
          evaluation; same-class integrator",
    joints: None,
    engine: analytic::Engine::Formulation,
    build: |p, s| {
        s.validate()?;
        let raw = KirchhoffRlc(Rlc::from_params(p));
        Ok(Box::new(FixedStep::new(raw, SAME_CLASS, s.dt, s.substeps)))
    },
}];

/// RLC circuit (1.15): from rest, a ±1 V square wave of period 0.2 s; 0.5 s at dt = 1 ms, 10
/// substeps (the 14 Hz ringing takes 700 substeps a period).
///
/// Measured (`xval run rlc --json`): state error 7.7e-3 (in V; explicit Euler at 0.1 ms);
/// tolerance 0.025. `engine vs sie` (the formulations' disagreement) 3.3e-16.
pub fn default_scenario() -> Scenario {
    scenario(
        "rlc",
        &[0.0, 0.0],
        vec![Signal::Square {
            amplitude: 1.0,
            period: 0.2,
            duty: 0.5,
            offset: 0.0,
        }],
        0.5,
        stepping(1e-3, 10),
        Tolerances {
            state: 0.025,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
