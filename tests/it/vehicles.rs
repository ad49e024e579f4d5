//! The vehicles seen from above (exercises 1.9–1.13): `eval` against independent hand
//! derivations, bad parameters, the omni robot's printed form and tank loop, the scenes' drift
//! and grip, the x–y path, and the default scenarios' divergence as regression values.

use analytic::checks::derivations;
use analytic::{Params, PlanarPath};
use compare::{RunOptions, SYSTEMS, Scenario, run};

use crate::support::{xval, xval_json};

/// `f` of `xval eval` for `system` at `state`, `input` and `params` (and variant).
fn eval(
    system: &str,
    state: &[f64],
    input: &[f64],
    params: &[&str],
    variant: Option<&str>,
) -> Vec<f64> {
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (state, input) = (join(state), join(input));
    let mut args = vec![
        "eval", system, "--state", &state, "--input", &input, "--json",
    ];
    for p in params {
        args.extend(["--param", p]);
    }
    if let Some(v) = variant {
        args.extend(["--variant", v]);
    }
    let v = xval_json(&args);
    v["f"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * (1.0 + w.abs()),
            "component {i}: {g} vs {w} ({got:?})"
        );
    }
}

/// Solves the 3×3 system `m·x = b` by Cramer's rule (independent of the model's LU).
fn cramer(m: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = b[i];
        }
        *xk = det(mk) / d;
    }
    x
}

#[test]
fn omni_robot_eval_solves_the_relation_and_the_printed_form_drops_r() {
    // r = 0.1, a = 0.3, θ = 0.7, ω = (4, −2, 7): A(θ)·ẋ = r·ω with A's rows
    // (−sin(θ+φ), cos(θ+φ), −a), φ = 0, −π/3, π/3.
    let (r, a, theta) = (0.1, 0.3, 0.7f64);
    let omega = [4.0, -2.0, 7.0];
    let phi = [
        0.0,
        -std::f64::consts::FRAC_PI_3,
        std::f64::consts::FRAC_PI_3,
    ];
    let m = phi.map(|p| [-(theta + p).sin(), (theta + p).cos(), -a]);
    let want = cramer(m, omega.map(|w| r * w));
    let params = ["r=0.1", "a=0.3"];
    let got = eval("omni-robot", &[0.3, -0.2, theta], &omega, &params, None);
    assert_close(&got, &want, 1e-12);
    let printed = eval(
        "omni-robot",
        &[0.3, -0.2, theta],
        &omega,
        &params,
        Some("as-printed"),
    );
    assert_close(&printed, &want.map(|v| v / r), 1e-12);
}

#[test]
fn omni_tank_tank_tracked_car_car_trailer_eval_by_hand() {
    // Tank model: θ = 2, v = 1.5, u = (0.4, −0.3).
    let got = eval("omni-tank", &[1.0, 2.0, 2.0, 1.5], &[0.4, -0.3], &[], None);
    assert_close(
        &got,
        &[1.5 * 2f64.cos(), 1.5 * 2f64.sin(), 0.4, -0.3],
        1e-14,
    );
    // Tank: ℓ = 0.8, R = 0.25, θ = −1, v1 = 0.5, v2 = 2.1, u = (2, −1).
    let got = eval(
        "tank",
        &[0.0, 0.0, -1.0, 0.5, 2.1],
        &[2.0, -1.0],
        &["l=0.8", "R=0.25"],
        None,
    );
    let v = 0.5 * (0.5 + 2.1);
    assert_close(
        &got,
        &[v * (-1f64).cos(), v * (-1f64).sin(), 1.6 / 0.8, 0.5, -0.25],
        1e-14,
    );
    // Car: L = 3, θ = 0.4, v = −2 (reversing), δ = −0.6, u = (1, 0.2).
    let (th, v, d) = (0.4f64, -2.0, -0.6f64);
    let got = eval("car", &[5.0, 5.0, th, v, d], &[1.0, 0.2], &["L=3"], None);
    let want = [
        v * d.cos() * th.cos(),
        v * d.cos() * th.sin(),
        v * d.sin() / 3.0,
        1.0,
        0.2,
    ];
    assert_close(&got, &want, 1e-14);
    // Car-trailer: L = 3, L_r = 1.2, θr = 1.5.
    let state = [5.0, 5.0, th, 1.5, v, d];
    let got = eval(
        "car-trailer",
        &state,
        &[1.0, 0.2],
        &["L=3", "L_r=1.2"],
        None,
    );
    let trailer = v * d.cos() * (th - 1.5).sin() / 1.2;
    assert_close(&got, &[want[0], want[1], want[2], trailer, 1.0, 0.2], 1e-14);
}

#[test]
fn sailboat_eval_by_hand_at_other_parameters() {
    // V = 3, r_g = 1.5, r_v = 0.5, α_g = 100, α_v = 50, α_f = 2, α_θ = 30, J = 40, ℓ = 0.8,
    // β = 0.2, m = 10; θ = 0.3, δv = −0.9, δg = 0.2, v = 1.2, ω = −0.1, u = (0.05, −0.02).
    let params = [
        "V=3",
        "r_g=1.5",
        "r_v=0.5",
        "alpha_g=100",
        "alpha_v=50",
        "alpha_f=2",
        "alpha_theta=30",
        "J=40",
        "l=0.8",
        "beta=0.2",
        "m=10",
    ];
    let (th, dv, dg, v, w) = (0.3f64, -0.9f64, 0.2f64, 1.2, -0.1);
    let f_v = 50.0 * (3.0 * (th + dv).cos() - v * dv.sin());
    let f_g = 100.0 * v * dg.sin();
    let want = [
        v * th.cos(),
        v * th.sin() - 0.2 * 3.0,
        w,
        0.05,
        -0.02,
        (f_v * dv.sin() - f_g * dg.sin() - 2.0 * v * v) / 10.0,
        ((0.8 - 0.5 * dv.cos()) * f_v - 1.5 * dg.cos() * f_g - 30.0 * w) / 40.0,
    ];
    let got = eval(
        "sailboat",
        &[0.0, 0.0, th, dv, dg, v, w],
        &[0.05, -0.02],
        &params,
        None,
    );
    assert_close(&got, &want, 1e-13);
}

/// `(system, parameter, value, text the message must contain)`: each must exit 2.
const BAD_PARAMS: &[(&str, &str, &[&str])] = &[
    ("omni-robot", "r=0", &["r", "0", "> 0"]),
    ("omni-robot", "a=0", &["a", "0", "singular"]),
    ("omni-robot", "a=-0.2", &["a", "-0.2", "> 0"]),
    ("omni-robot", "a=1e-320", &["parameter a", "singular"]),
    ("omni-tank", "a=1e-320", &["parameter a", "singular"]),
    ("omni-tank", "r=-1", &["r", "-1", "> 0"]),
    ("tank", "l=0", &["l", "0", "> 0"]),
    ("tank", "R=-0.1", &["R", "-0.1", "> 0"]),
    ("car", "L=0", &["L", "0", "> 0"]),
    ("car-trailer", "L_r=0", &["L_r", "0", "> 0"]),
    ("car-trailer", "L=-2", &["L", "-2", "> 0"]),
    ("sailboat", "J=0", &["J", "0", "> 0"]),
    ("sailboat", "m=-300", &["m", "-300", "> 0"]),
    ("sailboat", "alpha_f=-1", &["alpha_f", "-1", ">= 0"]),
];

#[test]
fn bad_parameters_exit_2_naming_the_parameter() {
    for (system, param, needles) in BAD_PARAMS {
        let n = compare::registry::model(system).unwrap().info;
        let zeros = vec!["0"; n.n()].join(",");
        let inputs = vec!["0"; n.m()].join(",");
        for args in [
            vec![
                "eval", system, "--state", &zeros, "--input", &inputs, "--param", param,
            ],
            vec!["run", system, "--param", param, "--t-end", "0.1"],
        ] {
            let out = xval(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "xval {args:?}: {stderr}");
            assert!(!stderr.contains("panicked"), "xval {args:?}: {stderr}");
            for needle in *needles {
                assert!(
                    stderr.contains(needle),
                    "xval {args:?}: '{needle}' not in {stderr}"
                );
            }
        }
    }
}

#[test]
fn the_printed_omni_form_disagrees_exactly_when_r_is_not_1() {
    let spec = compare::registry::model("omni-robot").unwrap();
    let d = derivations(spec, &Params::defaults(spec.info), 200, 7);
    assert_eq!(d.len(), 1);
    assert_eq!((d[0].variant, d[0].default), ("as-printed", "relation"));
    assert!(!d[0].agrees);
    let mut components: Vec<_> = d[0].disagreements.iter().map(|x| x.component).collect();
    components.sort_unstable();
    assert_eq!(components, ["theta", "x", "y"]);
    // Each component is off by the factor r = 0.05: variant = default / r.
    for x in &d[0].disagreements {
        let ratio = x.variant_value / x.default_value;
        assert!(
            (ratio - 20.0).abs() < 1e-9,
            "{}: ratio {ratio}",
            x.component
        );
    }
    let unit = Params::resolve(spec.info, &[("r".into(), 1.0)]).unwrap();
    assert!(derivations(spec, &unit, 200, 7)[0].agrees);
}

#[test]
fn the_loop_with_1_over_r_is_the_tank_model_and_the_printed_loop_is_not() {
    let spec = compare::registry::model("omni-tank").unwrap();
    let d = derivations(spec, &Params::defaults(spec.info), 200, 9);
    let agrees = |name: &str| d.iter().find(|x| x.variant == name).unwrap().agrees;
    assert!(agrees("loop"));
    assert!(agrees("printed-robot-loop"));
    assert!(!agrees("loop-as-printed"));
}

#[test]
fn every_vehicle_study_finds_what_it_expects_in_quick_mode() {
    // Grip orders ≥ 0.8 (measured 0.95–1.21), the servo's error falling with its gain, the sail
    // motor's lag ∝ 1/D, the printed loop off by > 10× the loop with 1/r.
    for system in SYSTEMS.iter().filter(|s| s.model.path.is_some()) {
        for study in system.studies {
            let r = (study.run)(true).unwrap();
            assert_eq!(
                r.pass,
                Some(true),
                "{} {}: {:?}",
                system.id(),
                study.name,
                r.findings
            );
        }
    }
}

#[test]
fn the_sailboat_drifts_downwind_at_beta_v_with_a_feathered_sail() {
    // Heading east at rest, the sail along the wind (θ + δv = π/2: cos = 0, so f_v = 0) and the
    // rudder straight: no force at all, and the boat drifts at (0, −βV) = (0, −0.2) m/s.
    for flavour in ["impulse", "rail"] {
        let mut s = Scenario::default_for("sailboat").unwrap();
        s.flavour = Some(flavour.into());
        s.initial_state = vec![0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0];
        s.input = vec![analytic::Signal::Zero, analytic::Signal::Zero];
        s.horizon = 10.0;
        let r = run(&s.resolve().unwrap(), RunOptions { samples: 10 }).unwrap();
        let tr = r.trajectory.unwrap();
        let (x, y) = (tr.engine[0].last().unwrap(), tr.engine[1].last().unwrap());
        // Measured |x| < 1e-12, y + 2 < 1e-12 (both flavours).
        assert!(
            x.abs() < 1e-9 && (y + 2.0).abs() < 1e-9,
            "{flavour}: ({x}, {y})"
        );
    }
}

#[test]
fn vehicles_record_their_x_y_path_for_the_report() {
    for id in [
        "omni-robot",
        "omni-tank",
        "tank",
        "car",
        "car-trailer",
        "sailboat",
    ] {
        let mut s = Scenario::default_for(id).unwrap();
        s.horizon = 1.0;
        let r = run(&s.resolve().unwrap(), RunOptions { samples: 20 }).unwrap();
        let tr = r.trajectory.unwrap();
        assert_eq!(tr.path, Some(PlanarPath { x: 0, y: 1 }), "{id}");
        assert_eq!(tr.engine[0].len(), tr.t.len());
        assert_eq!(tr.reference[1].len(), tr.t.len());
    }
    let s = Scenario::default_for("pendulum").unwrap();
    let r = run(&s.resolve().unwrap(), RunOptions { samples: 5 }).unwrap();
    assert_eq!(r.trajectory.unwrap().path, None);
    let list = xval_json(&["list", "--json"]);
    let car = list["systems"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["id"] == "car")
        .unwrap();
    assert_eq!(car["path"], serde_json::json!(["x", "y"]));
}

/// Max state error and max constraint residual of each default scenario, measured with
/// `xval run <id> --flavour <f> --json` at the defaults (dt = 1/60 s, 4 substeps). The car's
/// moved with the grip's impulses after each step and the stiff steering servo (impulse
/// 6.2e-2 → 1.73e-1, rail 1.30e-1 → 1.73e-1: both first order, see the grip-order study), the
/// sailboat's with its rig inside the book's `m` and `J`. The cars' impulse flavours then with
/// each step started at the twist the book gives over it (`CarRig::step_contacts`): car
/// 1.73e-1 → 7.11e-3 (residual 9.59e-2 → 4.80e-2), car-trailer 2.18e-1 → 1.14e-1.
const MEASURED: &[(&str, &str, f64, f64)] = &[
    ("omni-robot", "impulse", 2.609e-2, 1.746e-1),
    ("omni-robot", "rail", 1.006e-1, 1.666e-1),
    ("omni-tank", "impulse", 2.183e-2, 1.150e-2),
    ("omni-tank", "rail", 2.383e-1, 1.241e-2),
    ("tank", "impulse", 5.433e-1, 3.014e-2),
    ("tank", "rail", 5.433e-1, 3.014e-2),
    ("car", "impulse", 7.107e-3, 4.797e-2),
    ("car", "rail", 1.731e-1, 1.035e-1),
    ("car-trailer", "impulse", 1.140e-1, 8.385e-2),
    ("car-trailer", "rail", 1.731e-1, 1.035e-1),
    ("sailboat", "impulse", 1.668e-1, 5.304e-2),
    ("sailboat", "rail", 1.111e-1, 8.479e-3),
];

#[test]
fn default_scenarios_reproduce_their_measured_divergence() {
    // Within ±5 % of the measured values (Rapier is deterministic: a change means the scene,
    // the grip or the engine changed), and with the ≥ 3× margin of the tolerances.
    for &(id, flavour, error, residual) in MEASURED {
        let mut s = Scenario::default_for(id).unwrap();
        s.flavour = Some(flavour.into());
        let r = run(&s.resolve().unwrap(), RunOptions::default()).unwrap();
        let m = &r.metrics.engine;
        assert_eq!(r.band_verdict, compare::Verdict::Pass, "{id}/{flavour}");
        assert!(
            (m.error.max / error - 1.0).abs() < 0.05,
            "{id}/{flavour}: error {:e}",
            m.error.max
        );
        let res = m.constraint_residual_max.unwrap();
        assert!(
            (res / residual - 1.0).abs() < 0.05,
            "{id}/{flavour}: residual {res:e}"
        );
        assert!(
            3.0 * m.error.max <= s.tolerances.state,
            "{id}/{flavour}: margin"
        );
    }
}
