//! The pendulum (exercise 1.4) and the Hamiltonian pendulum (exercise 1.8).

use analytic::Signal;
use rapier_scenes::EngineSettings;

use super::scenario;
use crate::scenario::{Scenario, Tolerances};

/// Swinging from 0.5 rad for 20 s (ten periods) at Rapier's default settings
/// (dt = 1/60 s, 4 substeps), free.
///
/// Tolerances ≥ 3× what was measured (`xval run pendulum --flavour impulse|multibody`): state
/// error 7.2e-2 (impulse, in q̇) and 3.4e-3 (multibody); energy drift 9.0e-3 and 7.9e-4.
pub fn pendulum() -> Scenario {
    scenario(
        "pendulum",
        &[0.5, 0.0],
        vec![Signal::Zero],
        20.0,
        EngineSettings::default(),
        PENDULUM_TOLERANCES,
    )
}

const PENDULUM_TOLERANCES: Tolerances = Tolerances {
    state: 0.25,
    energy: Some(0.03),
    accuracy: crate::accuracy::DEFAULT_TOLERANCE,
};

/// The pendulum's default through `p = mℓ²q̇` (with m = ℓ = 1, p = q̇: same numbers).
pub fn hamilton_pendulum() -> Scenario {
    scenario(
        "hamilton-pendulum",
        &[0.5, 0.0],
        vec![],
        20.0,
        EngineSettings::default(),
        PENDULUM_TOLERANCES,
    )
}
