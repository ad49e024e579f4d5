//! Property tests of each system's invariants (issue 9), over states and inputs proptest
//! draws from the model's sampling box:
//! - the reference conserves the energy of the conservative systems (u = 0; a model has an
//!   energy exactly where it is conserved: the damped second-order system and carriages have
//!   one only with `a1 = 0`, `alpha = 0`);
//! - superposition holds for the linear systems, `f(a·x₁ + b·x₂, a·u₁ + b·u₂) = a·f(x₁, u₁) +
//!   b·f(x₂, u₂)`;
//! - the wheeled models' vector fields satisfy their non-holonomic constraints: the rear axle
//!   (the tank's centre) does not move sideways, `ẏ·cos θ − ẋ·sin θ = 0`.
//!
//! Independent of the harness's own seeded checks (`analytic::checks`): other states, another
//! generator, and proptest shrinks a failure to a small case.

use std::cell::Cell;

use analytic::{DynModel, Params, StepError, Tolerance};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::support::{max_diff, model, proptest_runner};

/// Points of `bounds`: each coordinate drawn uniformly within its interval.
fn within(bounds: Vec<(f64, f64)>) -> impl Strategy<Value = Vec<f64>> {
    bounds
        .into_iter()
        .map(|(lo, hi)| lo..=hi)
        .collect::<Vec<_>>()
}

/// The largest `|E(t) − E(0)|` along the reference from `x0` with `u = 0` over `ticks` ticks
/// of 10 ms, relative to the model's energy scale; `None` when the trajectory leaves the
/// model's domain, or, where `may_stop`, when the reference stops near its edge.
fn energy_drift_along_reference(
    model: &dyn DynModel,
    x0: &[f64],
    ticks: usize,
    may_stop: bool,
) -> Option<f64> {
    let scale = model.energy_scale();
    let energy = |x: &[f64]| model.energy(x).expect("a conservative model has an energy");
    let mut reference = model.reference(0.01, Tolerance::TIGHT);
    reference
        .reset(0.0, x0)
        .expect("a state in the sampling box");
    let u = vec![0.0; model.info().m()];
    let mut x = x0.to_vec();
    let e0 = energy(x0);
    let mut drift = 0.0f64;
    for _ in 0..ticks {
        match reference.step(&u) {
            Ok(()) => {}
            Err(StepError::LeftDomain { .. }) => return None,
            Err(StepError::Integrator { .. }) if may_stop => return None,
            Err(e) => panic!("the reference failed from x0 = {x0:?}: {e}"),
        }
        reference.state(&mut x);
        drift = drift.max((energy(&x) - e0).abs() / scale);
    }
    Some(drift)
}

/// `(system, parameter overrides, may_stop)`.
type Conservative = (&'static str, &'static [(&'static str, f64)], bool);

/// Conservative with u = 0, with the parameters that switch their dissipation off, and whether
/// the reference may stop before the horizon (see [`energy_drift_along_reference`]).
const CONSERVATIVE: &[Conservative] = &[
    ("pendulum", &[], false),
    ("hamilton-pendulum", &[], false),
    ("cart-pole", &[], false),
    ("segway", &[], false),
    ("second-order", &[("a1", 0.0)], false),
    ("mass-spring", &[("alpha", 0.0)], false),
    // Isothermal gas, no flow: E = ½mż² + ½kz² − p·a·z·ln z is conserved (exercise 1.17). A
    // piston driven towards z = 0, where the gas force p·a grows as 1/z, leaves the domain or
    // stiffens until DOP853's step collapses (measured: at 2.7e-17 s from z = 0.019 m,
    // ż = 0.72 m/s, p = 1853 Pa): such samples are set aside.
    ("pneumatic-cylinder", &[], true),
];

/// Energy drift of the reference over 2 s, relative to the energy scale. Measured over 2000
/// sampled states per system: 5.1e-11 (the cylinder, whose gas term −p·a·z·ln z is large
/// beside its scale), 8.5e-13 (segway), ≤ 3.4e-14 (the others); the bound leaves ×20 and sits
/// far below any engine's drift (1e-4 … 1e-1). With the reference at rtol = atol = 1e-8 the
/// test fails (checked once).
const CONSERVED_TO: f64 = 1e-9;

#[test]
fn the_reference_conserves_the_energy_of_the_conservative_systems() {
    for (id, overrides, may_stop) in CONSERVATIVE {
        let model = model(id, overrides);
        let worst = Cell::new(0.0f64);
        proptest_runner(256)
            .run(&within(model.sampling_box().states), |x0| {
                let drift = energy_drift_along_reference(model.as_ref(), &x0, 200, *may_stop);
                prop_assume!(drift.is_some(), "left the domain");
                let drift = drift.unwrap_or_default();
                worst.set(worst.get().max(drift));
                prop_assert!(
                    drift <= CONSERVED_TO,
                    "{id}: energy drift {drift:.3e} of the scale from x0 = {x0:?}"
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!("{id}: worst reference energy drift {:.2e}", worst.get());
    }
}

/// Linear by the book or by the harness's superposition test (see `xval report` → linearity).
const LINEAR: &[&str] = &[
    "integrator",
    "second-order",
    "mass-spring",
    "servo-position",
    "servo-velocity",
    "servo-acceleration",
    "dc-motor",
    "rlc",
    "fibonacci",
];

/// `max_i |a_i − b_i| / (1 + max_i |b_i|)`.
fn relative_gap(a: &[f64], b: &[f64]) -> f64 {
    let size = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    max_diff(a, b) / (1.0 + size)
}

#[test]
fn superposition_holds_for_the_linear_systems() {
    for id in LINEAR {
        let model = model(id, &[]);
        let info = model.info();
        let bounds = model.sampling_box();
        let strategy = (
            within(bounds.states.clone()),
            within(bounds.inputs.clone()),
            within(bounds.states.clone()),
            within(bounds.inputs.clone()),
            -3.0..3.0f64,
            -3.0..3.0f64,
        );
        let worst = Cell::new(0.0f64);
        proptest_runner(500)
            .run(&strategy, |(x1, u1, x2, u2, a, b)| {
                let f = |x: &[f64], u: &[f64]| {
                    let mut dx = vec![0.0; info.n()];
                    model.f(0.0, x, u, &mut dx);
                    dx
                };
                let mix = |p: &[f64], q: &[f64]| -> Vec<f64> {
                    p.iter().zip(q).map(|(p, q)| a * p + b * q).collect()
                };
                let whole = f(&mix(&x1, &x2), &mix(&u1, &u2));
                let parts = mix(&f(&x1, &u1), &f(&x2, &u2));
                let gap = relative_gap(&whole, &parts);
                worst.set(worst.get().max(gap));
                // Round-off of a few products and sums: measured ≤ 7.8e-14 over 20 000 cases
                // per system (the DC motor); ×12. The fan (α·ω², exercise 1.14) put in this
                // list fails at 7.9e-4 (checked once).
                prop_assert!(
                    gap <= 1e-12,
                    "{id}: f(a·x1 + b·x2, a·u1 + b·u2) − (a·f1 + b·f2) = {gap:.3e} (relative) at \
                     a = {a}, b = {b}, x1 = {x1:?}, x2 = {x2:?}"
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!("{id}: worst superposition gap {:.2e}", worst.get());
    }
}

/// The wheeled models (1.9 – 1.12): the points that cannot slip sideways, with their velocity
/// and heading as the vector field `dx` at `x` makes them — the book's `(x, y)` (the tank's
/// centre, the omni-robot in the tank loop, the car's rear axle) along θ; the car's front axle,
/// `L` ahead, along θ + δ; the trailer's axle, `L_r` behind the hitch at `(x, y)`, along θ_r.
/// Each is derived here from rigid-body kinematics, not from the model's formulas.
fn no_slip_points(id: &str, x: &[f64], dx: &[f64]) -> Vec<(&'static str, [f64; 2], f64)> {
    let p = Params::defaults(compare::registry::model(id).expect("registered").info);
    let (theta, theta_dot) = (x[2], dx[2]);
    let mut points = vec![("(x, y)", [dx[0], dx[1]], theta)];
    let delta = match id {
        "car" => Some(x[4]),
        "car-trailer" => Some(x[5]),
        _ => None,
    };
    if let Some(delta) = delta {
        let l = p.get("L");
        let front = [
            dx[0] - l * theta.sin() * theta_dot,
            dx[1] + l * theta.cos() * theta_dot,
        ];
        points.push(("front axle", front, theta + delta));
    }
    if id == "car-trailer" {
        let (l_r, theta_r, theta_r_dot) = (p.get("L_r"), x[3], dx[3]);
        let trailer = [
            dx[0] + l_r * theta_r.sin() * theta_r_dot,
            dx[1] - l_r * theta_r.cos() * theta_r_dot,
        ];
        points.push(("trailer axle", trailer, theta_r));
    }
    points
}

/// (The omni-robot, whose rollers let it move sideways, put in this list fails at 8.9e-2 m/s:
/// checked once.)
const NON_HOLONOMIC: &[&str] = &["omni-tank", "tank", "car", "car-trailer"];

#[test]
fn the_wheeled_models_do_not_slip_sideways() {
    for id in NON_HOLONOMIC {
        let model = model(id, &[]);
        let info = model.info();
        let names: Vec<&str> = info.states.iter().map(|v| v.name).collect();
        assert_eq!(&names[..3], &["x", "y", "theta"], "{id}");
        match *id {
            "car" => assert_eq!(names[4], "delta"),
            "car-trailer" => assert_eq!((names[3], names[5]), ("theta_r", "delta")),
            _ => {}
        }
        let bounds = model.sampling_box();
        let strategy = (within(bounds.states), within(bounds.inputs));
        let worst = Cell::new(0.0f64);
        proptest_runner(2000)
            .run(&strategy, |(x, u)| {
                let mut dx = vec![0.0; info.n()];
                model.f(0.0, &x, &u, &mut dx);
                for (point, [vx, vy], heading) in no_slip_points(id, &x, &dx) {
                    let lateral = vy * heading.cos() - vx * heading.sin();
                    let speed = vx.hypot(vy);
                    worst.set(worst.get().max(lateral.abs() / (1.0 + speed)));
                    // Round-off of a few products (measured ≤ 9.2e-16 of 1 + speed over 2000
                    // cases per system, the trailer's axle; ×10). A trailer whose θ̇_r has its
                    // cos δ dropped fails (checked once).
                    if lateral.abs() > 1e-14 * (1.0 + speed) {
                        return Err(TestCaseError::fail(format!(
                            "{id}: {point} moves sideways at {lateral:.3e} m/s (speed \
                             {speed:.3e}) at x = {x:?}, u = {u:?}"
                        )));
                    }
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "{id}: worst lateral velocity {:.2e} of 1 + speed",
            worst.get()
        );
    }
}
