//! The Fibonacci rabbit farm (exercise 1.18).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::discrete;
use super::toolkit::events;
use super::toolkit::one_event_per_tick;
use super::toolkit::scenario;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::formulations::fibonacci_recurrence::Recurrence;
use analytic::formulations::rabbit_farm::RabbitFarm;
use rapier_scenes::Flavour;

/// The Fibonacci rabbit farm (exercise 1.18): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::fibonacci::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "exactness",
        title: discrete::EXACTNESS,
        run: discrete::exactness,
    }],
    example: "fibonacci.toml",
};

/// The Fibonacci system's independent formulations.
pub const FLAVOURS: &[Flavour] = &[
    Flavour {
        name: "rabbit-farm",
        doc: "individual couples, newborn then fertile, one newborn per fertile couple a year; \
              exact integers",
        joints: None,
        engine: analytic::Engine::Formulation,
        build: |_, s| {
            one_event_per_tick(s)?;
            Ok(Box::new(RabbitFarm::new()))
        },
    },
    Flavour {
        name: "recurrence",
        doc: "y(k+2) = y(k+1) + y(k) in u64, every addition checked",
        joints: None,
        engine: analytic::Engine::Formulation,
        build: |_, s| {
            one_event_per_tick(s)?;
            Ok(Box::new(Recurrence::new()))
        },
    },
];

/// Fibonacci (1.18): from x(0) = (1, 0), 30 years (the rabbit farm's register holds the
/// 1 346 269 couples of year 30; it is full at year 33).
///
/// Measured (`xval run fibonacci --flavour rabbit-farm|recurrence --json`): error 0 (exact
/// integers); the tolerance 0.5 fails on any wrong count.
pub fn default_scenario() -> Scenario {
    scenario(
        "fibonacci",
        &[1.0, 0.0],
        vec![],
        30.0,
        events(),
        Tolerances {
            state: 0.5,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
