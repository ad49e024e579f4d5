//! Regression baselines (`tests/baselines/`, refreshed only by `xval baseline --update`): every
//! registered system × scenario × flavour has one, every metric stays in its band — and each
//! family of metric does leave its band when the physics changes.

use std::path::{Path, PathBuf};

use compare::baseline::{self, Baseline, FileStatus, compare, load, measure, scenarios};
use compare::{SYSTEMS, Scenario, registry};

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(baseline::DEFAULT_DIR)
}

#[test]
fn every_system_scenario_and_flavour_has_a_baseline_within_its_bands() {
    let checks = baseline::check(&committed(), None).unwrap();
    let expected: usize = SYSTEMS
        .iter()
        .map(|s| scenarios(s).len() * s.flavours.len())
        .sum();
    assert_eq!(checks.len(), expected);
    assert!(
        checks.iter().all(|c| c.ok()),
        "{}",
        baseline::check_table(&checks)
    );
}

#[test]
fn a_missing_baseline_fails() {
    let empty = std::env::temp_dir().join(format!("xval-no-baselines-{}", std::process::id()));
    let checks = baseline::check(&empty, Some("hamilton-pendulum")).unwrap();
    let flavours = compare::registry::find("hamilton-pendulum")
        .unwrap()
        .flavours
        .len();
    assert_eq!(checks.len(), flavours);
    assert!(checks.iter().all(|c| c.status == FileStatus::Missing));
}

/// Measures the pendulum's default scenario after `mutate` and lists, per flavour, what left
/// the committed baseline: out-of-band metric names, `verdict`, `audit`.
fn changes(mutate: impl Fn(&mut Scenario)) -> Vec<(String, Vec<String>)> {
    let system = registry::find("pendulum").unwrap();
    let mut scenario = (system.default_scenario)();
    mutate(&mut scenario);
    measure(system, "default", &scenario)
        .unwrap()
        .into_iter()
        .map(|now: Baseline| {
            let old = load(&committed().join(now.file_name())).unwrap().unwrap();
            let mut out = Vec::new();
            if let FileStatus::Changed {
                outside,
                verdict,
                audit,
                ..
            } = compare(&old, &now).status
            {
                out.extend(outside.into_iter().map(|m| m.name));
                if verdict.is_some() {
                    out.push("verdict".into());
                }
                if audit.is_some() {
                    out.push("audit".into());
                }
            }
            (now.flavour, out)
        })
        .collect()
}

fn left(changes: &[(String, Vec<String>)], flavour: &str) -> Vec<String> {
    changes
        .iter()
        .find(|(f, _)| f == flavour)
        .map(|(_, c)| c.clone())
        .unwrap()
}

#[test]
fn unchanged_physics_stays_in_every_band() {
    for (flavour, out) in changes(|_| {}) {
        assert!(out.is_empty(), "{flavour}: {out:?}");
    }
}

#[test]
fn a_tenth_of_a_percent_on_g_moves_run_local_and_trust_metrics() {
    let c = changes(|s| s.params = vec![("g".into(), 9.81 * 1.001)]);
    for flavour in ["impulse", "multibody"] {
        let out = left(&c, flavour);
        for family in [
            "run.engine.error.max",
            "local.step.median",
            "run.trust.lambda",
        ] {
            assert!(
                out.iter().any(|m| m == family),
                "{flavour}: {family} not in {out:?}"
            );
        }
    }
}

#[test]
fn a_coarser_step_moves_the_convergence_orders() {
    // The modest ladder is dt × 2 … 1/8: from dt = 1/15 its large steps are pre-asymptotic.
    let c = changes(|s| s.engine.dt = 1.0 / 15.0);
    let out = left(&c, "impulse");
    assert!(
        out.iter()
            .any(|m| m.starts_with("sweep.") && m.ends_with(".order")),
        "{out:?}"
    );
}

#[test]
fn a_lost_audit_flag_and_a_changed_verdict_fail() {
    // Without stabilisation passes the impulse pendulum's energy stops drifting.
    let c = changes(|s| s.engine.stabilization_iterations = 0);
    assert!(left(&c, "impulse").iter().any(|m| m == "audit"), "{c:?}");
    let c = changes(|s| s.tolerances.state = 1e-3);
    assert!(left(&c, "impulse").iter().any(|m| m == "verdict"), "{c:?}");
}
