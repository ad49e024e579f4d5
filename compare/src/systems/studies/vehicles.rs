//! The vehicles seen from above: the omni robot and its tank loop (exercise 1.9), the tank
//! (1.10), the car (1.11), the car with a trailer (1.12) and the sailboat (1.13).
//!
//! Every default scenario turns (no straight lines: a wheel that cannot slip sideways is only
//! tested when the heading changes) at Rapier's default settings (dt = 1/60 s, 4 substeps).
//!
//! Studies: the convergence order of the two no-slip constraints (impulses, rail joint) of every
//! wheeled system, the tank's grip as a high-gain servo force, the sailboat's motor gain, and
//! the omni robot's scene under the book's printed tank loop.

use rapier_scenes::grip::GripMode;
use rapier_scenes::scenes::tank::TankRig;

use crate::error::ScenarioError;
use crate::local::{FINE_LADDER, LocalFlavour, LocalSpec, local};
use crate::run::{RunOptions, RunReport, run, run_with};
use crate::scenario::Scenario;
use crate::stats::{LogLogFit, fit_loglog};
use crate::study::{Cell, StudyResult};

// ---------------------------------------------------------------------------------------------
// Studies

/// Engine steps of the convergence studies, s: Rapier's default 1/60 halved and doubled.
const ORDER_DTS: [f64; 4] = [1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0];

/// The default scenario of `system` in `flavour` at `dt` (a tenth of the horizon if `quick`).
fn resolved(
    system: &str,
    flavour: &str,
    dt: f64,
    quick: bool,
) -> Result<crate::scenario::Resolved, ScenarioError> {
    let mut s = Scenario::default_for(system)?;
    s.flavour = Some(flavour.to_string());
    s.engine.dt = dt;
    if quick {
        s.horizon /= 10.0;
    }
    s.resolve()
}

/// `diverged at t = …`, or `ran` with the codes of the audit's flags, for a table cell.
fn outcome(r: &RunReport) -> Cell {
    match &r.divergence {
        Some(d) => format!("diverged at t = {:.2} s", d.t).into(),
        None if r.audit.is_empty() => "ran".into(),
        None => format!(
            "ran; audit: {}",
            r.audit
                .iter()
                .map(|f| f.code)
                .collect::<Vec<_>>()
                .join(", ")
        )
        .into(),
    }
}

fn order_words(fit: Option<LogLogFit>) -> String {
    fit.map_or("no fit".to_string(), |f| {
        format!("∝ dt^{:.2} (r² = {:.4})", f.slope, f.r2)
    })
}

/// The one-step field of `flavour` (see [`crate::local`]) at the default scenario's dt times
/// [`FINE_LADDER`], from a freshly built scene (cold) and after one warm-up step (warm).
fn one_step(system: &str, flavour: &str) -> Result<[LocalFlavour; 2], ScenarioError> {
    let scenario = resolved(
        system,
        flavour,
        Scenario::default_for(system)?.engine.dt,
        false,
    )?;
    let mut spec = LocalSpec::modest(&scenario);
    spec.dts = FINE_LADDER.iter().map(|k| k * scenario.engine.dt).collect();
    spec.flavours = vec![scenario.flavour];
    let cold = local(&scenario, &spec)?.flavours.remove(0);
    spec.warm = true;
    let warm = local(&scenario, &spec)?.flavours.remove(0);
    Ok([cold, warm])
}

/// `median field error a → b over the ladder (slope s between the two finest steps)`.
fn field_words(f: &LocalFlavour) -> String {
    let medians: Vec<f64> = f
        .steps
        .iter()
        .filter_map(|s| s.field.as_ref().map(|d| d.median))
        .collect();
    format!(
        "median field error {:.2e} → {:.2e} (∝ dt^{:.2} between the two finest steps): {}",
        medians[0],
        medians[medians.len() - 1],
        f.finest_field_slope.unwrap_or(f64::NAN),
        if f.tends_to_f {
            "tends to f"
        } else {
            "does NOT tend to f"
        }
    )
}

/// The no-slip constraint two ways — impulses at each step and a pin-slot rail re-posed each
/// step — as dt shrinks: the order at which each converges to the book's model, the
/// constraint residual (the wheels' lateral velocity, measured at the end of each step), and
/// whether one step's effective field tends to the model's `f` down to dt/64.
///
/// The two can disagree. The omni robot's rail flavour: its chassis velocity is set by the
/// wheels, so each sample's input asks the rails for a new one, and Rapier's solver (one PGS
/// pass per substep) closes the gap by a factor ≈ 7 per step whatever dt (measured field
/// error at one state: 1.3, 0.19, 0.029, 0.0042 m/s over the first four steps at every dt
/// from 1/60 to 1/3840; ≈ 100 per step with 16 PGS passes): the one-step field does not tend
/// to f, cold or warm. Yet the lag lasts a number of steps, a time ∝ dt, and the slalom's
/// error keeps falling at first order: 2.8e-2, 7.0e-3, 1.8e-3 at dt = 1/240, 1/960, 1/3840
/// (`xval run omni-robot --flavour rail --dt …`). The car's rail flavour: the front wheel
/// ends each step faster than its rail by ≈ 8.3e-3·dt m/s (4 substeps; 2.0e-3·dt with 16:
/// the joint's correction within the step), a speed the drive's setpoint does not carry into
/// the next step: a fresh scene's first step differs by that, field error ≈ 8e-3 m/s² in `v`
/// at every dt below 1/960, while warm steps converge (see `tests/it/local.rs`). Its slalom
/// converges at first order down to dt ≈ 1/3840 only (max error 1.17e-2, 6.9e-3, 4.8e-3,
/// 5.6e-3 at dt = 1/960, 1/1920, 1/3840, 1/7680, `xval run car --flavour rail --dt …`; the
/// impulse flavour 1.13e-3, 5.8e-4, 4.4e-4, 3.7e-4 — 9.7e-3, 4.8e-3, 2.4e-3, 1.2e-3 before its
/// steps started at the book's twist): `y`'s final error stays at 5.6e-3 (rail: the steering
/// servo's spring lags the wheel by `J·θ̈/K` while the rails turn the chassis within the step,
/// a `δ` error ≈ 5e-5 rad whatever dt, measured and explained in `rapier_scenes::scenes::car`)
/// and ≈ 4e-4 (impulse: a drift of ≈ −1.8e-5 m/s at dt = 1/7680 while `x`, `θ`, `δ` converge
/// at first order; 1.0e-4 with a tenth of the wheel's inertia, not yet traced).
fn grip_order(system: &'static str, quick: bool) -> Result<StudyResult, ScenarioError> {
    let dts = if quick {
        &ORDER_DTS[..3]
    } else {
        &ORDER_DTS[..]
    };
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut pass = true;
    let mut finest = Vec::new();
    for flavour in ["impulse", "rail"] {
        let (mut errors, mut residuals) = (Vec::new(), Vec::new());
        let mut unit = "";
        for &dt in dts {
            let r = run(
                &resolved(system, flavour, dt, quick)?,
                RunOptions::default(),
            )?;
            let residual = r.metrics.engine.constraint_residual_max.unwrap_or(f64::NAN);
            unit = r.metrics.engine.residual_unit;
            rows.push(vec![
                flavour.into(),
                dt.into(),
                r.metrics.engine.error.max.into(),
                residual.into(),
                outcome(&r),
            ]);
            pass &= r.divergence.is_none();
            errors.push(r.metrics.engine.error.max);
            residuals.push(residual);
        }
        let (error_fit, residual_fit) = (fit_loglog(dts, &errors), fit_loglog(dts, &residuals));
        let converges = error_fit.is_some_and(|f| f.slope >= 0.8);
        pass &= converges;
        findings.push(format!(
            "{flavour}: max state error {}, residual ({unit}) {}; at dt = {:.5} s: error {:.3e}, \
             residual {:.3e}",
            order_words(error_fit),
            order_words(residual_fit),
            dts[dts.len() - 1],
            errors[errors.len() - 1],
            residuals[residuals.len() - 1],
        ));
        finest.push(errors[errors.len() - 1]);
        let [cold, warm] = one_step(system, flavour)?;
        let dt = cold.steps[0].dt;
        findings.push(format!(
            "{flavour}, one step from {} sampled states at dt = {:.5} s … {:.3e} s: cold {}; \
             warm {}{}",
            crate::local::MODEST_SAMPLES,
            dt,
            cold.steps[cold.steps.len() - 1].dt,
            field_words(&cold),
            field_words(&warm),
            match (cold.tends_to_f, warm.tends_to_f, converges) {
                (false, false, true) => {
                    "; the trajectory converges nonetheless: what one step misses (engine \
                     state the book's x does not hold) decays within a number of steps, a time \
                     ∝ dt"
                }
                (false, true, _) => {
                    "; only a freshly built scene's first step misses: engine state the book's \
                     x does not hold, which a continued run carries"
                }
                _ => "",
            }
        ));
    }
    findings.push(format!(
        "at the finest dt the rail's error is {:.2}× the impulses'",
        finest[1] / finest[0]
    ));
    Ok(StudyResult {
        system,
        name: "grip-order",
        title: GRIP_TITLE,
        columns: ["flavour", "dt [s]", "max error", "max residual", "run"]
            .map(String::from)
            .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}

/// [`grip_order`] of each system, as the [`Study`] function pointers need.
pub(crate) fn omni_robot_grip(quick: bool) -> Result<StudyResult, ScenarioError> {
    grip_order("omni-robot", quick)
}
pub(crate) fn tank_grip(quick: bool) -> Result<StudyResult, ScenarioError> {
    grip_order("tank", quick)
}
pub(crate) fn car_grip(quick: bool) -> Result<StudyResult, ScenarioError> {
    grip_order("car", quick)
}
pub(crate) fn car_trailer_grip(quick: bool) -> Result<StudyResult, ScenarioError> {
    grip_order("car-trailer", quick)
}
pub(crate) fn sailboat_grip(quick: bool) -> Result<StudyResult, ScenarioError> {
    grip_order("sailboat", quick)
}

pub(crate) const GRIP_TITLE: &str =
    "No-slip constraint by impulses or by a rail joint: convergence as dt shrinks";

pub(crate) const SERVO_TITLE: &str =
    "Tank grip as a high-gain lateral servo force (§1.3): error against the gain, dt = 1/60 s";

/// Servo gains of the tank study, 1/s: `gain·dt` from 1/32 to 1 (dead-beat) at dt = 1/60 s,
/// then 2.5, past the stability bound `gain·dt < 2` of a force held over the step.
const SERVO_GAINS: [f64; 7] = [1.875, 3.75, 7.5, 15.0, 30.0, 60.0, 150.0];

/// The tank's lateral grip as the servo force `gain·m·(0 − v_lat)`: the book's high-gain idea.
/// The divergence from the model falls as the gain grows, until the dead-beat gain `1/dt`
/// (where the force cancels the slip of the start of the step by its end, the impulse flavour's
/// regime); beyond `2/dt` the explicit force overshoots and the slip grows until Rapier clamps
/// the velocity.
pub(crate) fn tank_servo_gain(quick: bool) -> Result<StudyResult, ScenarioError> {
    let scenario = resolved("tank", "impulse", 1.0 / 60.0, quick)?;
    let dt = scenario.engine.dt;
    let mut rows = Vec::new();
    let (mut gains, mut errors) = (Vec::new(), Vec::new());
    let mut unstable = Vec::new();
    for gain in SERVO_GAINS {
        let engine = rapier_scenes::top_view::scene::<TankRig>(
            &scenario.params,
            &scenario.engine,
            GripMode::Servo { gain },
        )?;
        let r = run_with(&scenario, engine, RunOptions::default())?;
        let error = r.metrics.engine.error.max;
        rows.push(vec![
            gain.into(),
            (gain * dt).into(),
            error.into(),
            r.metrics
                .engine
                .constraint_residual_max
                .unwrap_or(f64::NAN)
                .into(),
            outcome(&r),
        ]);
        if gain * dt <= 1.0 && r.divergence.is_none() {
            gains.push(gain);
            errors.push(error);
        }
        if gain * dt > 2.0 {
            unstable.push((r.divergence.is_some(), error));
        }
    }
    let impulse = run(&scenario, RunOptions::default())?;
    rows.push(vec![
        "impulse flavour".into(),
        "—".into(),
        impulse.metrics.engine.error.max.into(),
        impulse
            .metrics
            .engine
            .constraint_residual_max
            .unwrap_or(f64::NAN)
            .into(),
        outcome(&impulse),
    ]);
    let fit = fit_loglog(&gains, &errors);
    let monotone = errors.windows(2).all(|w| w[1] < w[0]);
    let local = |i: usize| (errors[i + 1] / errors[i]).log10() / (gains[i + 1] / gains[i]).log10();
    let findings = vec![
        format!(
            "the max state error falls {} as the gain grows: {:.3e} at gain·dt = {:.4} to \
             {:.3e} at gain·dt = {:.4}; log–log slope over these gains {:.2} (r² = {:.4}), \
             {:.2} between the two highest",
            if monotone {
                "monotonically"
            } else {
                "(not monotonically)"
            },
            errors[0],
            gains[0] * dt,
            errors[errors.len() - 1],
            gains[gains.len() - 1] * dt,
            fit.map_or(f64::NAN, |f| f.slope),
            fit.map_or(f64::NAN, |f| f.r2),
            local(errors.len() - 2),
        ),
        format!(
            "at gain·dt = 1 (dead-beat) the error is {:.3e}, the impulse flavour's {:.3e}",
            errors_at(&rows, 1.0),
            impulse.metrics.engine.error.max
        ),
        format!(
            "at gain·dt = {} > 2 the held force overshoots: error {}, {} (Rapier's velocity \
             clamp bounds the blow-up)",
            SERVO_GAINS[SERVO_GAINS.len() - 1] * dt,
            rows[SERVO_GAINS.len() - 1][2],
            rows[SERVO_GAINS.len() - 1][4]
        ),
    ];
    let dead_beat = errors_at(&rows, 1.0);
    let blew_up = unstable
        .iter()
        .all(|&(diverged, error)| diverged || error > 10.0 * dead_beat);
    let pass = monotone && blew_up;
    Ok(StudyResult {
        system: "tank",
        name: "servo-gain",
        title: SERVO_TITLE,
        columns: ["gain [1/s]", "gain·dt", "max error", "max residual", "run"]
            .map(String::from)
            .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}

/// The max error of the servo row whose `gain·dt` is `gain_dt`.
fn errors_at(rows: &[Vec<Cell>], gain_dt: f64) -> f64 {
    rows.iter()
        .find(|r| matches!(r[1], Cell::Number(g) if (g - gain_dt).abs() < 1e-9))
        .and_then(|r| match r[2] {
            Cell::Number(e) => Some(e),
            Cell::Text(_) => None,
        })
        .unwrap_or(f64::NAN)
}

pub(crate) const MOTOR_TITLE: &str =
    "Sailboat sail and rudder on velocity motors: error against the motor damping (rail keel)";

/// Damping of the sailboat's velocity motors, N·m·s/rad.
const MOTOR_DAMPINGS: [f64; 7] = [1e4, 3e4, 1e5, 3e5, 1e6, 1e7, 1e8];

/// The sail's velocity motor holds the wind's moment about the mast, `ℓ·f_v` (up to ~2 kN·m at
/// the author's parameters), and lags by `ℓ·f_v/D`: the sail angle `δv` drifts off `∫u1`. The
/// error falls as `1/D` until the step's own first-order error takes over.
pub(crate) fn sailboat_motor_gain(quick: bool) -> Result<StudyResult, ScenarioError> {
    let scenario = resolved("sailboat", "rail", 1.0 / 60.0, quick)?;
    let mut rows = Vec::new();
    let (mut dampings, mut sail_errors) = (Vec::new(), Vec::new());
    for damping in MOTOR_DAMPINGS {
        let engine = rapier_scenes::scenes::sailboat::with_motor_damping(
            &scenario.params,
            &scenario.engine,
            GripMode::Rail,
            damping,
        )?;
        let r = run_with(&scenario, Box::new(engine), RunOptions::default())?;
        let component = |name: &str| {
            r.metrics
                .engine
                .error
                .components
                .iter()
                .find(|c| c.name == name)
                .map_or(f64::NAN, |c| c.max)
        };
        let (sail, rudder) = (component("delta_v"), component("delta_g"));
        rows.push(vec![
            damping.into(),
            sail.into(),
            rudder.into(),
            r.metrics.engine.error.max.into(),
            outcome(&r),
        ]);
        if r.divergence.is_none() {
            dampings.push(damping);
            sail_errors.push(sail);
        }
    }
    // error ≈ floor + lag: the lag is the excess over the stiffest motor's error (the floor,
    // the step's own error), fitted where it is at least the floor.
    let floor = sail_errors.last().copied().unwrap_or(f64::NAN);
    let (lag_d, lag): (Vec<f64>, Vec<f64>) = dampings
        .iter()
        .zip(&sail_errors)
        .filter(|&(_, &e)| e - floor >= floor)
        .map(|(&d, &e)| (d, e - floor))
        .unzip();
    let fit = fit_loglog(&lag_d, &lag);
    let findings = vec![
        format!(
            "δv error − floor ∝ D^{:.2} (r² = {:.4}, over the {} dampings where it exceeds the \
             floor): the motor's lag ℓ·f_v/D",
            fit.map_or(f64::NAN, |f| f.slope),
            fit.map_or(f64::NAN, |f| f.r2),
            lag_d.len()
        ),
        format!(
            "floor: δv error {floor:.3e} rad at D = {:e}, the first-order error of the step \
             (the rudder, whose water force acts at its pivot, has no moment to hold)",
            MOTOR_DAMPINGS[MOTOR_DAMPINGS.len() - 1]
        ),
    ];
    Ok(StudyResult {
        system: "sailboat",
        name: "motor-gain",
        title: MOTOR_TITLE,
        columns: [
            "damping [N·m·s]",
            "δv max error",
            "δg max error",
            "max error",
            "run",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(fit.is_some_and(|f| f.slope <= -0.5)),
    })
}

pub(crate) const LOOP_TITLE: &str =
    "Omni robot scene under the loop with 1/r and under the book's printed loop, vs the tank model";

/// Both sides of the loop check: the omni robot's scene driven by `ω = (1/r)·A(θ)·(…)` follows
/// the tank model; driven by the book's printed `ω = A(θ)·(…)` it moves `r` times too slowly
/// (the derivation check reports the same of the analytic variants).
pub(crate) fn omni_tank_printed_loop(quick: bool) -> Result<StudyResult, ScenarioError> {
    let scenario = resolved("omni-tank", "impulse", 1.0 / 60.0, quick)?;
    let derived = run(&scenario, RunOptions::default())?;
    let printed_engine = rapier_scenes::scenes::omni_robot::under_printed_controller(
        &scenario.params,
        &scenario.engine,
        GripMode::Impulse,
    )?;
    let printed = run_with(&scenario, Box::new(printed_engine), RunOptions::default())?;
    let row = |name: &str, r: &RunReport| {
        let c = &r.metrics.engine.error.components;
        vec![
            name.into(),
            c[0].max.into(),
            c[1].max.into(),
            c[2].max.into(),
            r.metrics.engine.error.max.into(),
        ]
    };
    let (d, p) = (
        derived.metrics.engine.error.max,
        printed.metrics.engine.error.max,
    );
    let r = scenario.params.get("r");
    Ok(StudyResult {
        system: "omni-tank",
        name: "printed-loop",
        title: LOOP_TITLE,
        columns: [
            "controller",
            "x max error",
            "y max error",
            "θ max error",
            "max error",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![
            row("ω = (1/r)·A(θ)·(v cos θ, v sin θ, u1)", &derived),
            row("ω = A(θ)·(v cos θ, v sin θ, u1), as printed", &printed),
        ],
        findings: vec![format!(
            "with r = {r} the printed loop misses the tank model by {p:.3e} (max over the \
             state), the loop with 1/r by {d:.3e}: the book's loop is right only for its printed \
             robot model, which drops r"
        )],
        pass: Some(d < 0.1 * p),
    })
}
