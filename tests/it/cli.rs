//! The command line: the contract of DESIGN.md, and bad input.

use std::path::Path;
use std::process::Command;

use crate::support::{assert_bad_input, xval, xval_json};

#[test]
fn list_json_names_every_system_in_book_order() {
    let v = xval_json(&["list", "--json"]);
    let systems = v["systems"].as_array().unwrap();
    let pendulum = systems.iter().find(|s| s["id"] == "pendulum").unwrap();
    assert_eq!(pendulum["exercise"], "1.4");
    assert_eq!(pendulum["states"], serde_json::json!(["q", "qdot"]));
    assert_eq!(pendulum["param_order"], serde_json::json!(["m", "l", "g"]));
    assert_eq!(pendulum["params"]["g"], 9.81);
    assert_eq!(
        pendulum["flavours"],
        if cfg!(feature = "box2d") {
            serde_json::json!(["impulse", "multibody", "box2d"])
        } else {
            serde_json::json!(["impulse", "multibody"])
        }
    );
    assert_eq!(pendulum["engines"]["multibody"], "rapier");
    if cfg!(feature = "box2d") {
        assert_eq!(pendulum["engines"]["box2d"], "box2d");
    }
}

#[test]
fn eval_gives_the_book_formula() {
    let v = xval_json(&[
        "eval", "pendulum", "--state", "1.0,0.5", "--input", "0.2", "--param", "m=2", "--param",
        "l=1.5", "--param", "g=9.81", "--json",
    ]);
    let (m, l, g, q, u) = (2.0f64, 1.5f64, 9.81f64, 1.0f64, 0.2f64);
    let expected = (u - l * m * g * q.sin()) / (m * l * l);
    assert_eq!(v["system"], "pendulum");
    assert_eq!(v["kind"], "continuous");
    assert_eq!(v["f"][0].as_f64().unwrap(), 0.5);
    assert!((v["f"][1].as_f64().unwrap() - expected).abs() < 1e-12);
    assert!((v["y"][0].as_f64().unwrap() - l * q.sin()).abs() < 1e-12);
    let energy = 0.5 * m * l * l * 0.25 + m * g * l * (1.0 - q.cos());
    assert!((v["energy"].as_f64().unwrap() - energy).abs() < 1e-12);
}

#[test]
fn eval_table_gives_the_derivatives_units_per_second() {
    let out = xval(&["eval", "pendulum", "--state", "1,0.5"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let unit = |quantity: &str| {
        let row = text
            .lines()
            .find(|l| l.starts_with(quantity))
            .unwrap_or_else(|| panic!("no row {quantity} in\n{text}"));
        row.split_whitespace().last().unwrap().to_string()
    };
    assert_eq!(unit("dq/dt"), "rad/s");
    assert_eq!(unit("dqdot/dt"), "rad/s^2");
    assert_eq!(unit("y"), "m");
}

#[test]
fn run_takes_its_step_as_a_fraction_as_sweep_does() {
    let run = |dt: &str| {
        xval_json(&[
            "run",
            "pendulum",
            "--dt",
            dt,
            "--t-end",
            "1",
            "--json",
            "--no-timings",
        ])
    };
    let fraction = run("1/240");
    assert_eq!(fraction["scenario"]["dt"].as_f64(), Some(1.0 / 240.0));
    assert_eq!(fraction, run("0.004166666666666667"));
}

#[test]
fn run_json_has_metrics_timings_and_a_verdict() {
    let v = xval_json(&[
        "run",
        "pendulum",
        "--joints",
        "multibody",
        "--dt",
        "0.004166666666666667",
        "--t-end",
        "2",
        "--state",
        "0.5,0",
        "--json",
    ]);
    assert_eq!(v["system"], "pendulum");
    assert_eq!(v["scenario"]["flavour"], "multibody");
    assert_eq!(v["scenario"]["ticks"], 480);
    assert!(
        v["metrics"]["engine"]["energy_drift"]["max"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert!(v["timings"]["engine"].as_f64().unwrap() > 0.0);
    assert_eq!(v["verdict"], "pass");
}

#[test]
fn check_exits_1_when_a_tolerance_is_exceeded() {
    let out = xval(&[
        "run", "pendulum", "--t-end", "1", "--tol", "1e-9", "--check",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let out = xval(&["run", "pendulum", "--t-end", "1", "--check"]);
    assert_eq!(out.status.code(), Some(0));
}

/// A full disk is not a typo: a write the system refuses exits with 3 and says why, while a path
/// xval refuses itself (a directory where a file is wanted) is bad usage, exit 2. `/dev/full`
/// refuses every write with ENOSPC; xval writes devices directly, never replacing them.
#[test]
fn a_failed_write_exits_3_and_a_refused_path_exits_2() {
    let out = xval(&["run", "pendulum", "--t-end", "1", "--csv", "/dev/full"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.starts_with("error: --csv: cannot write /dev/full: No space left on device")
            && stderr.lines().count() == 1,
        "{stderr}"
    );
    use std::os::unix::fs::FileTypeExt;
    let full = std::fs::metadata("/dev/full").expect("/dev/full exists");
    assert!(full.file_type().is_char_device(), "/dev/full was replaced");
    let dir = std::env::temp_dir();
    let out = xval(&[
        "run",
        "pendulum",
        "--t-end",
        "1",
        "--csv",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("it is a directory"), "{stderr}");
}

#[test]
fn same_command_same_bytes() {
    let args = ["run", "pendulum", "--t-end", "3", "--json", "--no-timings"];
    assert_eq!(xval(&args).stdout, xval(&args).stdout);
}

/// The bad-input table: `(what is wrong, arguments, text the message must contain)`. Each
/// must exit 2 with one line on stderr naming the flag or field, the value and what is
/// allowed, and no panic. README's troubleshooting section shows this table with the messages
/// the binary prints (see [`the_bad_input_table_exits_2_and_is_the_readmes`]).
const BAD_INPUT: &[(&str, &[&str], &[&str])] = &[
    // Unknown names.
    (
        "unknown system",
        &["eval", "pendulm", "--state", "1,0"],
        &["pendulm", "did you mean 'pendulum'", "known: "],
    ),
    (
        "unknown system (case)",
        &["run", "Pendulum"],
        &["Pendulum", "did you mean 'pendulum'"],
    ),
    (
        "unknown flavour",
        &["run", "pendulum", "--flavour", "springy"],
        &["springy", "impulse, multibody"],
    ),
    (
        "unknown variant",
        &["eval", "pendulum", "--state", "1,0", "--variant", "printed"],
        &["printed", "book"],
    ),
    (
        "unknown signal",
        &["run", "pendulum", "--input-signal", "ramp:slope=1"],
        &["ramp", "zero, constant, step, sine, square"],
    ),
    (
        "unknown signal key",
        &["run", "pendulum", "--input-signal", "constant:valu=1"],
        &["valu", "value"],
    ),
    (
        "unknown joints",
        &["run", "pendulum", "--joints", "rigid"],
        &["--joints", "rigid", "impulse or multibody"],
    ),
    (
        "unknown command",
        &["simulate", "pendulum"],
        &["simulate", "usage"],
    ),
    // Lengths.
    (
        "state too long",
        &["eval", "pendulum", "--state", "1,0,0"],
        &["state", "3", "2 (q, qdot)"],
    ),
    (
        "state too short",
        &["run", "pendulum", "--state", "1"],
        &["state", "1", "2 (q, qdot)"],
    ),
    (
        "input too long",
        &["eval", "pendulum", "--state", "1,0", "--input", "1,2"],
        &["input", "2", "1 (u)"],
    ),
    (
        "a signal too many",
        &["run", "pendulum", "--input-signal", "zero;zero"],
        &["input", "2 signals", "1 input signal"],
    ),
    // Parameters.
    (
        "unknown parameter",
        &["eval", "pendulum", "--state", "1,0", "--param", "mass=2"],
        &["mass", "m, l, g"],
    ),
    (
        "duplicate parameter",
        &[
            "eval", "pendulum", "--state", "1,0", "--param", "m=2", "--param", "m=3",
        ],
        &["m", "twice"],
    ),
    (
        "duplicate parameter (file)",
        &["run", "--scenario", "tests/bad/duplicate-param.toml"],
        &["duplicate-param.toml:5", "duplicate key", "m = 2"],
    ),
    (
        "non-numeric parameter",
        &["eval", "pendulum", "--state", "1,0", "--param", "m=heavy"],
        &["--param m", "heavy", "not a number"],
    ),
    (
        "parameter without a value",
        &["run", "pendulum", "--param", "m"],
        &["--param", "'m'", "NAME=VALUE"],
    ),
    (
        "non-numeric state",
        &["eval", "pendulum", "--state", "1,x"],
        &["--state", "entry 2", "'x'", "not a number"],
    ),
    // Not finite.
    (
        "NaN state",
        &["eval", "pendulum", "--state", "NaN,0"],
        &["q", "NaN", "finite"],
    ),
    (
        "infinite state",
        &["run", "pendulum", "--state", "0,inf"],
        &["qdot", "inf", "finite"],
    ),
    (
        "infinite input",
        &["eval", "pendulum", "--state", "1,0", "--input", "-inf"],
        &["u", "-inf", "finite"],
    ),
    (
        "infinite parameter",
        &["run", "pendulum", "--param", "g=inf"],
        &["g", "inf", "finite"],
    ),
    (
        "NaN signal field",
        &[
            "run",
            "pendulum",
            "--input-signal",
            "sine:amplitude=nan,frequency=1",
        ],
        &["amplitude", "NaN", "finite"],
    ),
    (
        "infinite signal field (file)",
        &["run", "--scenario", "tests/bad/inf-signal.toml"],
        &["inf-signal.toml:3", "amplitude", "-inf", "finite"],
    ),
    (
        "NaN dt",
        &["run", "pendulum", "--dt", "nan"],
        &["dt", "NaN", "finite number > 0"],
    ),
    (
        "infinite horizon",
        &["run", "pendulum", "--t-end", "inf"],
        &["horizon", "inf", "finite number > 0"],
    ),
    (
        "NaN tolerance",
        &["run", "pendulum", "--tol", "nan"],
        &["tolerances.accuracy", "NaN", "finite number > 0"],
    ),
    (
        "NaN tolerance (file)",
        &["run", "--scenario", "tests/bad/nan-tolerance.toml"],
        &["nan-tolerance.toml:4", "tolerances.state", "NaN"],
    ),
    (
        "infinite reference tolerance (file)",
        &["run", "--scenario", "tests/bad/inf-rtol.toml"],
        &["inf-rtol.toml:4", "reference.rtol", "inf"],
    ),
    (
        "infinite time",
        &["eval", "pendulum", "--state", "1,0", "--t", "inf"],
        &["t", "inf", "finite"],
    ),
    // Steps and horizons.
    (
        "dt = 0",
        &["run", "pendulum", "--dt", "0"],
        &["dt", "0", "> 0"],
    ),
    (
        "dt < 0",
        &["run", "pendulum", "--dt", "-0.01"],
        &["dt", "-0.01", "> 0"],
    ),
    (
        "dt > horizon",
        &["run", "pendulum", "--dt", "30"],
        &["dt", "30", "horizon (20 s)"],
    ),
    (
        "dt tiny",
        &["run", "pendulum", "--dt", "1e-7"],
        &["horizon", "1e-7", "1e8"],
    ),
    (
        "dt vanishing",
        &["local", "pendulum", "--dt", "1e-300"],
        &["dt", "1e-300", "1e-150"],
    ),
    (
        "substeps = 0",
        &["run", "pendulum", "--substeps", "0"],
        &["substeps", "0", ">= 1"],
    ),
    (
        "substeps < 0",
        &["run", "pendulum", "--substeps", "-1"],
        &["--substeps", "-1", "whole number"],
    ),
    (
        "substeps < 0 (file)",
        &["run", "--scenario", "tests/bad/negative-substeps.toml"],
        &[
            "negative-substeps.toml:4",
            "-4",
            "whole number",
            "substeps = -4",
        ],
    ),
    (
        "substeps absurd",
        &["run", "pendulum", "--substeps", "100000000000"],
        &["engine", "100000000000 substeps", "solver passes"],
    ),
    (
        "PGS iterations = 0",
        &["run", "pendulum", "--pgs-iterations", "0"],
        &["pgs_iterations", "0", ">= 1"],
    ),
    (
        "horizon = 0",
        &["run", "pendulum", "--t-end", "0"],
        &["horizon", "0", "> 0"],
    ),
    (
        "horizon < 0",
        &["run", "pendulum", "--horizon", "-5"],
        &["horizon", "-5", "> 0"],
    ),
    (
        "horizon absurd",
        &["run", "pendulum", "--t-end", "1e9"],
        &["horizon", "1000000000", "60000000000 steps", "1e8"],
    ),
    (
        "discrete dt ≠ 1",
        &["run", "fibonacci", "--dt", "0.5"],
        &["dt", "0.5", "1 for a discrete-time system"],
    ),
    (
        "discrete substeps ≠ 1",
        &["run", "fibonacci", "--substeps", "3"],
        &["substeps", "3", "1 for a discrete-time system"],
    ),
    (
        "sweep of a discrete system",
        &["sweep", "fibonacci"],
        &["fibonacci", "discrete-time"],
    ),
    (
        "sweep dt = 0",
        &["sweep", "pendulum", "--dt", "0"],
        &["--dt", "0", "> 0"],
    ),
    (
        "sweep dt not a fraction",
        &["sweep", "pendulum", "--dt", "1/x"],
        &["--dt", "1/x", "fraction"],
    ),
    (
        "run dt not a number",
        &["run", "pendulum", "--dt", "1/60s"],
        &["--dt", "1/60s", "fraction"],
    ),
    (
        "sweep dt > horizon",
        &["sweep", "pendulum", "--dt", "50"],
        &["dt", "50", "horizon"],
    ),
    (
        "sweep substeps = 0",
        &["sweep", "pendulum", "--substeps", "2,0"],
        &["--substeps", "'0'", ">= 1"],
    ),
    (
        "sweep flavour",
        &["sweep", "pendulum", "--flavour", "springy"],
        &["springy", "impulse"],
    ),
    (
        "sweep method",
        &["sweep", "pendulum", "--method", "leapfrog"],
        &["--method", "leapfrog", "rk4"],
    ),
    (
        "local samples = 0",
        &["local", "pendulum", "--samples", "0"],
        &["--samples", "0", ">= 1"],
    ),
    (
        "local dt < 0",
        &["local", "pendulum", "--dt", "-1"],
        &["--dt", "-1", "> 0"],
    ),
    (
        "tune without --tol",
        &["tune", "pendulum"],
        &["--tol", "usage"],
    ),
    (
        "tune tolerance < 0",
        &["tune", "pendulum", "--tol", "-1"],
        &["--tol", "-1", "> 0"],
    ),
    (
        "tune dt > horizon",
        &["tune", "pendulum", "--tol", "1e-3", "--dt", "100"],
        &["--dt", "100", "horizon"],
    ),
    (
        "front count not a number",
        &["front", "pendulum", "--stabilization-iterations", "x"],
        &["--stabilization-iterations", "'x'", "whole number"],
    ),
    // Non-physical parameters and states.
    (
        "mass ≤ 0",
        &["eval", "pendulum", "--state", "1,0", "--param", "m=-1"],
        &["parameter m", "-1", "> 0"],
    ),
    (
        "length ≤ 0",
        &["eval", "pendulum", "--state", "1,0", "--param", "l=0"],
        &["parameter l", "0", "> 0"],
    ),
    (
        "carriage mass ≤ 0",
        &["run", "cart-pole", "--param", "M=0"],
        &["parameter M", "0", "> 0"],
    ),
    (
        "wheel radius ≤ 0",
        &["run", "segway", "--param", "a=0"],
        &["parameter a", "0", "> 0", "radius"],
    ),
    (
        "sprocket radius ≤ 0",
        &["run", "tank", "--param", "R=-0.1"],
        &["parameter R", "-0.1", "> 0"],
    ),
    (
        "wheelbase ≤ 0",
        &["run", "car", "--param", "L=0"],
        &["parameter L", "0", "> 0"],
    ),
    (
        "inertia ≤ 0",
        &["run", "sailboat", "--param", "J=0"],
        &["parameter J", "0", "> 0"],
    ),
    (
        "resistance ≤ 0",
        &["run", "dc-motor", "--param", "R=-1"],
        &["parameter R", "-1", "> 0"],
    ),
    (
        "rotor inertia ≤ 0",
        &["run", "dc-motor-fan", "--param", "J=0"],
        &["parameter J", "0", "> 0"],
    ),
    (
        "inductance ≤ 0",
        &["run", "rlc", "--param", "L=-1"],
        &["parameter L", "-1", "> 0"],
    ),
    (
        "capacitance ≤ 0",
        &["run", "rlc", "--param", "C=0"],
        &["parameter C", "0", "> 0"],
    ),
    (
        "spring constant ≤ 0",
        &["run", "mass-spring", "--param", "k1=-5"],
        &["parameter k1", "-5", "> 0"],
    ),
    (
        "servo gain ≤ 0",
        &["run", "servo-position", "--param", "k=0"],
        &["parameter k", "0", "> 0"],
    ),
    (
        "pipe section ≤ 0",
        &["run", "three-tanks", "--param", "a=0"],
        &["parameter a", "0", "> 0"],
    ),
    (
        "negative height",
        &["run", "three-tanks", "--state", "-1,0.5,0.2"],
        &["h1", "-1", ">= 0", "height"],
    ),
    (
        "chamber length ≤ 0",
        &["run", "pneumatic-cylinder", "--state", "0,0,1e5"],
        &["z", "0", "> 0"],
    ),
    (
        "negative pressure",
        &["eval", "pneumatic-cylinder", "--state", "0.1,0,-1"],
        &["p", "-1", ">= 0"],
    ),
    (
        "half a rabbit couple",
        &["run", "fibonacci", "--state", "0.5,0"],
        &["x1", "0.5", "whole number"],
    ),
    // Scenario files.
    (
        "malformed TOML",
        &["run", "--scenario", "tests/bad/malformed.toml"],
        &["malformed.toml:3", "unclosed array", "initial_state"],
    ),
    (
        "unknown key",
        &["run", "--scenario", "tests/bad/unknown-key.toml"],
        &["unknown-key.toml:4", "dtt", "expected one of `dt`"],
    ),
    (
        "wrong type",
        &["run", "--scenario", "tests/bad/wrong-type.toml"],
        &["wrong-type.toml:3", "expected a number", "horizon"],
    ),
    (
        "missing file",
        &["run", "--scenario", "tests/bad/missing.toml"],
        &["missing.toml", "cannot read", "No such file"],
    ),
    (
        "file of another system",
        &["run", "cart-pole", "--scenario", "examples/pendulum.toml"],
        &["cart-pole", "pendulum.toml", "'pendulum'"],
    ),
    (
        "scenarios not a directory",
        &["report", "--scenarios", "examples/pendulum.toml"],
        &["pendulum.toml", "directory"],
    ),
    // System files (`xval check`, issue 14 §5): one line `file:line:column: message` each.
    (
        "system file: unknown symbol",
        &["check", "tests/bad/systems/unknown-symbol.toml"],
        &[
            "unknown-symbol.toml:14:24:",
            "unknown symbol 'L'",
            "did you mean 'l'",
        ],
    ),
    (
        "system file: f with the wrong number of entries",
        &["check", "tests/bad/systems/f-count.toml"],
        &["f-count.toml:14:5:", "model.f has 1 entry; expected 2"],
    ),
    (
        "system file: duplicate name",
        &["check", "tests/bad/systems/duplicate-state.toml"],
        &[
            "duplicate-state.toml:3:16:",
            "state 'q'",
            "already declared",
        ],
    ),
    (
        "system file: non-finite f at x0",
        &["check", "tests/bad/systems/non-finite.toml"],
        &["non-finite.toml:14:15:", "-inf at the initial state"],
    ),
    (
        "system file: division by zero at x0",
        &["check", "tests/bad/systems/division-by-zero.toml"],
        &[
            "division-by-zero.toml:14:36:",
            "division by zero at the initial state",
        ],
    ),
    (
        "system file: expression too long",
        &["check", "tests/bad/systems/too-long.toml"],
        &["too-long.toml:14:15:", "4199 bytes long; the limit is 4000"],
    ),
    (
        "system file: a mechanism section",
        &["check", "tests/bad/systems/mechanism.toml"],
        &[
            "mechanism.toml:16:1:",
            "[[body]]",
            "not in this version yet",
        ],
    ),
    // Output.
    (
        "--out cannot be written",
        &["report", "--out", "Cargo.toml/report"],
        &["--out", "Cargo.toml", "directory"],
    ),
    (
        "--csv cannot be written",
        &["run", "pendulum", "--csv", "Cargo.toml/run.csv"],
        &["--csv", "Cargo.toml", "not a directory"],
    ),
    (
        "--save-scenario cannot be written",
        &["run", "pendulum", "--save-scenario", "/proc/pendulum.toml"],
        &["--save-scenario", "/proc/pendulum.toml"],
    ),
    (
        "unknown baseline system",
        &["baseline", "pendulm"],
        &["pendulm", "pendulum"],
    ),
    (
        "shard I ≥ N",
        &["sweep", "pendulum", "--shard", "3/2"],
        &["--shard", "3/2"],
    ),
    (
        "shard without N",
        &["sweep", "pendulum", "--shard", "2"],
        &["--shard", "'2'", "I/N"],
    ),
    (
        "shard not numbers",
        &["sweep", "pendulum", "--shard", "a/b"],
        &["--shard", "a/b"],
    ),
    (
        "shard of 0 shards",
        &["sweep", "pendulum", "--shard", "0/0"],
        &["--shard", "0/0"],
    ),
    (
        "negative shard",
        &["sweep", "pendulum", "--shard", "-1/4"],
        &["--shard", "-1/4"],
    ),
    (
        "merge of a directory without shards",
        &["merge", "tests"],
        &["tests", "shard"],
    ),
    // No silent wrong result (issue 16 §3).
    (
        "conflicting flags",
        &[
            "run",
            "pendulum",
            "--joints",
            "impulse",
            "--flavour",
            "multibody",
        ],
        &["--joints impulse", "--flavour multibody", "conflict"],
    ),
    (
        "whole number beyond 2^53",
        &["eval", "fibonacci", "--state", "9007199254740993,0"],
        &["--state: entry 1", "9007199254740993", "2^53"],
    ),
    (
        "subnormal mass",
        &["run", "pendulum", "--param", "m=1e-320"],
        &["parameter m = 1e-320", "physical range 1e-12 … 1e12"],
    ),
    (
        "huge length",
        &["run", "pendulum", "--param", "l=1e200"],
        &["parameter l = 1e200", "physical range"],
    ),
    (
        "start beyond the blow-up bound",
        &["run", "pendulum", "--state", "1e300,0"],
        &["initial_state = q = 1e300", "blow-up bound ±1e12"],
    ),
    (
        "horizon not a whole number of steps",
        &["run", "pendulum", "--t-end", "0.1", "--dt", "0.06"],
        &["--t-end 0.1", "--dt 0.06", "0.12 s (2 steps)"],
    ),
    (
        "outputs that would be skipped",
        &[
            "run",
            "pendulum",
            "--save-scenario",
            "target/x.toml",
            "--csv",
            "target/y.csv",
            "--json",
        ],
        &["--save-scenario target/x.toml with --csv", "skipped"],
    ),
    (
        "an output over an input",
        &[
            "run",
            "--scenario",
            "examples/pendulum.toml",
            "--csv",
            "./examples/pendulum.toml",
        ],
        &["--csv ./examples/pendulum.toml", "input of --scenario"],
    ),
    (
        "two outputs into one file",
        &[
            "run",
            "pendulum",
            "--save-scenario",
            "target/same.out",
            "--csv",
            "target/same.out",
        ],
        &["--csv target/same.out", "output of --save-scenario"],
    ),
    (
        "endless scenario file",
        &["run", "--scenario", "/dev/zero"],
        &["/dev/zero", "1 MiB cap"],
    ),
    (
        "unwritable shard directory, before the work",
        &["sweep", "pendulum", "--shard", "0/2", "--out", "/proc"],
        &["cannot write /proc"],
    ),
    (
        "a 130-character parameter name",
        &[
            "eval",
            "pendulum",
            "--state",
            "1,0",
            "--param",
            "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa=1",
        ],
        &["unknown parameter", "characters)", "m, l, g"],
    ),
];

/// Runs a table; returns each case's `(what, command as typed, message)`.
fn run_table(table: &[(&str, &[&str], &[&str])]) -> Vec<(String, String, String)> {
    let cases: Vec<(&[&str], &[&str])> = table.iter().map(|(_, a, n)| (*a, *n)).collect();
    assert_bad_input(&cases);
    table
        .iter()
        .map(|(what, args, _)| {
            let out = xval(args);
            let message = String::from_utf8_lossy(&out.stderr).trim_end().to_string();
            assert!(
                !message.contains('\n'),
                "xval {args:?}: not one line: {message}"
            );
            // No 300-digit numbers: an f64 printed short has at most 17 significant digits,
            // after at most 4 zeros (below 1e-5 it is written with an exponent).
            let longest_digits = message
                .split(|c: char| !c.is_ascii_digit())
                .map(str::len)
                .max()
                .unwrap_or(0);
            assert!(longest_digits <= 21, "xval {args:?}: {message}");
            let command = std::iter::once("xval")
                .chain(args.iter().copied())
                .map(shell_word)
                .collect::<Vec<_>>()
                .join(" ");
            (what.to_string(), command, message)
        })
        .collect()
}

/// `word` as a shell reads it back: quoted when it holds anything but plain characters.
fn shell_word(word: &str) -> String {
    if word
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "_./:=,+-".contains(c))
    {
        word.to_string()
    } else {
        format!("'{word}'")
    }
}

const README_BEGIN: &str = "<!-- bad-input table: generated from tests/it/cli.rs BAD_INPUT -->";
const README_END: &str = "<!-- end of the bad-input table -->";

/// The table as README shows it.
fn markdown(rows: &[(String, String, String)]) -> String {
    let cell = |s: &str| s.replace('|', "\\|");
    let mut out =
        String::from("| what | command | message (stderr; exit code 2) |\n|---|---|---|\n");
    for (what, command, message) in rows {
        out.push_str(&format!(
            "| {} | `{}` | {} |\n",
            cell(what),
            cell(command),
            cell(message)
        ));
    }
    out
}

/// Every case exits 2 with one line naming the field; README's troubleshooting table is this
/// table with the messages the binary prints. `XVAL_BLESS=1` rewrites README's copy.
#[test]
fn the_bad_input_table_exits_2_and_is_the_readmes() {
    assert!(BAD_INPUT.len() >= 25);
    let table = markdown(&run_table(BAD_INPUT));
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    let (Some(begin), Some(end)) = (readme.find(README_BEGIN), readme.find(README_END)) else {
        panic!("README.md has no bad-input table between {README_BEGIN} and {README_END}");
    };
    let current = &readme[begin + README_BEGIN.len()..end];
    let wanted = format!("\n{table}");
    if current == wanted {
        return;
    }
    if std::env::var_os("XVAL_BLESS").is_some() {
        let updated = format!(
            "{}{README_BEGIN}{wanted}{}",
            &readme[..begin],
            &readme[end..]
        );
        std::fs::write(path, updated).unwrap();
        return;
    }
    panic!(
        "README.md's bad-input table differs from the test table; rerun with XVAL_BLESS=1 to \
         rewrite it:\n{wanted}"
    );
}

/// Every parameter of every system that must be positive refuses 0 and a negative value, and
/// every non-negative one a negative value, naming the parameter and the value.
#[test]
fn every_non_physical_parameter_is_refused_by_name() {
    let mut cases: Vec<(Vec<String>, Vec<String>)> = Vec::new();
    for system in compare::SYSTEMS {
        let info = system.model.info;
        let state = (system.default_scenario)()
            .initial_state
            .iter()
            .map(|v| format!("{v:?}"))
            .collect::<Vec<_>>()
            .join(",");
        for p in info.params {
            let bad: &[&str] = match p.domain {
                analytic::Domain::Positive => &["0", "-1"],
                analytic::Domain::NonNegative => &["-1"],
                analytic::Domain::Any | analytic::Domain::MaxPlus => &[],
            };
            for value in bad {
                let args = [
                    "eval",
                    info.id,
                    "--state",
                    &state,
                    "--param",
                    &format!("{}={value}", p.name),
                ]
                .map(str::to_string)
                .to_vec();
                let needles = vec![format!("parameter {} = {value}:", p.name)];
                cases.push((args, needles));
            }
        }
    }
    assert!(cases.len() > 60, "{} cases", cases.len());
    let owned: Vec<(Vec<&str>, Vec<&str>)> = cases
        .iter()
        .map(|(a, n)| {
            (
                a.iter().map(String::as_str).collect(),
                n.iter().map(String::as_str).collect(),
            )
        })
        .collect();
    let table: Vec<(&[&str], &[&str])> = owned
        .iter()
        .map(|(a, n)| (a.as_slice(), n.as_slice()))
        .collect();
    assert_bad_input(&table);
}

/// A 100 000-character name is not echoed whole: the message stays one short line.
#[test]
fn a_huge_name_is_cut_in_the_echo() {
    let name = "n".repeat(100_000);
    let param = format!("{name}=1");
    let out = xval(&["eval", "pendulum", "--state", "1,0", "--param", &param]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    // Measured: 190 characters (80 of the name); the margin allows rewording.
    assert!(stderr.chars().count() < 400, "{} characters", stderr.len());
    assert!(stderr.contains("(100002 characters)"), "{stderr}");
    let out = xval(&["run", &name]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stderr.len() < 1000, "{} bytes", out.stderr.len());
}

/// `RAYON_NUM_THREADS` is a whole number from 1 to 4 × the cores, or exit 2 naming it.
#[test]
fn rayon_num_threads_is_checked() {
    let with = |value: &str| {
        Command::new(env!("CARGO_BIN_EXE_xval"))
            .args(["eval", "pendulum", "--state", "1,0"])
            .env("RAYON_NUM_THREADS", value)
            .output()
            .unwrap()
    };
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    for bad in ["abc", "-1", "0", "100000", &(4 * cores + 1).to_string()] {
        let out = with(bad);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {stderr}");
        assert!(
            stderr.contains(&format!("RAYON_NUM_THREADS = '{bad}'"))
                && stderr.contains(&format!("from 1 to {}", 4 * cores)),
            "{stderr}"
        );
    }
    for good in ["1", &(4 * cores).to_string()] {
        assert!(with(good).status.success(), "{good}");
    }
}

/// One step is "1 step".
#[test]
fn one_step_is_singular() {
    let out = xval(&["run", "pendulum", "--dt", "0.5", "--t-end", "0.5"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("horizon 0.5 s (1 step)"), "{text}");
    assert!(!text.contains("1 steps"), "{text}");
}

/// `--csv` into a FIFO writes into it, and through a symlink to its target: neither is
/// replaced by a regular file. (A FIFO of the test's own, not /dev/null: a regression must not
/// replace a device of the machine.)
#[test]
fn outputs_go_through_fifos_and_symlinks() {
    use std::os::unix::fs::FileTypeExt;
    let args = ["run", "pendulum", "--t-end", "0.1", "--csv"];
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("csv-through-link");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo");
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = xval(&[&args[..], &[fifo.to_str().unwrap()]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced");
    assert!(reader.join().unwrap().starts_with("t,"));
    std::os::unix::fs::symlink("target.csv", dir.join("link.csv")).unwrap();
    let link = dir.join("link.csv");
    let out = xval(&[&args[..], &[link.to_str().unwrap()]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let csv = std::fs::read_to_string(dir.join("target.csv")).unwrap();
    assert!(csv.starts_with("t,"), "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `xval baseline` run from another directory finds the workspace's baselines and says where.
#[test]
fn baseline_from_another_directory_finds_the_workspace() {
    let out = Command::new(env!("CARGO_BIN_EXE_xval"))
        .args(["baseline", "integrator"])
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let wanted = format!(
        "baselines in {}/tests/baselines",
        env!("CARGO_MANIFEST_DIR")
    );
    assert!(stdout.starts_with(&wanted), "{stdout}");
    assert!(!stdout.contains("MISSING"), "{stdout}");
}

/// A report into an older report's directory leaves only its own files: the older report's
/// CSVs and `timings.json` (now `--no-timings`) go, a file xval did not write stays.
#[test]
fn a_report_removes_only_the_stale_files_xval_wrote() {
    let base = Path::new(env!("CARGO_TARGET_TMPDIR")).join("stale-report");
    let _ = std::fs::remove_dir_all(&base);
    let scenarios = base.join("scenarios");
    std::fs::create_dir_all(&scenarios).unwrap();
    let scenario = |flavour: &str| {
        std::fs::write(
            scenarios.join("a.toml"),
            format!("system = \"pendulum\"\nflavour = \"{flavour}\"\nhorizon = 0.5\n"),
        )
        .unwrap();
    };
    let out = base.join("report");
    let report = |extra: &[&str]| {
        let mut args = vec![
            "report",
            "--quiet",
            "--scenarios",
            scenarios.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = xval(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let files = || {
        let mut names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    scenario("multibody");
    report(&["--csv"]);
    assert!(out.join("csv/pendulum-multibody.csv").is_file());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    scenario("impulse");
    report(&["--no-timings"]);
    assert_eq!(
        files(),
        [
            ".xval-manifest",
            "index.html",
            "notes.txt",
            "report.json",
            "summary.md"
        ]
    );
    assert_eq!(
        std::fs::read_to_string(out.join(".xval-manifest")).unwrap(),
        "index.html\nreport.json\nsummary.md\n"
    );
    let _ = std::fs::remove_dir_all(&base);
}
