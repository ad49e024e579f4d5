//! The cart-pole (exercise 1.5), its kinematic model and the high-gain loop (1.6), end to end.

use analytic::{Params, checks};
use compare::Verdict;

use crate::support::{BAND, assert_band, number, run_default, run_study, xval_json};

fn eval(system: &str, state: &str, input: &str) -> Vec<f64> {
    let v = xval_json(&["eval", system, "--state", state, "--input", input, "--json"]);
    serde_json::from_value(v["f"].clone()).unwrap()
}

#[test]
fn eval_gives_the_hand_computed_accelerations() {
    // θ = π/3 (sin = √3/2, cos = ½), θ̇ = 2, u = 3, M = 5, m = ℓ = 1, g = 9.81:
    // M + m·sin²θ = 5.75; ẍ = (−(√3/2)(4 − 9.81/2) + 3)/5.75; θ̈ = ((√3/2)(6·9.81 − 4/2) + 3/2)/5.75.
    let f = eval(
        "cart-pole",
        &format!("0,{},0.5,2", std::f64::consts::FRAC_PI_3),
        "3",
    );
    let s3 = 3f64.sqrt() / 2.0;
    let (xddot, thetaddot) = (
        (-s3 * (4.0 - 9.81 / 2.0) + 3.0) / 5.75,
        (s3 * (6.0 * 9.81 - 2.0) + 1.5) / 5.75,
    );
    assert_eq!((f[0], f[1]), (0.5, 2.0));
    assert!(
        (f[2] - xddot).abs() < 1e-14 && (f[3] - thetaddot).abs() < 1e-13,
        "{f:?}"
    );
    // Kinematic, θ = π/6, a = 2: θ̈ = (9.81·½ + 2·cos(π/6))/1.
    let f = eval(
        "cart-pole-kinematic",
        &format!("0,{},0,0", std::f64::consts::FRAC_PI_6),
        "2",
    );
    assert_eq!(f[2], 2.0);
    assert!((f[3] - (4.905 + 3f64.sqrt())).abs() < 1e-14, "{f:?}");
    // High gain at θ = 0 (upright, at rest): ẍ = K·a/(M + K) = 1000·2/1005.
    let f = eval("cart-pole-high-gain", "0,0,0,0", "2");
    assert!((f[2] - 2000.0 / 1005.0).abs() < 1e-14, "{f:?}");
}

#[test]
fn newton_euler_systems_agree_with_the_closed_forms() {
    for id in ["cart-pole", "cart-pole-high-gain"] {
        let spec = compare::registry::model(id).unwrap();
        let d = checks::derivations(spec, &Params::defaults(spec.info), 1000, 7);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].variant, "newton-euler");
        assert!(d[0].agrees, "{id}: {:?}", d[0].disagreements);
    }
}

#[test]
fn the_reference_keeps_energy_and_momentum() {
    let result = run_study("cart-pole", "invariants", true);
    let reference = &result.rows[0];
    // Measured over 2.5 s: |ΔE| 3.6e-16·mgℓ, |Δp| 1.3e-15 N·s.
    assert!(number(&reference[2]) < 1e-12, "{:?}", reference);
    assert!(number(&reference[4]) < 1e-12, "{:?}", reference);
    // The author's explicit Euler at dt = 0.01 gains energy (measured +3.9e-2·mgℓ in 2.5 s).
    assert_eq!(result.pass, Some(true), "{:?}", result.findings);
}

#[test]
fn default_scenarios_keep_their_measured_errors() {
    // Measured with `xval run <system> --flavour <flavour>`; within `BAND` either way.
    for (system, flavour, measured, energy) in [
        ("cart-pole", "impulse", 4.546e-2, Some(5.623e-3)),
        ("cart-pole", "multibody", 5.621e-3, Some(1.485e-3)),
        ("cart-pole-kinematic", "kinematic-carriage", 6.354e-1, None),
        ("cart-pole-high-gain", "impulse", 5.50e-1, None),
        ("cart-pole-high-gain", "multibody", 1.01e-2, None),
    ] {
        let r = run_default(system, Some(flavour), |_| {});
        assert_eq!(
            r.band_verdict,
            Verdict::Pass,
            "{system}/{flavour}: {:?}",
            r.band_failures
        );
        let e = r.metrics.engine.error.max;
        assert_band(&format!("{system}/{flavour} error"), e, measured, BAND);
        if let Some(measured) = energy {
            let drift = r.metrics.engine.energy_drift.unwrap().max;
            assert_band(&format!("{system}/{flavour} drift"), drift, measured, BAND);
        }
    }
}

#[test]
fn the_kinematic_carriage_moves_exactly_as_imposed() {
    let r = run_default("cart-pole-kinematic", None, |_| {});
    let c = &r.metrics.engine.error.components;
    // x and ẋ of a kinematic carriage at the held a: measured 3.2e-14 m and 2.4e-15 m/s.
    assert!(c[0].max < 1e-12 && c[2].max < 1e-12, "{c:?}");
}

#[test]
fn the_high_gain_loop_becomes_the_kinematic_model() {
    let result = run_study("cart-pole-high-gain", "gain-sweep", true);
    // Measured (full): the models' divergence ∝ K^-0.97; the study passes within −1 ± 0.1.
    assert_eq!(result.pass, Some(true), "{:?}", result.findings);
}

#[test]
fn the_sampled_high_gain_loop_fails() {
    let r = run_default("cart-pole-high-gain", Some("sampled"), |_| {});
    // K = 1000 ≫ M + m: measured max error 7.2e2 (the carriage hits Rapier's speed clamp).
    assert_ne!(r.verdict, Verdict::Pass);
    assert!(r.metrics.engine.error.max > 10.0);
}
