//! Beyond rigid bodies (exercises 1.14–1.19): default scenarios, the independent formulations
//! registered as flavours, and the studies of the DC motor, the RLC circuit, the three
//! containers, the pneumatic cylinder, the Fibonacci farm and the bus network.
//!
//! Two kinds of second formulation:
//!
//! * **co-simulated** (`dc-motor`, `dc-motor-fan`, `pneumatic-cylinder`): a Rapier body on a
//!   joint, the rest of the state advanced in lockstep
//!   ([`rapier_scenes::lockstep`]); the `coupling` studies separate the exchange's error
//!   from the engine's and the integrator's ([`cosim`]);
//! * **independent, no rigid body** (`rlc`, `three-tanks`, `fibonacci`, `bus-network`): the
//!   formulations of [`analytic::formulations`], built here from the parameters. Their build
//!   ignores the Rapier settings but `dt` (and, for the continuous ones, `substeps`: they are
//!   integrated by the same-class method at `dt/substeps`, so `engine vs sie` is the
//!   formulations' disagreement alone). A discrete system's tick is one event: `dt` must be 1.
//!
//! Tolerances are the measured errors × a margin ≥ 3, measured with `xval run <id> --flavour
//! <f> --json` at the default scenario (numbers beside each).

use analytic::formulations::container_network::{ContainerNetwork, NetworkStepper};
use analytic::formulations::event_graph::{TimedEventGraph, TokenSimulator};
use analytic::formulations::fibonacci_recurrence::Recurrence;
use analytic::formulations::kirchhoff::KirchhoffRlc;
use analytic::formulations::rabbit_farm::RabbitFarm;
use analytic::systems::bus_network::BusNetwork;
use analytic::systems::rlc::Rlc;
use analytic::systems::three_tanks::ThreeTanks;
use analytic::{FixedStep, Model, Signal};
use rapier_scenes::{EngineSettings, Flavour, SceneError};

use super::scenario;
use crate::run::SAME_CLASS;
use crate::scenario::{Scenario, Tolerances};

pub mod cosim;
pub mod discrete;
pub mod tanks;

/// The settings of a formulation without an engine: `dt`, `substeps`; the rest unused.
fn stepping(dt: f64, substeps: usize) -> EngineSettings {
    EngineSettings {
        dt,
        substeps,
        ..Default::default()
    }
}

/// One event per tick: the settings of a discrete system.
fn events() -> EngineSettings {
    stepping(1.0, 1)
}

/// Refuses a tick that is not one event (a `dt` or `substeps` other than 1 would be ignored
/// silently otherwise).
fn one_event_per_tick(s: &EngineSettings) -> Result<(), SceneError> {
    s.validate()?;
    if s.dt != 1.0 {
        return Err(SceneError::Setting {
            field: "dt",
            value: analytic::Num(s.dt).to_string(),
            allowed: "must be 1 for a discrete-time system (a tick is one event)",
        });
    }
    if s.substeps != 1 {
        return Err(SceneError::Setting {
            field: "substeps",
            value: s.substeps.to_string(),
            allowed: "must be 1 for a discrete-time system (a tick is one event, not divided)",
        });
    }
    Ok(())
}

/// DC motor (1.14 part 1): from rest, 100 V applied; a 20 N·m load from t = 0.5 s; 1 s at
/// Rapier's defaults (1/60 s, 4 substeps).
///
/// Measured (`xval run dc-motor --flavour impulse|multibody --json`): state error 17.0 for
/// both flavours, in ω (rad/s) at t = 0.033 s: the current rises in L/R = 10 ms, within the
/// first engine step, while the torque is held from the step's start (the `coupling` study);
/// the same-class integrator's is 17.1 (in i). Tolerance 52.
pub fn dc_motor() -> Scenario {
    scenario(
        "dc-motor",
        &[0.0, 0.0],
        vec![
            Signal::Constant { value: 100.0 },
            Signal::Step {
                at: 0.5,
                before: 0.0,
                after: 20.0,
            },
        ],
        1.0,
        EngineSettings::default(),
        Tolerances {
            state: 52.0,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}

/// DC motor driving a fan (1.14 part 2): from rest, 100 V; 1 s at Rapier's defaults.
///
/// Measured (`xval run dc-motor-fan --flavour impulse|multibody --json`): state error 16.7
/// (ω, rad/s, at t = 0.017 s, the current's rise as for `dc-motor`); tolerance 51.
pub fn dc_motor_fan() -> Scenario {
    scenario(
        "dc-motor-fan",
        &[0.0, 0.0],
        vec![Signal::Constant { value: 100.0 }],
        1.0,
        EngineSettings::default(),
        Tolerances {
            state: 51.0,
            energy: None,
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}

/// RLC circuit (1.15): from rest, a ±1 V square wave of period 0.2 s; 0.5 s at dt = 1 ms, 10
/// substeps (the 14 Hz ringing takes 700 substeps a period).
///
/// Measured (`xval run rlc --json`): state error 7.7e-3 (in V; explicit Euler at 0.1 ms);
/// tolerance 0.025. `engine vs sie` (the formulations' disagreement) 3.3e-16.
pub fn rlc() -> Scenario {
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

/// Three containers (1.16): from (1, 0.5, 0.2) m with inflows (0.05, 0.02) m³/s towards the
/// equilibrium (0.709, 0.627, 0.544) m; 300 s at dt = 0.1 s.
///
/// Measured (`xval run three-tanks --json`): state error 4.8e-4 m (explicit Euler at 0.1 s);
/// tolerance 1.5e-3. `engine vs sie` 2.2e-16 (the limiter never engages); volume balance
/// residual 3.2e-13 m³.
pub fn three_tanks() -> Scenario {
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

/// Pneumatic cylinder (1.17): from z = 0.1 m at rest, p = 1 bar, no flow: the piston
/// oscillates on the gas spring; 5 s at dt = 1/240 s, **1 substep** (with Rapier's 4 the held
/// spring and gas forces pump energy in until the piston leaves the domain at 60 Hz; see the
/// `coupling` study).
///
/// Measured (`xval run pneumatic-cylinder --flavour impulse|multibody --json`): state error
/// 1.07e3 (in p, Pa: 1 % of the pressure; z's 1.8e-3 m), energy drift 3.2e-2 J, for both
/// flavours; tolerances 3.5e3 Pa, 0.1 J. The same-class integrator (semi-implicit Euler,
/// coupled) loses p·z and gains 15 J: its p error is 2.9e5 Pa.
pub fn pneumatic_cylinder() -> Scenario {
    scenario(
        "pneumatic-cylinder",
        &[0.1, 0.0, 1e5],
        vec![Signal::Zero],
        5.0,
        stepping(1.0 / 240.0, 1),
        Tolerances {
            state: 3.5e3,
            energy: Some(0.1),
            accuracy: crate::accuracy::DEFAULT_TOLERANCE,
        },
    )
}

/// Fibonacci (1.18): from x(0) = (1, 0), 30 years (the rabbit farm's register holds the
/// 1 346 269 couples of year 30; it is full at year 33).
///
/// Measured (`xval run fibonacci --flavour rabbit-farm|recurrence --json`): error 0 (exact
/// integers); the tolerance 0.5 fails on any wrong count.
pub fn fibonacci() -> Scenario {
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

/// Bus network (1.19): from x(1) = (0, 0), the book's first crossings, 20 events.
///
/// Measured (`xval run bus-network --json`): error 0 (whole times add exactly); tolerance
/// 1e-9.
pub fn bus_network() -> Scenario {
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

/// The RLC circuit's independent formulation.
pub static RLC_FLAVOURS: &[Flavour] = &[Flavour {
    name: "kirchhoff",
    doc: "the two mesh equations and the node equation as they stand, a linear solve for i₁ per \
          evaluation; same-class integrator",
    joints: None,
    build: |p, s| {
        s.validate()?;
        let raw = KirchhoffRlc(Rlc::from_params(p));
        Ok(Box::new(FixedStep::new(raw, SAME_CLASS, s.dt, s.substeps)))
    },
}];

/// The three containers' independent formulation.
pub static THREE_TANKS_FLAVOURS: &[Flavour] = &[Flavour {
    name: "container-network",
    doc: "containers, canals and outlets as data, Torricelli per canal; explicit Euler that never \
          takes more water than a container holds",
    joints: None,
    build: |p, s| {
        s.validate()?;
        let ThreeTanks { a, g } = ThreeTanks::from_params(p);
        let network = ContainerNetwork::three_containers(a, g);
        Ok(Box::new(NetworkStepper::new(network, s.dt, s.substeps)))
    },
}];

/// The Fibonacci system's independent formulations.
pub static FIBONACCI_FLAVOURS: &[Flavour] = &[
    Flavour {
        name: "rabbit-farm",
        doc: "individual couples, newborn then fertile, one newborn per fertile couple a year; \
              exact integers",
        joints: None,
        build: |_, s| {
            one_event_per_tick(s)?;
            Ok(Box::new(RabbitFarm::new()))
        },
    },
    Flavour {
        name: "recurrence",
        doc: "y(k+2) = y(k+1) + y(k) in u64, every addition checked",
        joints: None,
        build: |_, s| {
            one_event_per_tick(s)?;
            Ok(Box::new(Recurrence::new()))
        },
    },
];

/// The bus network's independent formulation.
pub static BUS_NETWORK_FLAVOURS: &[Flavour] = &[Flavour {
    name: "petri-net",
    doc: "token game of the timed event graph derived from A (one place and one bus per finite \
          a_ij)",
    joints: None,
    build: |p, s| {
        one_event_per_tick(s)?;
        let bus = BusNetwork::new(p, 0)?;
        let net = TimedEventGraph::from_matrix(bus.matrix())
            .expect("BusNetwork::new refuses a row of ε, the only net without a token game");
        Ok(Box::new(TokenSimulator::new(net)))
    },
}];
