//! The integrator (exercise 1.1), the second-order system (1.2) and the mass-spring system
//! (1.3), end to end.

use analytic::{Signal, checks};
use compare::Verdict;

use crate::support::{BAND, assert_band, model, run_default, run_study, xval, xval_json};

/// The engine's max state error in the default scenario of `system` with `flavour`.
fn default_error(system: &str, flavour: &str) -> f64 {
    let r = run_default(system, Some(flavour), |_| {});
    assert_eq!(
        r.band_verdict,
        Verdict::Pass,
        "{system}/{flavour}: {:?}",
        r.band_failures
    );
    r.metrics.engine.error.max
}

#[test]
fn eval_gives_the_hand_computed_derivatives() {
    let v = xval_json(&[
        "eval",
        "integrator",
        "--state",
        "3",
        "--input",
        "-0.25",
        "--json",
    ]);
    assert_eq!(v["f"], serde_json::json!([-0.25]));
    assert_eq!(v["y"], serde_json::json!([3.0]));
    // ÿ = −a₁ẏ − a₀y + bu = −0.5·(−1) − 3·0.5 + 2·1.5 = 0.5 − 1.5 + 3 = 2
    for variant in ["as-printed", "matrix"] {
        let v = xval_json(&[
            "eval",
            "second-order",
            "--state",
            "0.5,-1",
            "--input",
            "1.5",
            "--param",
            "a0=3",
            "--param",
            "a1=0.5",
            "--param",
            "b=2",
            "--variant",
            variant,
            "--json",
        ]);
        assert_eq!(v["f"][0], -1.0);
        assert!(
            (v["f"][1].as_f64().unwrap() - 2.0).abs() < 1e-15,
            "{variant}: {v}"
        );
    }
    // m₁q̈₁ = −k₁q₁ − αq̇₁ + k₂(q₂ − q₁) = −10·0.1 − 0.3·0.5 + 4·(−0.3) = −2.35, m₁ = 2;
    // m₂q̈₂ = u − αq̇₂ − k₂(q₂ − q₁) = 1.5 + 0.3 + 1.2 = 3, m₂ = 0.5.
    let v = xval_json(&[
        "eval",
        "mass-spring",
        "--state",
        "0.1,-0.2,0.5,-1",
        "--input",
        "1.5",
        "--param",
        "m1=2",
        "--param",
        "m2=0.5",
        "--param",
        "k1=10",
        "--param",
        "k2=4",
        "--param",
        "alpha=0.3",
        "--json",
    ]);
    let f: Vec<f64> = serde_json::from_value(v["f"].clone()).unwrap();
    assert_eq!((f[0], f[1]), (0.5, -1.0));
    assert!(
        (f[2] + 1.175).abs() < 1e-14 && (f[3] - 6.0).abs() < 1e-14,
        "{f:?}"
    );
    assert_eq!(v["y"], serde_json::json!([0.1]));
}

#[test]
fn the_book_says_linear_and_superposition_agrees() {
    for id in ["integrator", "second-order", "mass-spring"] {
        let l = checks::superposition(model(id, &[]).as_ref(), 500, 11);
        assert_eq!(l.book_says, Some(true), "{id}");
        assert!(l.linear, "{id}: residual {:e}", l.worst_residual);
        // Measured: 0, 1.8e-15, 4.5e-15 (`xval report`).
        assert!(l.worst_residual < 1e-13, "{id}: {:e}", l.worst_residual);
    }
}

#[test]
fn printed_component_and_matrix_forms_agree() {
    for id in ["second-order", "mass-spring"] {
        let spec = compare::registry::model(id).unwrap();
        let params = analytic::Params::defaults(spec.info);
        let d = checks::derivations(spec, &params, 500, 5);
        assert_eq!(d.len(), 1, "{id}");
        assert!(d[0].agrees, "{id}: {:?}", d[0].disagreements);
    }
}

#[test]
fn default_scenarios_keep_their_measured_errors() {
    // Measured with `xval run <system> --flavour <flavour>` (max state error over the horizon);
    // each must stay within `BAND` either way (the runs are deterministic: the margin is for
    // other FPUs and the quoted digits; a shrinking error is a regression too).
    for (system, flavour, measured) in [
        ("integrator", "kinematic", 2.8e-15),
        ("integrator", "velocity-motor", 1.0e-3),
        ("second-order", "explicit-forces", 1.863e-1),
        ("second-order", "motor-spring", 1.151e-1),
        ("second-order", "multibody-spring", 1.151e-1),
        ("mass-spring", "explicit-forces", 5.473e-1),
        ("mass-spring", "motor-spring", 2.506e-1),
        ("mass-spring", "linear-damping", 5.437e-1),
    ] {
        let e = default_error(system, flavour);
        assert_band(&format!("{system}/{flavour}"), e, measured, BAND);
    }
}

#[test]
fn the_kinematic_integrator_is_exact() {
    // A kinematic body moved by its velocity is ẋ = u under the held input: round-off only.
    assert!(default_error("integrator", "kinematic") < 1e-12);
}

#[test]
fn multibody_damping_is_applied() {
    // A pure damper from 1 m/s: ẏ = e^(−a₁t). Regression: damping written before the multibody
    // settled its root was silently dropped (ẏ stayed 1; error 0.865 after 5 s).
    let r = run_default("second-order", Some("multibody-spring"), |s| {
        s.params = vec![("a0".into(), 0.0)];
        s.initial_state = vec![0.0, 1.0];
        s.input = vec![Signal::Zero];
        s.horizon = 5.0;
    });
    // Measured: 7.7e-4 (backward Euler's damping at h = 1/240).
    assert!(
        r.metrics.engine.error.max < 2e-3,
        "{:e}",
        r.metrics.engine.error.max
    );
    assert!(r.audit.is_empty(), "{:?}", r.audit);
}

#[test]
fn frictionless_motor_springs_do_not_lock_the_carriage() {
    // Regression: a motor with zero stiffness and zero damping is a rigid lock in Rapier; with
    // α = 0 carriage 2 was frozen (error 4.38 in 5 s). Measured now: 3.9e-1 in 5 s.
    let r = run_default("mass-spring", Some("motor-spring"), |s| {
        s.params = vec![("alpha".into(), 0.0)];
        s.input = vec![Signal::Zero];
        s.horizon = 5.0;
    });
    assert!(
        r.metrics.engine.error.max < 0.6,
        "{:e}",
        r.metrics.engine.error.max
    );
}

#[test]
fn explicit_springs_gain_energy_and_implicit_ones_lose_it() {
    for system in ["second-order", "mass-spring"] {
        let result = run_study(system, "energy-by-realisation", true);
        assert_eq!(result.pass, Some(true), "{system}: {:?}", result.findings);
    }
}

#[test]
fn implicit_springs_refuse_negative_coefficients() {
    let out = xval(&[
        "run",
        "second-order",
        "--flavour",
        "motor-spring",
        "--param",
        "a0=-1",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("a0") && stderr.contains("-1"), "{stderr}");
    // The explicit form takes any sign (the book's ODE does).
    let out = xval(&[
        "run",
        "second-order",
        "--flavour",
        "explicit-forces",
        "--param",
        "a0=-1",
        "--t-end",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn the_reference_keeps_the_undamped_energy() {
    // Measured (`xval run <system> --param <damping>=0 --input-signal zero`): max drift 4.7e-15
    // (second-order) and 3.2e-15 (mass-spring) of the energy scale.
    for (system, damping) in [("second-order", "a1"), ("mass-spring", "alpha")] {
        let r = run_default(system, None, |s| {
            s.params = vec![(damping.into(), 0.0)];
            s.input = vec![Signal::Zero];
        });
        let drift = r.metrics.reference_energy_drift.unwrap().max;
        assert!(drift < 1e-12, "{system}: {drift:e}");
    }
}
