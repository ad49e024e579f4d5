//! The grid of engine settings a front or `tune` runs: dt × substeps × stabilisation ×
//! velocity iterations × flavour, cheapest first by solver work ([`super::cost::work`]).

use analytic::Kind;
use rapier_scenes::{EngineSettings, Flavour};

use crate::error::ScenarioError;
use crate::resolved::Resolved;

use super::cost::work;

/// The settings a front or a tune explores.
#[derive(Clone)]
pub struct Grid {
    pub dts: Vec<f64>,
    pub substeps: Vec<usize>,
    pub stabilization_iterations: Vec<usize>,
    pub pgs_iterations: Vec<usize>,
    pub flavours: Vec<&'static Flavour>,
}

/// Step ladder of the default grid, as multiples of the scenario's `dt`.
pub const LADDER: [f64; 6] = [2.0, 1.0, 0.5, 0.25, 0.125, 0.0625];

/// Step ladder of the modest grid the report runs.
pub const MODEST_LADDER: [f64; 3] = [1.0, 0.5, 0.25];

impl Grid {
    /// `dt·{2, 1, 1/2, 1/4, 1/8, 1/16}` × substeps {1, 2, 4, 8} × stabilisation {0, 1} × the
    /// scenario's velocity iterations × every flavour. A discrete-time system's tick is its
    /// map's, not a setting: it gets the scenario's settings only, in every flavour.
    pub fn default_for(scenario: &Resolved) -> Self {
        if scenario.model.info().kind == Kind::Discrete {
            return Grid::scenario_only(scenario);
        }
        Grid {
            dts: LADDER.iter().map(|k| k * scenario.engine.dt).collect(),
            substeps: vec![1, 2, 4, 8],
            stabilization_iterations: vec![0, 1],
            pgs_iterations: vec![scenario.engine.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// The report's: `dt·{1, 1/2, 1/4}` × substeps {1, 4} × the scenario's iterations × every
    /// flavour (a discrete-time system: the scenario's settings only).
    pub fn modest(scenario: &Resolved) -> Self {
        if scenario.model.info().kind == Kind::Discrete {
            return Grid::scenario_only(scenario);
        }
        Grid {
            dts: MODEST_LADDER
                .iter()
                .map(|k| k * scenario.engine.dt)
                .collect(),
            substeps: vec![1, 4],
            stabilization_iterations: vec![scenario.engine.stabilization_iterations],
            pgs_iterations: vec![scenario.engine.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// The scenario's own settings in every flavour.
    fn scenario_only(scenario: &Resolved) -> Self {
        let e = scenario.engine;
        Grid {
            dts: vec![e.dt],
            substeps: vec![e.substeps],
            stabilization_iterations: vec![e.stabilization_iterations],
            pgs_iterations: vec![e.pgs_iterations],
            flavours: scenario.system.flavours.iter().collect(),
        }
    }

    /// Every setting, cheapest first (ties: larger dt, then the grid's order).
    pub(super) fn settings(&self) -> Vec<(&'static Flavour, EngineSettings)> {
        let mut out = Vec::new();
        for flavour in &self.flavours {
            for &dt in &self.dts {
                for &substeps in &self.substeps {
                    for &stabilization_iterations in &self.stabilization_iterations {
                        for &pgs_iterations in &self.pgs_iterations {
                            out.push((
                                *flavour,
                                EngineSettings {
                                    dt,
                                    substeps,
                                    stabilization_iterations,
                                    pgs_iterations,
                                    ..Default::default()
                                },
                            ));
                        }
                    }
                }
            }
        }
        // A stable sort keeps the grid's order among equals.
        out.sort_by(|a, b| {
            work(&a.1)
                .total_cmp(&work(&b.1))
                .then(b.1.dt.total_cmp(&a.1.dt))
        });
        out
    }

    pub(super) fn check(&self) -> Result<(), ScenarioError> {
        for (field, empty) in [
            ("dt", self.dts.is_empty()),
            ("substeps", self.substeps.is_empty()),
            (
                "stabilization_iterations",
                self.stabilization_iterations.is_empty(),
            ),
            ("pgs_iterations", self.pgs_iterations.is_empty()),
            ("flavour", self.flavours.is_empty()),
        ] {
            if empty {
                return Err(ScenarioError::field(field, "(none)", "give at least one"));
            }
        }
        Ok(())
    }
}
