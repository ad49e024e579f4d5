//! Blow-ups are results: a scenario built to blow up — a huge step, a huge initial speed, a
//! tiny mass, a huge input — ends its run with the verdict `diverged`, the side and the time
//! (the event number for a discrete system), in valid JSON; a report over a directory holding
//! such a scenario still runs to its end.

use crate::support::{unexpected_nulls, xval};

/// A divergence within the first tick of 1/60 s: where in it a reference's step size
/// collapses depends on the last bits of its arithmetic.
const FIRST_TICK: (f64, f64) = (0.0, 1.0 / 60.0);

/// At `t` exactly (a whole number of ticks, up to rounding).
const fn at(t: f64) -> (f64, f64) {
    (t, t)
}

/// `(what, arguments, side, [earliest, latest] time of the divergence, text of the reason)`,
/// measured with `xval run … --json`.
type BlowUp = (
    &'static str,
    &'static [&'static str],
    &'static str,
    (f64, f64),
    &'static str,
);

/// Scenarios built to blow up: huge steps, huge initial speeds, tiny masses and inertias.
const BLOW_UPS: &[BlowUp] = &[
    (
        "huge initial speed, Rapier multibody pendulum",
        &[
            "run",
            "pendulum",
            "--flavour",
            "multibody",
            "--state",
            "0,9.9e11",
        ],
        "engine",
        at(61.0 / 60.0),
        "(q = ",
    ),
    (
        "huge initial speed, Rapier multibody cart-pole",
        &[
            "run",
            "cart-pole",
            "--flavour",
            "multibody",
            "--state",
            "0,0,9.9e11,0",
        ],
        "engine",
        at(61.0 / 60.0),
        "(x = ",
    ),
    (
        "huge step, Rapier explicit-force springs",
        &[
            "run",
            "mass-spring",
            "--flavour",
            "explicit-forces",
            "--dt",
            "1",
            "--substeps",
            "1",
            "--t-end",
            "100",
        ],
        "same-class",
        at(10.0),
        "q1 = ",
    ),
    (
        "huge step, cart-pole",
        &["run", "cart-pole", "--dt", "5", "--t-end", "100"],
        "same-class",
        at(15.0),
        "beyond the bound ±1e12",
    ),
    (
        "huge step, RLC circuit (Kirchhoff formulation)",
        &[
            "run",
            "rlc",
            "--dt",
            "0.1",
            "--substeps",
            "1",
            "--t-end",
            "100",
        ],
        "engine",
        at(1.3),
        "v = ",
    ),
    (
        "tiny mass, Rapier pneumatic cylinder",
        &[
            "run",
            "pneumatic-cylinder",
            "--flavour",
            "multibody",
            "--param",
            "m=1e-6",
        ],
        "engine",
        at(1.0 / 120.0),
        "z must be > 0",
    ),
    (
        "tiny mass, mass-spring: too stiff for the reference",
        &["run", "mass-spring", "--param", "m1=1e-12"],
        "reference",
        FIRST_TICK,
        "too fast or too stiff",
    ),
    (
        "tiny inertia, velocity servo: too stiff for the reference",
        &["run", "servo-velocity", "--param", "J=1e-9"],
        "reference",
        FIRST_TICK,
        "too fast or too stiff",
    ),
    (
        "huge speed, car: too fast for the reference",
        &["run", "car", "--state", "0,0,0,1e11,0"],
        "reference",
        FIRST_TICK,
        "too fast or too stiff",
    ),
    (
        "huge input, pendulum",
        &["run", "pendulum", "--input-signal", "constant:value=1e300"],
        "reference",
        at(0.0),
        "could not start (max |f| = 1e300)",
    ),
    (
        "the farm's register overflows (discrete)",
        &["run", "fibonacci", "--t-end", "40"],
        "engine",
        at(33.0),
        "exact integers out of range",
    ),
];

#[test]
fn blow_ups_end_diverged_with_the_time_in_valid_json() {
    for (what, args, side, (earliest, latest), reason) in BLOW_UPS {
        let mut args = args.to_vec();
        args.extend(["--json", "--no-timings"]);
        let out = xval(&args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{what}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            !stdout.contains("NaN") && !stdout.contains("Infinity"),
            "{what}: {stdout}"
        );
        let v: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
        assert_eq!(v["verdict"], "diverged", "{what}");
        let d = &v["divergence"];
        assert_eq!(d["side"], *side, "{what}: {d}");
        let t = d["t"].as_f64().unwrap();
        let slack = 1e-9 * latest.max(1.0);
        assert!(
            (earliest - slack..=latest + slack).contains(&t),
            "{what}: t = {t}, expected in [{earliest}, {latest}]"
        );
        let why = d["reason"].as_str().unwrap();
        assert!(why.contains(reason), "{what}: {why}");
        let nulls = unexpected_nulls(&v);
        assert!(nulls.is_empty(), "{what}: {nulls:?}");
    }
}

#[test]
fn a_discrete_divergence_is_told_by_its_event_number() {
    let out = xval(&["run", "fibonacci", "--t-end", "40"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("diverged: engine at k = 33: "), "{text}");
    assert!(!text.contains(" s: exact"), "{text}");
}

#[test]
fn a_report_over_a_directory_with_a_blow_up_runs_to_the_end() {
    let dir = std::env::temp_dir().join(format!("xval-blow-up-report-{}", std::process::id()));
    let out = xval(&[
        "report",
        "--quick",
        "--quiet",
        "--scenarios",
        "tests/blow-ups",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("diverged (engine at t = 1.017 s)"),
        "{table}"
    );
    let text = std::fs::read_to_string(dir.join("report.json")).unwrap();
    assert!(!text.contains("NaN") && !text.contains("Infinity"));
    let report: serde_json::Value = serde_json::from_str(&text).unwrap();
    let verdicts: Vec<&str> = report["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["verdict"].as_str().unwrap())
        .collect();
    // File-name order: pendulum-spun.toml, then pendulum.toml.
    assert_eq!(verdicts, ["diverged", "pass"]);
    for run in report["runs"].as_array().unwrap() {
        let nulls = unexpected_nulls(run);
        assert!(nulls.is_empty(), "{nulls:?}");
    }
    // The rest of the report ran: the pendulum's sweep, one-step error, front and studies.
    assert!(!report["sweeps"].as_array().unwrap().is_empty());
    assert!(!report["local_errors"].as_array().unwrap().is_empty());
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("diverged"));
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    assert!(
        summary.contains("diverged (engine at t = 1.017 s)"),
        "{summary}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The one blow-up bound suits every continuous system: it is at least 10⁶ times the largest
/// state any registered default scenario that does not diverge reaches (engine or
/// reference), so it never cuts a real trajectory short. Measured (printed with
/// `--nocapture`): the pneumatic cylinder's pressure, 1.0e5 Pa; then the high-gain cart-pole's
/// sampled flavour, 715; the DC motors' speed, 196 rad/s; every other state below 51. The one
/// default run that diverges by design, the acceleration servo's `sampled` loop (its pole
/// −k/J outside the unit circle), is stopped by the bound at t = 0.071 s.
#[test]
fn the_blow_up_bound_is_far_above_every_default_scenario() {
    let mut largest: Vec<(String, f64)> = Vec::new();
    let mut diverged = Vec::new();
    for system in compare::SYSTEMS {
        if system.model.info.kind == analytic::Kind::Discrete {
            continue;
        }
        for flavour in system.flavours {
            let mut s = (system.default_scenario)();
            s.flavour = Some(flavour.name.to_string());
            let r =
                compare::run(&s.resolve().unwrap(), compare::RunOptions { samples: 2000 }).unwrap();
            if let Some(d) = &r.divergence {
                diverged.push(format!("{} ({}) at t = {}", system.id(), flavour.name, d.t));
                continue;
            }
            let tr = r.trajectory.unwrap();
            let max = tr
                .engine
                .iter()
                .chain(&tr.reference)
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            largest.push((format!("{} ({})", system.id(), flavour.name), max));
        }
    }
    largest.sort_by(|a, b| b.1.total_cmp(&a.1));
    println!("largest |x| per default run: {largest:?}");
    assert_eq!(
        diverged,
        ["servo-acceleration (sampled) at t = 0.07083333333333333"]
    );
    for (run, max) in &largest {
        assert!(
            compare::scenario::BLOW_UP >= 1e6 * max,
            "{run}: |x| reaches {max:e}, too close to the blow-up bound"
        );
    }
}
