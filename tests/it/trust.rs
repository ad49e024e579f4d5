//! Trust horizons: the pendulum of exercise 1.4 released near its upright position (q ≈ π) is
//! unstable (λ = √(g/ℓ) = 3.13 1/s at the top); a trajectory comparison there means something
//! only within ln(tol/δ0)/λ, and the divergence must be read for what it is.

use analytic::{Params, Stepper};
use compare::trust::Growth;
use compare::{RunOptions, RunReport, Scenario, Verdict, run};
use rapier_scenes::scenes::pendulum::PendulumScene;
use rapier_scenes::{EngineSettings, Flavour, Joints, SceneError};

/// 6.5e-7 rad short of the top.
const NEAR_TOP: f64 = std::f64::consts::PI - 6.5e-7;

fn upright(q0: f64, flavour: &str) -> RunReport {
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.initial_state = vec![q0, 0.0];
    s.flavour = Some(flavour.to_string());
    run(&s.resolve().unwrap(), RunOptions::default()).unwrap()
}

#[test]
fn the_swinging_pendulum_is_judged_over_the_whole_run() {
    // Measured (`xval run pendulum --json`): λ = 0.086 1/s (perturbations grow ×5.6 in 20 s,
    // the shear of a nonlinear oscillation), horizon 304 s.
    let r = upright(0.5, "multibody");
    let t = &r.metrics.trust;
    assert!(!t.limits_run);
    assert!(t.horizon.unwrap() > 10.0 * r.scenario.horizon);
    assert_eq!(t.judged_error_max, r.metrics.engine.error.max);
    assert_eq!(t.engine_growth.kind, Growth::NoAmplification);
}

#[test]
fn near_the_top_the_horizon_limits_the_run() {
    // From 6.5e-7 rad below the top (`xval run pendulum --state 3.141592,0 --json`): λ = 2.30
    // 1/s over the trusted window, ln(0.25/1e-12)/λ = 10.9 s < 20 s (the full twin, saturated
    // on this orbit, read 1.73 1/s and 14.5 s: see the test below). The multibody (symplectic)
    // tracks within 0.013 inside it; judged there, it passes.
    let r = upright(NEAR_TOP, "multibody");
    let t = &r.metrics.trust;
    assert!(t.limits_run, "{t:?}");
    let h = t.horizon.unwrap();
    assert!((10.0..18.0).contains(&h), "horizon {h}");
    assert!(t.lambda.unwrap() > 1.0);
    assert!(t.judged_t_max <= h + r.scenario.dt);
    assert_eq!(r.band_verdict, Verdict::Pass, "{:?}", r.band_failures);
}

#[test]
fn round_off_amplified_at_the_lyapunov_rate_is_named_and_not_judged() {
    // From q = π (as an f64): the reference falls from sin(π) = 1.2e-16; the impulse engine
    // falls differently. Its error grows as perturbations do (slope 1.00) from a seed of
    // 9e-17 — round-off — and exceeds the tolerance only after the trust horizon (7.8 s; the
    // error reaches 0.25 at 11.1 s), so the state is not failed. (The engine's energy loss is
    // still judged, and fails.)
    let r = upright(std::f64::consts::PI, "impulse");
    let t = &r.metrics.trust;
    assert!(t.limits_run);
    assert_eq!(t.engine_growth.kind, Growth::RoundOff, "{t:?}");
    let slope = t.engine_growth.slope.unwrap();
    assert!((0.9..1.1).contains(&slope), "slope {slope}");
    assert!(t.exceeded_at.unwrap() > t.horizon.unwrap());
    assert!(
        r.band_failures
            .iter()
            .all(|f| !f.starts_with("state error")),
        "{:?}",
        r.band_failures
    );
}

/// The pendulum's multibody scene built with g = 9.9 instead of the model's 9.81: a model
/// error.
fn mismatched(p: &Params, s: &EngineSettings) -> Result<Box<dyn Stepper>, SceneError> {
    let mut wrong = p.clone();
    wrong.set("g", 9.9)?;
    Ok(Box::new(PendulumScene::new(&wrong, s, Joints::Multibody)?))
}

static MISMATCHED: Flavour = Flavour {
    name: "mismatched",
    doc: "multibody pendulum with g = 9.9 (the model has 9.81)",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: mismatched,
};

#[test]
fn a_model_error_is_not_read_as_amplified_discretisation() {
    // Near the top a 1 % error in g is amplified too, but from a seed far above what
    // semi-implicit Euler at the substep leaves (measured: ×17 the same-class error over the
    // growth phase, seed 1.7e-8): "beyond discretisation", with a judged error 19× the honest
    // scene's (0.242 against 0.0128).
    let mut s = Scenario::default_for("pendulum").unwrap();
    s.initial_state = vec![NEAR_TOP, 0.0];
    let mut resolved = s.resolve().unwrap();
    resolved.flavour = &MISMATCHED;
    let wrong = run(&resolved, RunOptions::default()).unwrap();
    let g = &wrong.metrics.trust.engine_growth;
    assert_eq!(g.kind, Growth::BeyondDiscretisation, "{g:?}");
    assert!(g.over_same_class.unwrap() > 10.0);
    let honest = upright(NEAR_TOP, "multibody");
    assert!(
        matches!(
            honest.metrics.trust.engine_growth.kind,
            Growth::NoAmplification | Growth::Slower | Growth::Discretisation
        ),
        "{:?}",
        honest.metrics.trust.engine_growth
    );
    assert!(wrong.metrics.trust.judged_error_max > 10.0 * honest.metrics.trust.judged_error_max);
}

/// The variational equation (`TwinMethod::Variational`, every run's) against the full twin
/// (a second DOP853 from a perturbed state, the method before issue 17). Measured on every
/// registered default scenario: horizons within 0.54 % (pendulum 304.31 → 305.95 s, segway
/// 63.62 → 63.92 s, omni-robot 513.2 → 512.3 s), exponents within 0.7 % (mass-spring, stable);
/// the test allows 5 % (the bound), ≥ 9× the largest measured difference.
///
/// Not from 6.5e-7 rad below the top (`near_the_top_the_horizon_limits_the_run`): on that
/// near-homoclinic orbit the full twin, 1e-8 away and let grow ×1e3, is wider than the orbit's
/// closest pass by the top and saturates (horizon 14.5 s, amplification 1.7e7 over the run); at
/// a separation of 1e-11 pulled back every ×3 it reads 12.2 s (1.9e16), nearer the variational
/// equation's ε → 0 limit, 10.92 s (9.4e18) at both separations. This test failed there (10.9 vs
/// 14.5 s) before that case was left out.
#[test]
fn the_variational_horizon_agrees_with_the_full_twin() {
    use compare::run::run_twin;
    use compare::trust::TwinMethod;
    for id in [
        "pendulum",
        "segway",
        "pneumatic-cylinder",
        "cart-pole",
        "omni-robot",
        "dc-motor",
    ] {
        let s = Scenario::default_for(id).unwrap();
        let r = s.resolve().unwrap();
        let [new, old] = [TwinMethod::Variational, TwinMethod::FullTwin].map(|m| {
            run_twin(&r, RunOptions::default(), m)
                .unwrap()
                .metrics
                .trust
        });
        assert_eq!(new.limits_run, old.limits_run, "{id}");
        assert_eq!(new.horizon.is_some(), old.horizon.is_some(), "{id}");
        if let (Some(a), Some(b)) = (new.horizon, old.horizon) {
            assert!(
                (a / b - 1.0).abs() < 0.05,
                "{id}: horizon {a} vs the full twin's {b}"
            );
        }
        let (a, b) = (new.lambda.unwrap(), old.lambda.unwrap());
        assert!(
            (a / b - 1.0).abs() < 0.05,
            "{id}: λ {a} vs the full twin's {b}"
        );
    }
}
