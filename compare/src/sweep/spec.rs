//! What a sweep is asked: the ladder of steps, the sides, the horizon ([`SweepSpec`]), the
//! modest sweep the report runs, and the checks of a spec against its scenario.

use analytic::Method;
use rapier_scenes::Flavour;

use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::scenario::Scenario;

/// The step ladder of the modest default sweep, as multiples of the scenario's `dt`.
pub const MODEST_LADDER: [f64; 5] = [2.0, 1.0, 0.5, 0.25, 0.125];

/// The modest sweep's horizon, as a fraction of the scenario's.
pub const MODEST_HORIZON: f64 = 0.125;

/// The scenario a modest sweep runs (the report's, the baselines'): the same over an eighth of
/// its horizon (at least 16 of its steps, so that the ladder's largest step fits in it).
pub fn modest_base(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    s.horizon = (s.horizon * MODEST_HORIZON)
        .max(16.0 * s.engine.dt)
        .min(s.horizon);
    s
}

/// What to sweep.
#[derive(Clone)]
pub struct SweepSpec {
    /// Tick lengths, s.
    pub dts: Vec<f64>,
    /// Substeps per tick (engine and harness alike).
    pub substeps: Vec<usize>,
    /// Engine flavours.
    pub flavours: Vec<&'static Flavour>,
    /// Harness integrators.
    pub methods: Vec<Method>,
}

impl SweepSpec {
    /// The modest default: `dt·{2, 1, 1/2, 1/4, 1/8}` at the scenario's substeps, every
    /// flavour, every harness method that applies (Störmer–Verlet only to separable models).
    pub fn modest(scenario: &Resolved) -> Self {
        SweepSpec {
            dts: MODEST_LADDER
                .iter()
                .map(|k| k * scenario.engine.dt)
                .collect(),
            substeps: vec![scenario.engine.substeps],
            flavours: scenario.system.flavours.iter().collect(),
            methods: applicable_methods(scenario),
        }
    }
}

/// The harness methods that apply to the scenario's model.
pub fn applicable_methods(scenario: &Resolved) -> Vec<Method> {
    let info = scenario.model.info();
    Method::ALL
        .into_iter()
        .filter(|&m| m != Method::StormerVerlet || info.separable)
        .collect()
}

pub(super) fn check_spec(spec: &SweepSpec, resolved: &Resolved) -> Result<(), ScenarioError> {
    if spec.dts.is_empty() {
        return Err(ScenarioError::field(
            "dt",
            "(none)",
            "give at least one step",
        ));
    }
    if spec.substeps.is_empty() {
        return Err(ScenarioError::field(
            "substeps",
            "(none)",
            "give at least one",
        ));
    }
    if spec.flavours.is_empty() {
        return Err(ScenarioError::field(
            "flavour",
            "(none)",
            "give at least one",
        ));
    }
    for &dt in &spec.dts {
        if !(dt.is_finite() && dt > 0.0 && dt <= resolved.horizon) {
            return Err(ScenarioError::field(
                "dt",
                dt,
                format!(
                    "must be > 0 and at most the horizon ({} s)",
                    analytic::Num(resolved.horizon)
                ),
            ));
        }
    }
    if let Some(&0) = spec.substeps.iter().find(|&&n| n == 0) {
        return Err(ScenarioError::field("substeps", 0, "must be >= 1"));
    }
    Ok(())
}
