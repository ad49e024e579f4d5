//! Convergence studies (`xval sweep`): the fitted orders of the harness integrators and of the
//! engine, with r², on the pendulum of exercise 1.4.

use compare::Scenario;
use compare::sweep::{Convergence, FloorCause, SideKind, SweepSpec, sweep};

use crate::support::xval_json;

/// The pendulum from 0.5 rad over 5 s, dt = 1/15 … 1/15360 s with one substep.
fn pendulum_sweep() -> Vec<Convergence> {
    let mut base = Scenario::default_for("pendulum").unwrap();
    base.horizon = 5.0;
    let mut spec = SweepSpec::modest(&base.resolve().unwrap());
    spec.dts = (0..11).map(|k| 1.0 / (15.0 * 2f64.powi(k))).collect();
    spec.substeps = vec![1];
    sweep(&base, &spec).unwrap().convergence
}

fn side<'a>(c: &'a [Convergence], name: &str) -> &'a Convergence {
    c.iter().find(|c| c.side == name).unwrap()
}

#[test]
fn harness_orders_are_measured_at_their_formal_values() {
    // Measured (`xval sweep pendulum --dt 1/15,…,1/15360 --substeps 1 --t-end 5`): explicit
    // Euler 1.02, semi-implicit Euler 1.01, Störmer–Verlet 2.00, RK4 3.98; r² ≥ 0.9998.
    let c = pendulum_sweep();
    for (name, lo, hi) in [
        ("explicit-euler", 0.95, 1.1),
        ("semi-implicit-euler", 0.95, 1.05),
        ("stormer-verlet", 1.95, 2.05),
        ("rk4", 3.85, 4.1),
    ] {
        let fit = side(&c, name).fit.unwrap();
        assert!(
            (lo..=hi).contains(&fit.slope),
            "{name}: order {}",
            fit.slope
        );
        assert!(fit.r2 > 0.999, "{name}: r² {}", fit.r2);
    }
    // RK4 flattens at its own round-off (measured: below h = 2.6e-4, at 1.5e-14 — above the
    // reference floor of 3.2e-15), and says so.
    let rk4 = side(&c, "rk4");
    assert_eq!(rk4.floor_cause, Some(FloorCause::Side), "{rk4:?}");
    assert!(rk4.flattens_below.unwrap() < 1e-3, "{rk4:?}");
    assert!(rk4.floor_error.unwrap() < 1e-13, "{rk4:?}");
}

#[test]
fn rapier_flavours_converge_at_order_one() {
    // Measured (same command): impulse 1.00, multibody 1.01 (r² 1.0000), neither flattening
    // down to h = 6.5e-5; the multibody is semi-implicit Euler at the substep, bit for bit
    // (see pendulum.rs).
    let c = pendulum_sweep();
    for flavour in ["impulse", "multibody"] {
        let s = side(&c, flavour);
        assert_eq!(s.kind, SideKind::Engine);
        let fit = s.fit.unwrap();
        assert!(
            (0.95..=1.05).contains(&fit.slope),
            "{flavour}: {}",
            s.finding
        );
        assert!(fit.r2 > 0.999, "{flavour}: {}", s.finding);
        assert!(s.flattens_below.is_none(), "{flavour}: {}", s.finding);
    }
}

#[test]
fn sweep_json_reports_orders_and_the_trust_horizon() {
    let v = xval_json(&[
        "sweep",
        "pendulum",
        "--dt",
        "1/30,1/60,1/120,1/240",
        "--t-end",
        "2",
        "--json",
        "--no-timings",
    ]);
    assert_eq!(v["system"], "pendulum");
    assert!(v.get("timings").is_none());
    assert_eq!(v["dts"].as_array().unwrap().len(), 4);
    let rk4 = v["convergence"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["side"] == "rk4")
        .unwrap();
    assert!((rk4["fit"]["slope"].as_f64().unwrap() - 4.0).abs() < 0.2);
    assert!(rk4["fit"]["r2"].as_f64().unwrap() > 0.99);
    assert!(v["trust"]["lambda"].as_f64().is_some());
    // 4 steps × (the flavours + 4 harness methods).
    let flavours = compare::registry::find("pendulum").unwrap().flavours.len();
    assert_eq!(v["points"].as_array().unwrap().len(), 4 * (flavours + 4));
}

#[test]
fn near_the_top_the_sweep_measures_inside_the_trust_horizon() {
    // `xval sweep pendulum --state 3.141592,0 --t-end 20 --dt 1/30,…,1/960 --substeps 1`:
    // trust horizon 14.2 s, errors measured at 7.1 s; the multibody still converges (0.95),
    // the impulse flavour does not track (every error ≥ 0.31).
    let mut base = Scenario::default_for("pendulum").unwrap();
    base.initial_state = vec![std::f64::consts::PI - 6.5e-7, 0.0];
    let mut spec = SweepSpec::modest(&base.resolve().unwrap());
    spec.dts = (0..6).map(|k| 1.0 / (30.0 * 2f64.powi(k))).collect();
    spec.substeps = vec![1];
    let r = sweep(&base, &spec).unwrap();
    let trust = r.trust.as_ref().unwrap();
    assert!(trust.limits_run);
    assert_eq!(r.horizon_requested, Some(20.0));
    assert!(
        (r.horizon - 0.5 * trust.horizon.unwrap()).abs() < 0.1,
        "{}",
        r.horizon
    );
    let multibody = side(&r.convergence, "multibody").fit.unwrap();
    assert!((0.9..1.1).contains(&multibody.slope), "{multibody:?}");
    assert!(side(&r.convergence, "impulse").fit.is_none());
}

#[test]
fn the_dc_motor_from_rest_gets_its_order_in_the_modest_sweep() {
    // The dc-motor (§1.3) from x0 = (i, ω) = (0, 0) under 100 V: its current swings through
    // ~170 A. Measured against max(1, ‖x0‖∞) = 1 every point saturated ("no order"); in each
    // component's scale (its reference range) the engine and Euler curves are clean slope 1.
    let base = compare::sweep::modest_base(&Scenario::default_for("dc-motor").unwrap());
    assert_eq!(base.initial_state, vec![0.0, 0.0]);
    let report = sweep(&base, &SweepSpec::modest(&base.resolve().unwrap())).unwrap();
    assert!(report.scales[0] > 100.0, "i's scale {:?}", report.scales);
    for name in [
        "impulse",
        "multibody",
        "explicit-euler",
        "semi-implicit-euler",
    ] {
        let c = side(&report.convergence, name);
        let slope = c.fit.map(|f| f.slope);
        assert!(
            slope.is_some_and(|s| (0.8..1.2).contains(&s)),
            "{name}: {slope:?}, {}",
            c.finding
        );
    }
}
