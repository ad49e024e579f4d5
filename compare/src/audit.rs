//! The run-level engine audit: traps that only show in the metrics of a whole run (an energy
//! that drifts steadily instead of oscillating), added to what the scene's own audit saw while
//! stepping (`rapier_scenes::audit`).

use analytic::AuditFlag;

use crate::metrics::Metrics;
use crate::resolved::Resolved;

/// The fraction of ticks at which `|E − E(0)|` reaches a new maximum ([`Drift::monotonicity`](crate::metrics::Drift::monotonicity))
/// above which a drift may be steady. A bounded oscillation sets new maxima only in its first
/// swings, a steady drift all along. Measured with `xval run pendulum --flavour F --json`:
/// multibody (bounded) 0.018 over 20 s; impulse (drifting) 0.20 over 20 s, 0.23 over 2 s.
/// Over one swing a bounded oscillation scores high too (multibody, 2 s: 0.16), hence
/// [`GROWING`].
pub const STEADY_DRIFT: f64 = 0.05;

/// A steady drift keeps growing in the second half of the run: `max / first_half_max` at
/// least this. Measured (same commands): multibody 1.0000 (20 s) and 1.0005 (2 s); impulse
/// 1.86 (20 s) and 1.57 (2 s).
pub const GROWING: f64 = 1.25;

/// The scene's flag that says it applies state-dependent forces as user forces.
const EXPLICIT_FORCES: &str = "explicit-force-substeps";

/// The scene's flags, with the run-level ones appended.
pub fn review(mut flags: Vec<AuditFlag>, metrics: &Metrics, scenario: &Resolved) -> Vec<AuditFlag> {
    let Some(drift) = metrics.engine.energy_drift else {
        return flags;
    };
    // Never muted by the reference's own drift: a model that does not conserve its energy
    // makes that rise, and is a finding of the agreement verdict (issue 12 §1a), not a reason
    // to hide the engine's drift.
    let steady = drift.monotonicity >= STEADY_DRIFT && drift.max >= GROWING * drift.first_half_max;
    if !steady {
        return flags;
    }
    let direction = if drift.signed_final > 0.0 {
        "gained"
    } else {
        "lost"
    };
    let saw = format!(
        "energy {direction} steadily: |E − E(0)|/scale reached {:.3e} (final {:+.3e}), {:.2}× its \
         first-half maximum, with a new maximum at {:.1} % of ticks (a bounded oscillation \
         stops growing after its first swings)",
        drift.max,
        drift.signed_final,
        drift.max / drift.first_half_max,
        100.0 * drift.monotonicity
    );
    let explicit = flags.iter().any(|f| f.code == EXPLICIT_FORCES);
    flags.push(if explicit && drift.signed_final > 0.0 {
        AuditFlag {
            code: "explicit-force-energy-gain",
            saw: format!(
                "{saw}, with state-dependent user forces held over {} substeps",
                scenario.engine.substeps
            ),
            fix: "make the spring a joint motor (implicit: motor_position(target, k, c)), or \
                  use substeps = 1 with a smaller dt",
        }
    } else {
        AuditFlag {
            code: "energy-drift",
            saw,
            fix: "a symplectic setting keeps the energy error bounded: multibody joints, or \
                  num_internal_stabilization_iterations = 0 for impulse joints; otherwise a \
                  smaller dt (the drift is first order in dt/substeps)",
        }
    });
    flags
}
