//! Helpers shared by the test modules.

use std::process::{Command, Output};

use analytic::{DynModel, Params, Stepper};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Runs the built `xval` binary.
pub fn xval(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xval"))
        .args(args)
        .output()
        .expect("xval runs")
}

/// Runs `xval` and parses its stdout as one JSON value; panics with stderr on failure.
pub fn xval_json(args: &[&str]) -> serde_json::Value {
    let out = xval(args);
    assert!(
        out.status.success(),
        "xval {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON value")
}

/// A model with default parameters and the given overrides.
pub fn model(id: &str, overrides: &[(&str, f64)]) -> Box<dyn DynModel> {
    let spec = compare::registry::model(id).unwrap();
    let overrides: Vec<(String, f64)> =
        overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    spec.build(&Params::resolve(spec.info, &overrides).unwrap(), 0)
        .unwrap()
}

/// Steps `stepper` from `x0` for `ticks` with input `u` held; returns the final state.
pub fn integrate(stepper: &mut dyn Stepper, x0: &[f64], u: &[f64], ticks: usize) -> Vec<f64> {
    stepper.reset(0.0, x0).unwrap();
    for _ in 0..ticks {
        stepper.step(u).unwrap();
    }
    let mut x = vec![0.0; x0.len()];
    stepper.state(&mut x);
    x
}

/// `max_i |a_i − b_i|`.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Runs the default scenario of `system` in `flavour` (`None`: the first), edited by `edit`.
pub fn run_default(
    system: &str,
    flavour: Option<&str>,
    edit: impl FnOnce(&mut compare::Scenario),
) -> compare::RunReport {
    let mut s = compare::Scenario::default_for(system).unwrap();
    s.flavour = flavour.map(str::to_string);
    edit(&mut s);
    compare::run(&s.resolve().unwrap(), compare::RunOptions::default()).unwrap()
}

/// Runs the study `name` of `system`.
pub fn run_study(system: &str, name: &str, quick: bool) -> compare::study::StudyResult {
    let study = compare::SYSTEMS
        .iter()
        .find(|s| s.id() == system)
        .unwrap()
        .studies
        .iter()
        .find(|s| s.name == name)
        .unwrap();
    (study.run)(quick).unwrap()
}

/// The number in a study's table cell.
pub fn number(cell: &compare::study::Cell) -> f64 {
    match cell {
        compare::study::Cell::Number(v) => *v,
        other => panic!("not a number: {other}"),
    }
}

/// For each `(arguments, needles)`: `xval` exits 2 without a panic and its stderr contains
/// every needle (the flag or field and the value).
pub fn assert_bad_input(cases: &[(&[&str], &[&str])]) {
    for (args, needles) in cases {
        let out = xval(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "xval {args:?}: {stderr}");
        assert!(
            !stderr.contains("panicked"),
            "xval {args:?} panicked: {stderr}"
        );
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "xval {args:?}: '{needle}' not in: {stderr}"
            );
        }
    }
}

/// Fields of a run report that are `null` by design when they do not apply.
const OPTIONAL: &[&str] = &[
    "energy_drift",
    "reference_energy_drift",
    "constraint_residual_max",
    "energy_scale",
    "divergence",
    "tolerance_energy",
    "variant",
    // The trust horizon's parts that do not apply to a stable or exact run.
    "trust.horizon",
    "trust.lambda",
    "trust.exceeded_at",
    "growth.seed",
    "growth.slope",
    // A component of the agreement's trajectory ladder at round-off has no slope.
    "agreement.trajectory.slopes",
];

/// Paths of the `null`s in a JSON value.
fn nulls(v: &serde_json::Value, path: &str) -> Vec<String> {
    match v {
        serde_json::Value::Null => vec![path.to_string()],
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .flat_map(|(i, x)| nulls(x, &format!("{path}[{i}]")))
            .collect(),
        serde_json::Value::Object(o) => o
            .iter()
            .flat_map(|(k, x)| nulls(x, &format!("{path}.{k}")))
            .collect(),
        _ => Vec::new(),
    }
}

/// The `null`s of a run report's JSON that are not [`OPTIONAL`]: serde_json writes a
/// non-finite f64 as `null`, so each would be a NaN or an infinity that slipped through.
pub fn unexpected_nulls(json: &serde_json::Value) -> Vec<String> {
    nulls(json, "")
        .into_iter()
        .filter(|k| {
            // `.a.b[2]` is an element of the field `.a.b`.
            let field = k
                .strip_suffix(']')
                .and_then(|s| s.rsplit_once('['))
                .map_or(k.as_str(), |(field, _)| field);
            !OPTIONAL.iter().any(|o| field.ends_with(o))
        })
        .collect()
}

/// A proptest runner of `cases` cases on a fixed seed: the same cases on every run, so that a
/// failure in CI is reproduced here.
pub fn proptest_runner(cases: u32) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

/// Two-sided regression band: `value` within `[measured / margin, measured × margin]`. A metric
/// that shrinks is a regression too (issue 12 §3): a comparator that under-reports by a factor
/// `margin` fails this as surely as an engine that got worse.
pub fn assert_band(what: &str, value: f64, measured: f64, margin: f64) {
    assert!(
        margin > 1.0 && measured > 0.0,
        "{what}: a band needs a margin > 1 and a measured value > 0"
    );
    assert!(
        value >= measured / margin && value <= measured * margin,
        "{what}: {value:e} outside [{:e}, {:e}] (measured {measured:e}, margin ×{margin})",
        measured / margin,
        measured * margin
    );
}

/// The margin of the measured-value bands in `tests/it`: the runs are deterministic (the same
/// bits on this machine), and the measured values are quoted to 3–4 digits; 5 % either way
/// absorbs the rounding and another platform's `libm` (ulp-level differences), while a 0.5 %
/// change of a parameter or a metric scaled by 0.1 falls outside.
pub const BAND: f64 = 1.05;
