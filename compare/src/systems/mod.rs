//! Default scenarios and studies of the systems, one file per group of the chapter.

use analytic::{Signal, Tolerance};
use rapier_scenes::EngineSettings;

use crate::scenario::{Scenario, Tolerances};

pub mod beyond_rigid;
pub mod cart_pole;
pub mod linear;
pub mod pendulum;
pub mod segway;
pub mod servo;
pub mod toolkit;

/// A default scenario with the reference at its tight tolerance.
pub fn scenario(
    system: &str,
    initial_state: &[f64],
    input: Vec<Signal>,
    horizon: f64,
    engine: EngineSettings,
    tolerances: Tolerances,
) -> Scenario {
    Scenario {
        system: system.to_string(),
        variant: None,
        flavour: None,
        params: Vec::new(),
        model_params: Vec::new(),
        scene_params: Vec::new(),
        initial_state: initial_state.to_vec(),
        input,
        horizon,
        engine,
        tolerances,
        reference: Tolerance::TIGHT,
    }
}
pub mod vehicles;
