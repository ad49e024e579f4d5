//! The three containers (exercise 1.16).
//!
//! Its model, flavours, default scenario with tolerances, studies and example file.

use super::studies::tanks;
use super::toolkit::scenario;
use super::toolkit::stepping;
use crate::scenario::Scenario;
use crate::scenario::Tolerances;
use crate::study::Study;
use crate::system::System;
use analytic::Signal;
use analytic::formulations::container_network::ContainerNetwork;
use analytic::formulations::container_network::NetworkStepper;
use analytic::systems::three_tanks::ThreeTanks;
use rapier_scenes::Flavour;

/// The three containers (exercise 1.16): model, flavours, default scenario, studies and example file.
pub const SYSTEM: System = System {
    model: &analytic::systems::three_tanks::SPEC,
    flavours: FLAVOURS,
    default_scenario,
    studies: &[
        Study {
            name: "equilibria",
            title: tanks::EQUILIBRIA,
            run: tanks::equilibria,
        },
        Study {
            name: "order",
            title: tanks::ORDER,
            run: tanks::orders,
        },
    ],
    example: "three-tanks.toml",
};

/// The three containers' independent formulation.
pub const FLAVOURS: &[Flavour] = &[Flavour {
    name: "container-network",
    doc: "containers, canals and outlets as data, Torricelli per canal; explicit Euler that never \
          takes more water than a container holds",
    joints: None,
    engine: analytic::Engine::Formulation,
    build: |p, s| {
        s.validate()?;
        let ThreeTanks { a, g } = ThreeTanks::from_params(p);
        let network = ContainerNetwork::three_containers(a, g);
        Ok(Box::new(NetworkStepper::new(network, s.dt, s.substeps)))
    },
}];

/// Three containers (1.16): from (1, 0.5, 0.2) m with inflows (0.05, 0.02) m³/s towards the
/// equilibrium (0.709, 0.627, 0.544) m; 300 s at dt = 0.1 s.
///
/// Measured (`xval run three-tanks --json`): state error 4.8e-4 m (explicit Euler at 0.1 s);
/// tolerance 1.5e-3. `engine vs sie` 2.2e-16 (the limiter never engages); volume balance
/// residual 3.2e-13 m³.
pub fn default_scenario() -> Scenario {
    scenario(
        "three-tanks",
        &[1.0, 0.5, 0.2],
        vec![
            Signal::Constant { value: 0.05 },
            Signal::Constant { value: 0.02 },
        ],
        300.0,
        stepping(0.1, 1),
        Tolerances {
            state: 1.5e-3,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}
