//! Speed–accuracy: `xval tune` returns settings that `xval run` confirms, and `xval front`
//! marks a Pareto front.

use crate::support::{xval, xval_json};

#[test]
fn tuned_settings_meet_the_tolerance_when_run() {
    let v = xval_json(&[
        "tune",
        "pendulum",
        "--tol",
        "1e-3",
        "--horizon",
        "10",
        "--json",
        "--no-timings",
    ]);
    let chosen = &v["chosen"];
    assert!(chosen.is_object(), "{v}");
    let args: Vec<String> = chosen["args"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap().to_string())
        .collect();
    let mut argv: Vec<&str> = args.iter().map(String::as_str).collect();
    argv.extend(["--check", "--json"]);
    let out = xval(&argv);
    assert_eq!(out.status.code(), Some(0), "xval {argv:?} did not pass");
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(run["verdict"], "pass");
    assert!(run["metrics"]["engine"]["error"]["max"].as_f64().unwrap() <= 1e-3);
    assert_eq!(run["scenario"]["horizon"], 10.0);
    // What a user pastes.
    let rust = chosen["integration_parameters"].as_str().unwrap();
    assert!(rust.starts_with("IntegrationParameters {") && rust.contains("num_solver_iterations"));
    assert!(chosen["joints"].as_str().unwrap().contains("Joints::"));
    // Everything cheaper that was tried failed.
    let evaluated = v["evaluated"].as_array().unwrap();
    assert!(
        evaluated[..evaluated.len() - 1]
            .iter()
            .all(|p| p["verdict"] != "pass")
    );
}

#[test]
fn an_impossible_tolerance_exits_1() {
    let out = xval(&[
        "tune",
        "pendulum",
        "--tol",
        "1e-9",
        "--t-end",
        "1",
        "--dt",
        "1/60",
        "--substeps",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("no setting"));
}

#[test]
fn the_front_keeps_only_undominated_settings() {
    let v = xval_json(&[
        "front",
        "pendulum",
        "--t-end",
        "2",
        "--dt",
        "1/60,1/120",
        "--substeps",
        "1,4",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    // dt × substeps × the pendulum's flavours × 2 (the grid's other axis).
    let flavours = compare::registry::find("pendulum").unwrap().flavours.len();
    assert_eq!(points.len(), 2 * 2 * flavours * 2);
    let front: Vec<&serde_json::Value> = points.iter().filter(|p| p["pareto"] == true).collect();
    assert!(!front.is_empty());
    for p in &front {
        let (w, e) = (p["work"].as_f64().unwrap(), p["error"].as_f64().unwrap());
        assert!(points.iter().all(|q| {
            let (qw, qe) = (q["work"].as_f64().unwrap(), q["error"].as_f64().unwrap());
            !(qw <= w && qe <= e && (qw < w || qe < e))
        }));
    }
    assert_eq!(
        v["timings"]["engine_us_per_simulated_second"]
            .as_array()
            .unwrap()
            .len(),
        points.len()
    );
}
