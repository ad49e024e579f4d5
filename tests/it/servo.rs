//! The servomotors of section 1.3, end to end.

use compare::Verdict;

use crate::support::{BAND, assert_band, run_default, run_study, xval_json};

fn f(system: &str, variant: &str, state: &str, input: &str) -> Vec<f64> {
    let v = xval_json(&[
        "eval",
        system,
        "--state",
        state,
        "--input",
        input,
        "--param",
        "J=0.02",
        "--param",
        "alpha=0.1",
        "--param",
        "k=3",
        "--variant",
        variant,
        "--json",
    ]);
    serde_json::from_value(v["f"].clone()).unwrap()
}

#[test]
fn eval_gives_the_hand_computed_loops() {
    // J = 0.02, α = 0.1, k = 3, x = 0.5, ẋ = −2, w = 1.5.
    // position:  (3·(1.5 − 0.5) + 0.2)/0.02 = 160;   printed sign: (−3 + 0.2)/0.02 = −140
    // velocity:  (3·(1.5 + 2) + 0.2)/0.02 = 535;     printed sign: (−10.5 + 0.2)/0.02 = −515
    // acceleration: (3·1.5 + 0.2)/(0.02 + 3);        printed sign: (−4.5 + 0.2)/(0.02 − 3)
    let cases = [
        ("servo-position", 160.0, -140.0),
        ("servo-velocity", 535.0, -515.0),
        ("servo-acceleration", 4.7 / 3.02, -4.3 / -2.98),
    ];
    for (system, stable, printed) in cases {
        let a = f(system, "negative-feedback", "0.5,-2", "1.5");
        let b = f(system, "as-printed", "0.5,-2", "1.5");
        assert_eq!(a[0], -2.0);
        assert!(
            (a[1] - stable).abs() < 1e-12 * stable.abs(),
            "{system}: {a:?}"
        );
        assert!(
            (b[1] - printed).abs() < 1e-12 * printed.abs(),
            "{system}: {b:?}"
        );
    }
}

#[test]
fn the_printed_sign_runs_away_and_the_stable_one_does_not() {
    // From rest at the setpoint's foot, the printed position law pushes x away from w = 1.
    for (variant, diverges) in [("negative-feedback", false), ("as-printed", true)] {
        let r = run_default("servo-position", None, |s| {
            s.variant = Some(variant.into());
            s.initial_state = vec![0.0, 0.0];
            s.input = vec![analytic::Signal::Constant { value: 1.0 }];
            s.horizon = 5.0;
        });
        // The engine realises the stable law: against the printed model it parts at once.
        let apart = r.metrics.engine.error.max > 1.0 || r.verdict == Verdict::Diverged;
        assert_eq!(
            apart, diverges,
            "{variant}: {:e}",
            r.metrics.engine.error.max
        );
    }
}

#[test]
fn default_scenarios_keep_their_measured_errors() {
    // Measured with `xval run <system> --flavour motor`; within `BAND` either way.
    for (system, measured) in [
        ("servo-position", 5.936e-2),
        ("servo-velocity", 2.782e-2),
        ("servo-acceleration", 6.59e-3),
    ] {
        let r = run_default(system, None, |_| {});
        assert_eq!(r.band_verdict, Verdict::Pass, "{system}");
        let e = r.metrics.engine.error.max;
        assert_band(system, e, measured, BAND);
    }
}

#[test]
fn the_sampled_acceleration_loop_diverges_above_k_equal_j() {
    let r = run_default("servo-acceleration", Some("sampled"), |_| {});
    // Measured: diverged at t = 0.071 s (k = 10·J).
    assert_eq!(r.verdict, Verdict::Diverged);
    assert!(r.divergence.unwrap().t < 1.0);
}

#[test]
fn gain_sweeps_show_the_error_falling_as_one_over_k() {
    // Measured slopes (full report): position −1.00, velocity −0.98, acceleration −0.99;
    // each study passes when the model's slope is within −1 ± 0.1.
    for id in ["servo-position", "servo-velocity", "servo-acceleration"] {
        let result = run_study(id, "gain-sweep", true);
        assert_eq!(result.pass, Some(true), "{id}: {:?}", result.findings);
        assert!(
            result.findings[0].contains("∝ k^-0.9") || result.findings[0].contains("∝ k^-1.0"),
            "{id}: {}",
            result.findings[0]
        );
    }
}
