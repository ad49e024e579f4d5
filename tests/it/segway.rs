//! The segway (exercise 1.7), end to end.

use analytic::{Params, checks};
use compare::Verdict;

use crate::support::{BAND, assert_band, number, run_default, run_study, xval, xval_json};

#[test]
fn eval_gives_the_hand_computed_accelerations() {
    // θ = π/2: cos θ = 0, so α̈ = (μ₃θ̇² + u)/μ₁ and θ̈ = (μ_g − u)/μ₂. With M = 2, a = 0.5,
    // J_M = 0.1, m = 3, J_p = 0.2, ℓ = 0.4, g = 10: μ₁ = 0.1 + 0.25·5 = 1.35,
    // μ₂ = 0.2 + 3·0.16 = 0.68, μ₃ = 0.5·3·0.4 = 0.6, μ_g = 10·0.4·3 = 12; θ̇ = 2, u = 1.5.
    let state = format!("0.3,{},1,2", std::f64::consts::FRAC_PI_2);
    for variant in ["as-printed-alpha-theta", "newton-euler"] {
        let v = xval_json(&[
            "eval",
            "segway",
            "--state",
            &state,
            "--input",
            "1.5",
            "--param",
            "M=2",
            "--param",
            "a=0.5",
            "--param",
            "J_M=0.1",
            "--param",
            "m=3",
            "--param",
            "J_p=0.2",
            "--param",
            "l=0.4",
            "--param",
            "g=10",
            "--variant",
            variant,
            "--json",
        ]);
        let f: Vec<f64> = serde_json::from_value(v["f"].clone()).unwrap();
        assert_eq!((f[0], f[1]), (1.0, 2.0));
        assert!(
            (f[2] - (0.6 * 4.0 + 1.5) / 1.35).abs() < 1e-12,
            "{variant}: {f:?}"
        );
        assert!(
            (f[3] - (12.0 - 1.5) / 0.68).abs() < 1e-12,
            "{variant}: {f:?}"
        );
    }
}

#[test]
fn the_x_form_has_a_typo_in_alphaddot_and_only_there() {
    let spec = compare::registry::model("segway").unwrap();
    let d = checks::derivations(spec, &Params::defaults(spec.info), 1000, 9);
    let by = |name: &str| d.iter().find(|d| d.variant == name).unwrap();
    assert!(
        by("newton-euler").agrees,
        "{:?}",
        by("newton-euler").disagreements
    );
    let x = by("as-printed-x");
    assert!(!x.agrees);
    let components: Vec<_> = x.disagreements.iter().map(|d| d.component).collect();
    assert_eq!(components, ["alphadot"]);
}

#[test]
fn default_scenarios_keep_their_measured_errors() {
    // Measured with `xval run segway --flavour <flavour>`; within `BAND` either way (the
    // coupling's slip is at round-off: a bound, not a band).
    for (flavour, measured, energy, slip) in [
        ("contact", 2.505e-1, 6.680e-3, 1.11e-2),
        ("coupled", 9.541e-1, 1.164e-2, 1e-12),
    ] {
        let r = run_default("segway", Some(flavour), |_| {});
        assert_eq!(
            r.band_verdict,
            Verdict::Pass,
            "{flavour}: {:?}",
            r.band_failures
        );
        let m = &r.metrics.engine;
        assert_band(&format!("{flavour} error"), m.error.max, measured, BAND);
        // The reference keeps the energy (measured 3.7e-15 of mgℓ).
        let reference = r.metrics.reference_energy_drift.unwrap().max;
        assert!(
            reference < 1e-12,
            "{flavour}: reference drift {reference:e}"
        );
        let drift = m.energy_drift.unwrap().max;
        assert_band(&format!("{flavour} drift"), drift, energy, BAND);
        // Wheel slip, m/s: the contact's friction lets it creep; the coupling holds it exactly
        // (measured 2.2e-16).
        let residual = m.constraint_residual_max.unwrap();
        if slip > 1e-12 {
            assert_band(&format!("{flavour} slip"), residual, slip, BAND);
        } else {
            assert!(residual <= slip, "{flavour}: slip {residual:e}");
        }
    }
}

#[test]
fn under_a_torque_the_contact_slips_at_default_settings_and_the_coupling_does_not() {
    let result = run_study("segway", "rolling-under-torque", false);
    let cell = |row: usize, col: usize| number(&result.rows[row][col]);
    // Rows: (contact, coupled) at dt = 1/60, 1/120, 1/240, 1/480. Measured (`xval report`):
    // contact slip 4.39e-1 m/s at dt = 1/60 and 2.4e-3 at dt = 1/240; coupled ≤ 5e-16 and a
    // state error of 1.8e-2 at dt = 1/60 (semi-implicit Euler's: 1.7e-2).
    assert!(cell(0, 2) > 0.1, "contact slip at 1/60: {}", cell(0, 2));
    assert!(cell(4, 2) < 1e-2, "contact slip at 1/240: {}", cell(4, 2));
    for row in [1, 3, 5, 7] {
        assert!(cell(row, 2) < 1e-12, "coupled slip: {}", cell(row, 2));
    }
    assert!(cell(1, 3) < 0.03, "coupled error at 1/60: {}", cell(1, 3));
}

#[test]
fn bad_parameters_exit_2_naming_them() {
    let cases: &[(&str, &str, &str)] = &[
        ("segway", "M=0", "M"),
        ("segway", "a=0", "a"),
        ("segway", "m=-70", "m"),
        ("segway", "l=0", "l"),
        ("segway", "J_M=-0.1", "J_M"),
        ("segway", "J_p=-1", "J_p"),
        ("cart-pole", "M=0", "M"),
        ("cart-pole", "m=-1", "m"),
        ("cart-pole", "l=0", "l"),
        ("cart-pole-kinematic", "l=-1", "l"),
        ("cart-pole-high-gain", "K=0", "K"),
        ("mass-spring", "m1=0", "m1"),
        ("mass-spring", "m2=-1", "m2"),
        ("mass-spring", "k1=0", "k1"),
        ("mass-spring", "alpha=-0.1", "alpha"),
        ("servo-position", "J=0", "J"),
        ("servo-velocity", "k=-1", "k"),
        ("servo-acceleration", "alpha=-1", "alpha"),
    ];
    for (system, param, name) in cases {
        let n = compare::registry::model(system).unwrap().info.n();
        let state = vec!["0"; n].join(",");
        let out = xval(&["eval", system, "--state", &state, "--param", param]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{system} {param}: {stderr}");
        assert!(
            stderr.contains(&format!("parameter {name} ")) && !stderr.contains("panicked"),
            "{system} {param}: {stderr}"
        );
    }
    // The printed acceleration law has no solution at k = J.
    let out = xval(&[
        "eval",
        "servo-acceleration",
        "--state",
        "0,0",
        "--variant",
        "as-printed",
        "--param",
        "k=0.01",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("parameter k") && stderr.contains("J"),
        "{stderr}"
    );
}
