//! The bus network (exercise 1.19).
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
use analytic::Model;
use analytic::formulations::event_graph::TimedEventGraph;
use analytic::formulations::event_graph::TokenSimulator;
use analytic::systems::bus_network::BusNetwork;
use rapier_scenes::Flavour;

/// The bus network (exercise 1.19): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::bus_network::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[Study {
        name: "eigenvalue",
        title: discrete::EIGENVALUE,
        run: discrete::eigenvalue,
    }],
    example: "bus-network.toml",
};

/// The bus network's independent formulation.
pub const FLAVOURS: &[Flavour] = &[Flavour {
    name: "petri-net",
    doc: "token game of the timed event graph derived from A (one place and one bus per finite \
          a_ij)",
    joints: None,
    engine: analytic::Engine::Formulation,
    build: |p, s| {
        one_event_per_tick(s)?;
        let bus = BusNetwork::new(p, 0)?;
        let net = TimedEventGraph::from_matrix(bus.matrix())
            .expect("BusNetwork::new refuses a row of ε, the only net without a token game");
        Ok(Box::new(TokenSimulator::new(net)))
    },
}];

/// Bus network (1.19): from x(1) = (0, 0), the book's first crossings, 20 events.
///
/// Measured (`xval run bus-network --json`): error 0 (whole times add exactly); tolerance
/// 1e-9.
pub fn default_scenario() -> Scenario {
    scenario(
        "bus-network",
        &[0.0, 0.0],
        vec![],
        20.0,
        events(),
        Tolerances {
            state: 1e-9,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
