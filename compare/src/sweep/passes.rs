//! One pass of a sweep's harness side, and the reference's own error and scales it is measured
//! with.

use std::time::Instant;

use analytic::{Method, Stepper, Tolerance};

use crate::accuracy::AccuracyTracker;
use crate::error::ScenarioError;
use crate::resolved::Resolved;
use crate::scenario::BLOW_UP;
use crate::stats::max_abs_diff;

use super::results::{SideKind, SweepPoint};

/// Each state component's scale over `scenario`'s horizon at its own dt (the reference's
/// range, or what [`crate::accuracy`] falls back to), or the declared one.
pub(super) fn reference_scales(scenario: &Resolved) -> Vec<f64> {
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let mut tracker = AccuracyTracker::new(x0);
    let mut reference = model.reference(scenario.engine.dt, scenario.reference);
    if reference.reset(0.0, x0).is_ok() {
        let (mut u, mut x) = (vec![0.0; model.info().m()], vec![0.0; x0.len()]);
        for k in 0..scenario.ticks {
            scenario.sample_input(k as f64 * scenario.engine.dt, &mut u);
            if reference.step(&u).is_err() {
                break;
            }
            reference.state(&mut x);
            tracker.observe_reference(&x);
        }
    }
    tracker
        .scales(model.info().states, scenario.reference)
        .into_iter()
        .map(|(s, _)| s)
        .collect()
}

/// `max_i |a_i − b_i| / s_i`.
pub(super) fn scaled_diff(a: &[f64], b: &[f64], scales: &[f64]) -> f64 {
    (0..a.len()).fold(0.0f64, |m, i| m.max((a[i] - b[i]).abs() / scales[i]))
}

/// The reference's own error at the horizon at step `dt`: against a reference 100× tighter
/// (at least round-off, `ε·‖x(T)‖∞`). Where the tighter one fails, the tolerance itself. Both
/// as `max_i |Δ_i|` and in each component's scale (`max_i |Δ_i| / s_i`).
pub(super) fn reference_error(scenario: &Resolved, dt: f64, scales: &[f64]) -> (f64, f64) {
    let tight = Tolerance {
        rtol: 1e-2 * scenario.reference.rtol,
        atol: 1e-2 * scenario.reference.atol,
    };
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let (mut a, mut b) = (
        model.reference(dt, scenario.reference),
        model.reference(dt, tight),
    );
    let fallback = scenario
        .reference
        .atol
        .max(scenario.reference.rtol * norm(x0));
    let smallest = scales.iter().copied().fold(f64::INFINITY, f64::min);
    let fallback = (fallback, fallback / smallest);
    if a.reset(0.0, x0).and_then(|()| b.reset(0.0, x0)).is_err() {
        return fallback;
    }
    let mut u = vec![0.0; model.info().m()];
    for k in 0..(scenario.horizon / dt).round() as u64 {
        scenario.sample_input(k as f64 * dt, &mut u);
        if a.step(&u).and_then(|()| b.step(&u)).is_err() {
            return fallback;
        }
    }
    let (mut xa, mut xb) = (vec![0.0; x0.len()], vec![0.0; x0.len()]);
    a.state(&mut xa);
    b.state(&mut xb);
    let apart = xa
        .iter()
        .zip(&xb)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    let round_off =
        (0..xb.len()).fold(0.0f64, |m, i| m.max(f64::EPSILON * xb[i].abs() / scales[i]));
    (
        apart.max(f64::EPSILON * norm(&xb)),
        scaled_diff(&xa, &xb, scales).max(round_off),
    )
}

/// `‖x‖∞`.
pub(super) fn norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Steps the reference and every harness method at `(dt, substeps)` in lockstep; returns
/// each method's point and the seconds spent stepping it.
pub(super) fn harness_pass(
    scenario: &Resolved,
    dt: f64,
    substeps: usize,
    methods: &[Method],
    scales: &[f64],
) -> Result<Vec<(SweepPoint, f64)>, ScenarioError> {
    let model = &scenario.model;
    let x0 = &scenario.initial_state;
    let n = x0.len();
    let ticks = (scenario.horizon / dt).round() as u64;
    let start_error = |e: analytic::StepError| {
        ScenarioError::field("initial_state", format!("{x0:?}"), e.to_string())
    };
    let mut reference = model.reference(dt, scenario.reference);
    reference.reset(0.0, x0).map_err(start_error)?;
    struct Lane {
        method: Method,
        stepper: Box<dyn Stepper>,
        x: Vec<f64>,
        max: f64,
        last: f64,
        last_scaled: f64,
        diverged: Option<f64>,
        spent: f64,
    }
    let mut lanes = methods
        .iter()
        .map(|&method| {
            let mut stepper = model.integrator(method, dt, substeps);
            stepper.reset(0.0, x0).map_err(start_error)?;
            Ok(Lane {
                method,
                stepper,
                x: vec![0.0; n],
                max: 0.0,
                last: 0.0,
                last_scaled: 0.0,
                diverged: None,
                spent: 0.0,
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    let (mut u, mut x_ref) = (vec![0.0; model.info().m()], vec![0.0; n]);
    for k in 0..ticks {
        scenario.sample_input(k as f64 * dt, &mut u);
        if let Err(e) = reference.step(&u) {
            // Without a reference nothing further can be measured: every lane stops here.
            for lane in lanes.iter_mut().filter(|l| l.diverged.is_none()) {
                lane.diverged = Some(e.time());
            }
            break;
        }
        reference.state(&mut x_ref);
        for lane in lanes.iter_mut().filter(|l| l.diverged.is_none()) {
            let start = Instant::now();
            let stepped = lane.stepper.step(&u);
            lane.spent += start.elapsed().as_secs_f64();
            lane.stepper.state(&mut lane.x);
            match stepped {
                Err(e) => lane.diverged = Some(e.time()),
                Ok(()) if lane.x.iter().any(|v| v.abs() > BLOW_UP) => {
                    lane.diverged = Some(lane.stepper.time());
                }
                Ok(()) => {
                    let e = max_abs_diff(&lane.x, &x_ref);
                    lane.max = lane.max.max(e);
                    lane.last = e;
                    lane.last_scaled = scaled_diff(&lane.x, &x_ref, scales);
                }
            }
        }
    }
    Ok(lanes
        .into_iter()
        .map(|l| {
            let ok = l.diverged.is_none();
            (
                SweepPoint {
                    side: l.method.name().to_string(),
                    kind: SideKind::Harness,
                    dt,
                    substeps,
                    h: dt / substeps as f64,
                    error_final: ok.then_some(l.last),
                    error_final_scaled: ok.then_some(l.last_scaled),
                    error_max: ok.then_some(l.max),
                    diverged_at: l.diverged,
                },
                l.spent,
            )
        })
        .collect())
}
