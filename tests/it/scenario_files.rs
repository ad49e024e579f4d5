//! Scenario files: every system has a commented example that runs; a scenario saved from the
//! command line runs to the same bytes; report over a directory of scenarios; CSV output.

use std::path::Path;

use compare::SYSTEMS;
use compare::scenario_file;

use crate::support::{xval, xval_json};

fn tmp(name: &str) -> String {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(name)
        .display()
        .to_string()
}

#[test]
fn every_system_has_an_example_that_parses_and_runs() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for system in SYSTEMS {
        let path = examples.join(system.example);
        let mut s = scenario_file::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.system, system.id(), "{}", path.display());
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.lines()
                .filter(|l| l.trim_start().starts_with('#'))
                .count()
                >= 2,
            "{}: comment it",
            path.display()
        );
        s.horizon = (s.horizon / 10.0).max(s.engine.dt);
        compare::run(&s.resolve().unwrap(), Default::default()).unwrap();
    }
}

#[test]
fn a_saved_scenario_runs_to_the_same_bytes_as_its_flags() {
    let file = tmp("saved.toml");
    let flags = [
        "pendulum",
        "--joints",
        "impulse",
        "--dt",
        "0.005",
        "--t-end",
        "3",
        "--state",
        "1.2,-0.4",
        "--param",
        "m=2",
        "--input-signal",
        "square:amplitude=0.3,period=1.5",
        "--tol",
        "0.4",
        "--state-tol",
        "0.5",
    ];
    let mut save = vec!["run"];
    save.extend(flags);
    save.extend(["--save-scenario", &file]);
    assert!(xval(&save).status.success());
    let mut direct = vec!["run"];
    direct.extend(flags);
    direct.extend(["--json", "--no-timings"]);
    let from_file = xval(&["run", "--scenario", &file, "--json", "--no-timings"]);
    assert!(
        from_file.status.success(),
        "{}",
        String::from_utf8_lossy(&from_file.stderr)
    );
    assert_eq!(xval(&direct).stdout, from_file.stdout);
    // Flags beside a file override it.
    let v = xval_json(&["run", "--scenario", &file, "--t-end", "1", "--json"]);
    assert_eq!(v["scenario"]["horizon"], 1.0);
    assert_eq!(v["scenario"]["params"]["m"], 2.0);
}

#[test]
fn bad_scenario_files_exit_2_with_file_and_line() {
    let cases: &[(&str, &str)] = &[
        (
            "system = \"pendulum\"\nhorizon = 2\nhorizn = 3\n",
            ":3: unknown field `horizn`",
        ),
        (
            "system = \"pendulum\"\n[engine]\nsubsteps = \"four\"\n",
            ":3:",
        ),
        (
            "system = \"pendulum\"\n[params]\nmass = 2\n",
            ":3: unknown parameter 'mass'",
        ),
        ("system = \"pendulum\"\nhorizon = [\n", ":2:"),
    ];
    for (k, (text, needle)) in cases.iter().enumerate() {
        let file = tmp(&format!("bad-{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = xval(&["run", "--scenario", &file]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{text}: {stderr}");
        assert!(
            stderr.contains(&format!("{file}{needle}")),
            "{text}: {stderr}"
        );
    }
    let out = xval(&["run", "hamilton-pendulum", "--scenario", &tmp("bad-0.toml")]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn report_over_a_scenario_directory_and_csv_trajectories() {
    let dir = tmp("scenarios");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        Path::new(&dir).join("a.toml"),
        "system = \"pendulum\"\nflavour = \"multibody\"\nhorizon = 1.0\n",
    )
    .unwrap();
    let out_dir = tmp("scenario-report");
    let out = xval(&[
        "report",
        "--scenarios",
        &dir,
        "--out",
        &out_dir,
        "--csv",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(&out_dir).join("report.json")).unwrap(),
    )
    .unwrap();
    let runs = report["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["scenario"]["flavour"], "multibody");
    assert!(runs[0].get("trajectory").is_none() && runs[0].get("timings").is_none());
    let csv =
        std::fs::read_to_string(Path::new(&out_dir).join("csv/pendulum-multibody.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,reference_q,reference_qdot,engine_q"),
        "{header}"
    );
    assert!(csv.lines().count() > 10);

    let file = tmp("run.csv");
    let out = xval(&["run", "pendulum", "--t-end", "0.5", "--csv", &file]);
    assert!(out.status.success());
    // Every tick and the initial state: 0.5 s at 1/60 s is 30 ticks.
    assert_eq!(
        std::fs::read_to_string(&file).unwrap().lines().count(),
        1 + 31
    );
}

#[test]
fn unwritable_out_exits_2_naming_it() {
    let blocker = tmp("not-a-dir");
    std::fs::write(&blocker, "a file").unwrap();
    let out_dir = format!("{blocker}/report");
    let out = xval(&["report", "--quick", "--out", &out_dir, "--quiet"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--out") && stderr.contains(&out_dir),
        "{stderr}"
    );
}
