//! The inverted rod pendulum: the dynamic model (exercise 1.5), the kinematic model and the
//! high-gain loop (1.6).

use analytic::Method;
use analytic::systems::cart_pole::CartPoleParams;
use rapier_scenes::EngineSettings;

use crate::error::ScenarioError;
use crate::run::{RunOptions, run};
use crate::scenario::{Resolved, Scenario};
use crate::stats::max_abs_diff;
use crate::study::{Cell, StudyResult};
use crate::systems::toolkit::{
    Outcome, Side, fit, overrides, resolve, slope_finding, stepper, track,
};

/// The step of the author's simulation scripts, s (explicit Euler).
pub const AUTHOR_DT: f64 = 0.01;

/// One row of the invariants study: a side at a step.
struct Row {
    label: &'static str,
    side: Side,
    dt: f64,
}

const INVARIANT_ROWS: &[Row] = &[
    Row {
        label: "DOP853 reference, rtol = atol = 1e-12",
        side: Side::Reference,
        dt: AUTHOR_DT,
    },
    Row {
        label: "explicit Euler, dt = 0.01 (the author's scripts)",
        side: Side::Integrator(Method::ExplicitEuler),
        dt: AUTHOR_DT,
    },
    Row {
        label: "semi-implicit Euler, dt = 0.01",
        side: Side::Integrator(Method::SemiImplicitEuler),
        dt: AUTHOR_DT,
    },
    Row {
        label: "RK4, dt = 0.01",
        side: Side::Integrator(Method::Rk4),
        dt: AUTHOR_DT,
    },
    Row {
        label: "Rapier impulse, dt = 0.01, 4 substeps",
        side: Side::Flavour("impulse"),
        dt: AUTHOR_DT,
    },
    Row {
        label: "Rapier multibody, dt = 0.01, 4 substeps",
        side: Side::Flavour("multibody"),
        dt: AUTHOR_DT,
    },
    Row {
        label: "Rapier impulse, dt = 1/60, 4 substeps",
        side: Side::Flavour("impulse"),
        dt: 1.0 / 60.0,
    },
    Row {
        label: "Rapier multibody, dt = 1/60, 4 substeps",
        side: Side::Flavour("multibody"),
        dt: 1.0 / 60.0,
    },
];

/// The default swing's energy and horizontal momentum along each side, and what the author's
/// explicit Euler at dt = 0.01 does to them.
pub(crate) fn invariants(quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut euler_gain = None;
    for row in INVARIANT_ROWS {
        let r = resolve("cart-pole", |s| {
            s.engine = EngineSettings::with_dt(row.dt);
            if quick {
                s.horizon /= 4.0;
            }
        })?;
        let p = CartPoleParams::from_params(&r.params);
        let (e0, p0) = (
            r.model.energy(&r.initial_state).unwrap_or(0.0),
            p.horizontal_momentum(&r.initial_state),
        );
        let scale = r.model.energy_scale();
        let (mut energy, mut momentum, mut last) = (0.0f64, 0.0f64, 0.0);
        let mut sides = [stepper(&r, Side::Reference)?, stepper(&r, row.side)?];
        let outcome = track(&r, &mut sides, |_, x| {
            let e = (r.model.energy(&x[1]).unwrap_or(e0) - e0) / scale;
            energy = energy.max(e.abs());
            last = e;
            momentum = momentum.max((p.horizontal_momentum(&x[1]) - p0).abs());
            max_abs_diff(&x[0], &x[1])
        });
        if row.side == Side::Integrator(Method::ExplicitEuler) {
            euler_gain = outcome.value().map(|_| last);
        }
        let finished = |v: f64| match outcome {
            Outcome::Finished(_) => Cell::Number(v),
            Outcome::Diverged(_) => Cell::Text("—".into()),
        };
        rows.push(vec![
            Cell::from(row.label),
            outcome.cell(),
            finished(energy),
            finished(last),
            finished(momentum),
        ]);
    }
    let horizon = resolve("cart-pole", |s| {
        if quick {
            s.horizon /= 4.0;
        }
    })?
    .horizon;
    if let Some(gain) = euler_gain {
        findings.push(format!(
            "explicit Euler at dt = 0.01, as in the author's scripts, {} energy: {gain:+.3e}·mgℓ \
             in {horizon} s (expected to gain: its amplification factor exceeds 1 on an \
             oscillation)",
            if gain > 0.0 { "gains" } else { "loses" }
        ));
    }
    Ok(StudyResult {
        system: "cart-pole",
        name: "invariants",
        title: "energy and horizontal momentum of the free swing, by integrator and engine",
        columns: [
            "side",
            "max state error",
            "max |ΔE|/mgℓ",
            "final ΔE/mgℓ",
            "max |Δp|, N·s",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        pass: Some(euler_gain.is_some_and(|g| g > 0.0)),
        findings,
    })
}

/// Gains of the high-gain sweep, N per m/s²: 10 to 10⁵ in half decades (three when quick).
fn loop_gains(quick: bool) -> Vec<f64> {
    let steps: Vec<i32> = if quick {
        vec![2, 6, 10]
    } else {
        (2..=10).collect()
    };
    steps
        .into_iter()
        .map(|j| 10f64.powf(j as f64 / 2.0))
        .collect()
}

/// The high-gain loop's scenario at gain `k`, and the kinematic one it should become.
fn loop_pair(k: f64, quick: bool) -> Result<(Resolved, Resolved), ScenarioError> {
    let shorten = |s: &mut Scenario| {
        if quick {
            s.horizon /= 4.0;
        }
    };
    // Without the impulse joints' stabilisation pass: with it the kinematic scene alone is off
    // by ~0.6 (see the kinematic model's `stabilisation` study), which would hide the trend.
    let looped = resolve("cart-pole-high-gain", |s| {
        s.params = overrides(&[("K", k)]);
        s.engine.stabilization_iterations = 0;
        shorten(s);
    })?;
    let kinematic = resolve("cart-pole-kinematic", |s| {
        s.initial_state = looped.initial_state.clone();
        s.input = looped.input.clone();
        s.engine = looped.engine;
        shorten(s);
    })?;
    Ok((looped, kinematic))
}

/// The loop's side, the kinematic side it is compared with, and the column's label.
const LOOP_COLUMNS: [(&str, Side, Side); 3] = [
    ("models (DOP853)", Side::Reference, Side::Reference),
    (
        "Rapier impulse loop vs kinematic scene",
        Side::Flavour("impulse"),
        Side::Flavour("kinematic-carriage"),
    ),
    (
        "Rapier multibody loop vs kinematic scene",
        Side::Flavour("multibody"),
        Side::Flavour("kinematic-carriage"),
    ),
];

/// `max |x_loop − x_kinematic|` over the horizon at gain `k`.
fn loop_divergence(
    k: f64,
    looped: Side,
    kinematic: Side,
    quick: bool,
) -> Result<Outcome, ScenarioError> {
    let (a, b) = loop_pair(k, quick)?;
    let mut sides = [stepper(&a, looped)?, stepper(&b, kinematic)?];
    Ok(track(&a, &mut sides, |_, x| max_abs_diff(&x[0], &x[1])))
}

/// `u = K(a − ẍ)` around the dynamic model: how far the looped system is from the kinematic
/// model, as K grows, on the analytic side and in Rapier.
///
/// Rapier's two scenes realise the carriage's motion differently (the loop's motor reaches its
/// target speed within the step, semi-implicit-Euler-like; the kinematic carriage moves at the
/// step's mean speed), so their divergence levels off at a floor of the engine's own
/// discretisation as K grows; the slope is fitted over the gains where the divergence is at
/// least ten times that floor, and the floor is reported.
pub(crate) fn high_gain_sweep(quick: bool) -> Result<StudyResult, ScenarioError> {
    let gains = loop_gains(quick);
    let mut errors = vec![Vec::new(); LOOP_COLUMNS.len()];
    let mut rows = Vec::new();
    for &k in &gains {
        let mut row = vec![Cell::Number(k)];
        for (c, (_, looped, kinematic)) in LOOP_COLUMNS.iter().enumerate() {
            let outcome = loop_divergence(k, *looped, *kinematic, quick)?;
            errors[c].push(outcome.value());
            row.push(outcome.cell());
        }
        rows.push(row);
    }
    let mut findings = Vec::new();
    let mut analytic = None;
    for (c, (label, ..)) in LOOP_COLUMNS.iter().enumerate() {
        let what = format!("max |x_loop − x_kinematic| ({label})");
        if c == 0 {
            let f = fit(&gains, &errors[c]);
            analytic = f.map(|f| f.slope);
            findings.push(slope_finding(&what, "K", f));
            continue;
        }
        let floor = errors[c]
            .iter()
            .flatten()
            .fold(f64::INFINITY, |m, &e| m.min(e));
        let above: Vec<Option<f64>> = errors[c]
            .iter()
            .map(|e| e.filter(|&e| e >= 10.0 * floor))
            .collect();
        findings.push(format!(
            "{} where it exceeds 10× its floor; floor {floor:.3e} (the two scenes' discretisations)",
            slope_finding(&what, "K", fit(&gains, &above))
        ));
    }
    let pass = analytic.is_some_and(|s| (-1.1..=-0.9).contains(&s));
    findings.push(format!(
        "expected ∝ K^-1 for the models (ẍ − a = O((M + m·sin²θ)/K)): {}",
        if pass { "yes" } else { "NO" }
    ));
    findings.push(sampled_limit(quick)?);
    let mut header = vec!["K".to_string()];
    header.extend(LOOP_COLUMNS.iter().map(|(label, ..)| label.to_string()));
    Ok(StudyResult {
        system: "cart-pole-high-gain",
        name: "gain-sweep",
        title: "the loop u = K(a − ẍ) against the kinematic model, as K grows",
        columns: header,
        rows,
        findings,
        pass: Some(pass),
    })
}

/// The digital loop (ẍ from the previous step) just below and above its stability limit
/// `K = M + m·sin²θ` (between `M` and `M + m`): at `M/2` and at `2(M + m)`.
fn sampled_limit(quick: bool) -> Result<String, ScenarioError> {
    let p = CartPoleParams::from_params(
        &Scenario::default_for("cart-pole-high-gain")?
            .resolve()?
            .params,
    );
    let mut words = Vec::new();
    for k in [0.5 * p.M, 2.0 * (p.M + p.m)] {
        let outcome = loop_divergence(
            k,
            Side::Flavour("sampled"),
            Side::Flavour("kinematic-carriage"),
            quick,
        )?;
        words.push(match outcome {
            Outcome::Finished(e) => format!("{e:.3e} m at K = {k}"),
            Outcome::Diverged(t) => format!("diverged at t = {t:.3} s at K = {k}"),
        });
    }
    Ok(format!(
        "the sampled loop's divergence from the kinematic scene: {} (M/2), {} (2(M + m)) — its \
         pole −K/(M + m·sin²θ) limits it to K < M + m·sin²θ, where ẍ is far from a",
        words[0], words[1]
    ))
}

/// The impulse-joint scenes of the cart-pole family in their default scenarios, with Rapier's
/// default stabilisation pass (1 iteration) and without it (0).
pub(crate) fn stabilisation(quick: bool) -> Result<StudyResult, ScenarioError> {
    let cases: [(&str, &str); 3] = [
        ("cart-pole-kinematic", "kinematic-carriage"),
        ("cart-pole-high-gain", "impulse"),
        ("cart-pole", "impulse"),
    ];
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    for (system, flavour) in cases {
        let mut errors = [0.0; 2];
        for (i, iterations) in [1, 0].into_iter().enumerate() {
            let mut scenario = Scenario::default_for(system)?;
            scenario.flavour = Some(flavour.to_string());
            scenario.engine.stabilization_iterations = iterations;
            if quick {
                scenario.horizon /= 4.0;
            }
            errors[i] = run(&scenario.resolve()?, RunOptions::default())?
                .metrics
                .engine
                .error
                .max;
        }
        rows.push(vec![
            Cell::from(format!("{system} ({flavour})")),
            Cell::Number(errors[0]),
            Cell::Number(errors[1]),
        ]);
        findings.push(format!(
            "{system} ({flavour}): the stabilisation pass multiplies the error by {:.1}",
            errors[0] / errors[1]
        ));
    }
    Ok(StudyResult {
        system: "cart-pole-kinematic",
        name: "stabilisation",
        title: "impulse joints of the cart-pole family with and without the stabilisation pass",
        columns: [
            "scene (default scenario)",
            "max error, 1 stabilisation iteration (Rapier's default)",
            "max error, 0 iterations",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: None,
    })
}
