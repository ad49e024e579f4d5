//! The accuracy verdict (issue 12 §1b, §6) and the comparator checking itself (§3): known
//! errors planted in one side must come out of every metric exactly, planted model errors must
//! flip the verdict, and nothing non-finite passes.

use analytic::{AuditFlag, StepError, Stepper};
use compare::accuracy::ScaleFrom;
use compare::{RunOptions, Scenario, Verdict};

use crate::support::xval;

/// A second formulation that is the scenario's own converged reference, except that at tick
/// `at` (1-based) it reports component `i` off by `delta`: every metric then knows exactly what
/// it must report.
struct Planted {
    inner: Box<dyn Stepper>,
    ticks: u64,
    at: u64,
    i: usize,
    delta: f64,
}

impl Stepper for Planted {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.ticks = 0;
        self.inner.reset(t, x)
    }
    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.ticks += 1;
        self.inner.step(u)
    }
    fn state(&self, x: &mut [f64]) {
        self.inner.state(x);
        if self.ticks == self.at {
            x[self.i] += self.delta;
        }
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn dt(&self) -> f64 {
        self.inner.dt()
    }
    fn audit(&self) -> Vec<AuditFlag> {
        Vec::new()
    }
}

fn pendulum(horizon: f64) -> compare::Resolved {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.horizon = horizon;
    s.resolve().unwrap()
}

#[test]
fn a_known_error_planted_at_one_tick_comes_out_of_every_metric_exactly() {
    // The pendulum (exercise 1.4), free from q = 0.5: its reference as the "engine", with
    // qdot reported 0.02 rad/s off at tick 75 of 120 (t = 1.25 s at dt = 1/60).
    let s = pendulum(2.0);
    assert_eq!(s.ticks, 120);
    let (at, i, delta) = (75u64, 1usize, 0.02);
    let engine = Planted {
        inner: s.model.reference(s.engine.dt, s.reference),
        ticks: 0,
        at,
        i,
        delta,
    };
    let r = compare::run::run_with(&s, Box::new(engine), RunOptions::default()).unwrap();
    // The state at that tick, and the error the plant makes there in f64: (x + δ) − x.
    let x_at = {
        let mut reference = s.model.reference(s.engine.dt, s.reference);
        reference.reset(0.0, &s.initial_state).unwrap();
        for _ in 0..at {
            reference.step(&[0.0]).unwrap();
        }
        let mut x = vec![0.0; 2];
        reference.state(&mut x);
        x
    };
    let delta = (x_at[i] + delta) - x_at[i];
    let e = &r.metrics.engine.error;
    // The reference is bit-identical to the run's own: every other tick's error is exactly 0.
    assert_eq!(e.components[0].max, 0.0);
    assert_eq!(e.components[0].rms, 0.0);
    assert_eq!(e.components[i].max, delta);
    assert_eq!(e.components[i].last, 0.0);
    assert_eq!(e.components[i].rms, (delta * delta / 120.0).sqrt());
    assert_eq!(e.max, delta);
    assert_eq!(e.t_max, at as f64 * s.engine.dt);
    assert_eq!(e.last, 0.0);
    // Overall RMS: mean over ticks of the mean over the 2 components.
    assert_eq!(e.rms, (delta * delta / 2.0 / 120.0).sqrt());
    // The energy offset the plant makes at that tick, E(x + δ e_qdot) − E(x), over the scale:
    // the reference's own drift (≈ 1e-15) is the only other contribution.
    let mut planted = x_at.clone();
    planted[i] += delta;
    let e0 = s.model.energy(&s.initial_state).unwrap();
    let offset = (s.model.energy(&planted).unwrap() - e0).abs() / s.model.energy_scale();
    let drift = r.metrics.engine.energy_drift.unwrap();
    let reference_drift = r.metrics.reference_energy_drift.unwrap().max;
    assert!(reference_drift < 1e-12, "{reference_drift:e}");
    assert_eq!(drift.max, offset, "the planted energy offset");
    assert!(drift.last <= reference_drift);
    // The accuracy: qdot's error over its reference range, q's exactly 0.
    let a = &r.accuracy;
    assert_eq!(a.components[i].error, delta);
    assert_eq!(a.components[0].error, 0.0);
    assert_eq!(a.components[i].scale_from, ScaleFrom::ReferenceRange);
    assert_eq!(
        a.components[i].relative,
        delta / a.components[i].scale,
        "{a:?}"
    );
    // δ = 0.02 rad/s against qdot's range of about 3 rad/s is 0.6 %: a pass at 1 %, a fail
    // at 0.1 %.
    assert_eq!(a.verdict, Verdict::Pass, "{a:?}");
    let mut strict = Scenario::default_for("pendulum").unwrap();
    strict.horizon = 2.0;
    strict.tolerances.accuracy = 1e-3;
    let strict = strict.resolve().unwrap();
    let engine = Planted {
        inner: strict.model.reference(strict.engine.dt, strict.reference),
        ticks: 0,
        at,
        i,
        delta,
    };
    let r = compare::run::run_with(&strict, Box::new(engine), RunOptions::default()).unwrap();
    assert_eq!(r.verdict, Verdict::Fail);
    assert_eq!(r.failures.len(), 1, "{:?}", r.failures);
    assert!(r.failures[0].starts_with("qdot: "), "{:?}", r.failures);
}

/// The multibody pendulum scene, built with `g` scaled by `factor`, against the model with the
/// book's g: a wrong model (or scene) of known size.
fn pendulum_with_g(factor: f64, tolerance: f64) -> compare::RunReport {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.flavour = Some("multibody".into());
    s.tolerances.accuracy = tolerance;
    let s = s.resolve().unwrap();
    let mut params = s.params.clone();
    params.set("g", params.get("g") * factor).unwrap();
    let engine = (s.flavour.build)(&params, &s.engine).unwrap();
    compare::run::run_with(&s, engine, RunOptions::default()).unwrap()
}

#[test]
fn a_model_with_g_half_a_percent_wrong_fails_the_accuracy_verdict() {
    // Measured: the multibody pendulum's q error is 3.42e-3 of its range with the book's g
    // (a pass at the default 1 %); with g 0.5 % off the phase slips by ~0.25 % per period
    // and q's error reaches 10 % of its range within the 20 s.
    let right = pendulum_with_g(1.0, compare::accuracy::DEFAULT_TOLERANCE);
    assert_eq!(right.verdict, Verdict::Pass, "{:?}", right.failures);
    let wrong = pendulum_with_g(1.005, compare::accuracy::DEFAULT_TOLERANCE);
    assert_eq!(wrong.verdict, Verdict::Fail, "{:?}", wrong.accuracy);
    assert!(wrong.failures.iter().any(|f| f.starts_with("q: ")));
    // The band verdict (0.25 rad, mixed units) let this wrong model pass (issue 12).
    assert_eq!(wrong.band_verdict, Verdict::Pass);
}

/// The scenario's own reference, reporting a constraint residual that is not finite: a
/// metric the state does not show (the state stays finite, so no divergence is detected).
struct InfiniteResidual(Box<dyn Stepper>);

impl Stepper for InfiniteResidual {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), StepError> {
        self.0.reset(t, x)
    }
    fn step(&mut self, u: &[f64]) -> Result<(), StepError> {
        self.0.step(u)
    }
    fn state(&self, x: &mut [f64]) {
        self.0.state(x)
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn dt(&self) -> f64 {
        self.0.dt()
    }
    fn constraint_residual(&self) -> Option<f64> {
        Some(f64::INFINITY)
    }
}

#[test]
fn a_non_finite_metric_never_passes() {
    // ℓ = 1e200 (the energy m g ℓ (1 − cos q) ~1e201, its drift NaN, the verdict once `pass`)
    // is refused up front, naming the parameter and its physical range (issue 16 §3).
    let out = xval(&["run", "pendulum", "--param", "l=1e200", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("parameter l") && stderr.contains("range"),
        "{stderr}"
    );
    // A non-finite metric that gets through (here a residual of ∞ from an otherwise exact
    // engine) makes the run diverged, naming the metric; without the check it would pass.
    let s = pendulum(2.0);
    let engine = InfiniteResidual(s.model.reference(s.engine.dt, s.reference));
    let r = compare::run::run_with(&s, Box::new(engine), RunOptions::default()).unwrap();
    assert_eq!(r.verdict, Verdict::Diverged, "{:?}", r.accuracy);
    assert_eq!(r.band_verdict, Verdict::Diverged);
    let reason = r.accuracy.reason.as_deref().unwrap();
    assert!(
        reason.contains("constraint_residual") && reason.contains("non-finite"),
        "{reason}"
    );
}

#[test]
fn run_json_carries_the_accuracy_with_scale_and_tolerance_per_component() {
    let out = xval(&[
        "run",
        "pendulum",
        "--t-end",
        "2",
        "--tol",
        "0.02",
        "--json",
        "--no-timings",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let a = &v["accuracy"];
    assert_eq!(a["relative_tolerance"], 0.02);
    assert_eq!(v["scenario"]["tolerance_accuracy"], 0.02);
    let c = a["components"].as_array().unwrap();
    assert_eq!(c.len(), 2);
    for c in c {
        let (error, scale, tol) = (
            c["error"].as_f64().unwrap(),
            c["scale"].as_f64().unwrap(),
            c["tolerance"].as_f64().unwrap(),
        );
        assert_eq!(tol, 0.02 * scale);
        assert_eq!(c["relative"].as_f64().unwrap(), error / scale);
        assert!(c["unit"].is_string() && c["scale_from"].is_string());
    }
    assert_eq!(v["verdict"], a["verdict"]);
    assert!(v["band_verdict"].is_string() && v["band_failures"].is_array());
    // The text shows the same, with units.
    let text = String::from_utf8_lossy(
        &xval(&["run", "pendulum", "--t-end", "2", "--tol", "0.02"]).stdout,
    )
    .to_string();
    assert!(
        text.contains("tolerance 0.02 × each component's scale"),
        "{text}"
    );
    assert!(text.contains("rad/s (reference range)"), "{text}");
    assert!(text.contains("verdict (accuracy): "), "{text}");
}
