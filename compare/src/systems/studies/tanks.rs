//! Studies of the three containers: equilibria under constant inflows (Newton against the long
//! run and the closed form), and what the non-Lipschitz Torricelli flows do to the
//! integrators' convergence orders.

use analytic::systems::three_tanks::ThreeTanks;
use analytic::{Method, Signal, Stepper, Tolerance};

use crate::error::ScenarioError;
use crate::scenario::Scenario;
use crate::stats::{fit_loglog, max_abs_diff};
use crate::study::{Cell, StudyResult};

use super::cosim::race;

/// Title of the equilibria study.
pub(crate) const EQUILIBRIA: &str =
    "Equilibria under constant inflows: closed form, Newton, long run";

/// Title of the order study.
pub(crate) const ORDER: &str =
    "Convergence orders with the non-Lipschitz sign·√|Δh| flows (max error over 20 s)";

/// Inflow pairs `(u₁, u₂)` of the equilibria study, m³/s: the default scenario's, mirrored,
/// one-sided both ways, and equal (the equilibrium with all heights equal).
const INFLOWS: [[f64; 2]; 5] = [
    [0.05, 0.02],
    [0.02, 0.05],
    [0.0, 0.03],
    [0.03, 0.0],
    [0.04, 0.04],
];

/// Largest `|h_Newton − h*|` accepted where Newton converges: measured ≤ 5.3e-16 m
/// (`xval report`); 1e-10 m.
const NEWTON_AGREEMENT: f64 = 1e-10;

/// Largest `|h_long run − h*|` accepted after the long run: measured ≤ 2.2e-16 m (`xval
/// report`, 3000 s) and ≤ 1.3e-13 m (`--quick`, 1500 s) for unequal inflows, 1.47e-11 m and
/// 1.44e-11 m for equal ones (their reference at [`EQUAL_INFLOW_REFERENCE`]); 1e-8 m.
const LONG_RUN_AGREEMENT: f64 = 1e-8;

/// The reference of the long run to the equal-inflow equilibrium, 100× below
/// [`LONG_RUN_AGREEMENT`]. There all heights are equal, every canal sits at the non-Lipschitz
/// point Δ = 0, and DOP853 chatters across it with an amplitude of its tolerance: steps of
/// ~√tol/(a·√(2g)) whatever the accuracy asked of the smooth part. At [`Tolerance::TIGHT`]
/// (1e-12) the 3000 s run took 9.4 s of CPU — two thirds of the whole report (`perf record
/// xval report`) — and 1.9 s at 1e-10 (`timings.json`). Step counts over 3000 s without the
/// tick landing: 25.9 M at 1e-12, 4.9 M at 1e-10 (`cargo run --release -p analytic --example
/// tanks_stiff -- 3000 dop853 1e-12`). Radau IIA is no way out: at 1e-12 it ends
/// `h₁ − h₂ = 1.1e-8 m` and 7e-9 m from h* after 1500 s (`... -- 1500 radau5 1e-12`), its
/// Newton iteration on `sign·√|Δ|` being no better off than the study's.
const EQUAL_INFLOW_REFERENCE: Tolerance = Tolerance {
    rtol: 1e-10,
    atol: 1e-10,
};

fn triple(h: &[f64]) -> String {
    format!("({:.4}, {:.4}, {:.4})", h[0], h[1], h[2])
}

/// Equilibria of the three containers: closed form, Newton from the default state, and the
/// state the reference reaches after a long run from there.
pub(crate) fn equilibria(quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut pass = true;
    let mut findings = Vec::new();
    let horizon = if quick { 1500.0 } else { 3000.0 };
    for u in INFLOWS {
        let mut scenario = Scenario::default_for("three-tanks")?;
        scenario.input = u.map(|value| Signal::Constant { value }).to_vec();
        scenario.horizon = horizon;
        scenario.engine.dt = 10.0;
        let equal = u[0] == u[1];
        if equal {
            scenario.reference = EQUAL_INFLOW_REFERENCE;
        }
        let resolved = scenario.resolve()?;
        let tanks = ThreeTanks::from_params(&resolved.params);
        let h0: [f64; 3] = [
            resolved.initial_state[0],
            resolved.initial_state[1],
            resolved.initial_state[2],
        ];
        let exact = tanks
            .equilibrium_closed_form(u)
            .expect("the inflows are non-negative");
        let newton = tanks.equilibrium(u, h0, 1e-15, 100);
        let mut steppers = vec![resolved.model.reference(10.0, resolved.reference)];
        let mut last = Vec::new();
        if let Some(e) = race(&resolved, &mut steppers, |x, _| last = x[0].clone())?
            .into_iter()
            .flatten()
            .next()
        {
            return Err(ScenarioError::field(
                "three-tanks equilibria",
                format!("{u:?}"),
                e.to_string(),
            ));
        }
        let newton_error = max_abs_diff(&newton.h, &exact);
        let long_run_error = max_abs_diff(&last, &exact);
        pass &= long_run_error <= LONG_RUN_AGREEMENT;
        if !equal {
            pass &= newton.converged && newton_error <= NEWTON_AGREEMENT;
        } else {
            findings.push(format!(
                "equal inflows {u:?}: all heights equal at h* = {:.6} m, where f is not \
                 differentiable; Newton {} after {} iterations (residual {:.1e} m/s, \
                 |h − h*| = {:.1e} m) — near Δ = 0, f ≈ −c·sign(Δ)·√|Δ| and a Newton step from \
                 Δ lands near −Δ; the long run (reference at rtol = atol = {:.0e}: at Δ = 0 \
                 DOP853 chatters with steps ∝ √tol) reaches h* to {:.1e} m",
                exact[0],
                if newton.converged {
                    "converged"
                } else {
                    "stalls"
                },
                newton.iterations,
                newton.residual,
                newton_error,
                EQUAL_INFLOW_REFERENCE.rtol,
                long_run_error
            ));
        }
        rows.push(vec![
            Cell::from(format!("({}, {})", u[0], u[1])),
            triple(&exact).into(),
            newton_error.into(),
            newton.iterations.to_string().into(),
            if newton.converged { "yes" } else { "no" }.into(),
            long_run_error.into(),
        ]);
    }
    findings.insert(
        0,
        format!(
            "unequal inflows: Newton (from the default state) and a {horizon} s run of the \
             reference both land on the closed-form equilibrium (tolerances \
             {NEWTON_AGREEMENT:.0e} m and {LONG_RUN_AGREEMENT:.0e} m)"
        ),
    );
    Ok(StudyResult {
        system: "three-tanks",
        name: "equilibria",
        title: EQUILIBRIA,
        columns: [
            "(u1, u2) [m^3/s]",
            "closed form h* [m]",
            "Newton error [m]",
            "Newton iterations",
            "converged",
            "long-run error [m]",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}

/// Starts of the order study: heights apart (smooth flows), all equal (every canal at the
/// non-Lipschitz point `Δ = 0`), all empty (the outlets at `h = 0` too). Inflows (0.05, 0.02)
/// throughout.
const STARTS: [(&str, [f64; 3]); 3] = [
    ("distinct heights", [1.0, 0.5, 0.2]),
    ("equal heights", [0.5, 0.5, 0.5]),
    ("empty", [0.0, 0.0, 0.0]),
];

/// Methods and their step sizes (s): four halvings each, errors well above the reference's.
/// Semi-implicit Euler is explicit Euler here (no positions); Störmer–Verlet does not apply
/// (not separable).
const METHODS: [(Method, [f64; 4]); 2] = [
    (Method::ExplicitEuler, [0.2, 0.1, 0.05, 0.025]),
    (Method::Rk4, [1.2, 0.6, 0.3, 0.15]),
];

/// Horizon of each convergence run, s.
const ORDER_HORIZON: f64 = 20.0;

/// The order study's reference: tighter than [`Tolerance::TIGHT`], whose own error over these
/// runs (~1e-11 m) would reach RK4's smallest errors.
const ORDER_REFERENCE: Tolerance = Tolerance {
    rtol: 1e-14,
    atol: 1e-14,
};

/// Max over the ticks of the horizon of `|x − x_ref|` for `method` at `dt`.
fn order_error(
    start: [f64; 3],
    method: Method,
    dt: f64,
    reference: Tolerance,
) -> Result<f64, ScenarioError> {
    let mut scenario = Scenario::default_for("three-tanks")?;
    scenario.initial_state = start.to_vec();
    scenario.horizon = ORDER_HORIZON;
    scenario.engine.dt = dt;
    scenario.reference = reference;
    let resolved = scenario.resolve()?;
    let mut steppers: Vec<Box<dyn Stepper>> = vec![
        resolved.model.reference(dt, resolved.reference),
        resolved.model.integrator(method, dt, 1),
    ];
    let mut worst = 0.0f64;
    let failures = race(&resolved, &mut steppers, |x, _| {
        worst = worst.max(max_abs_diff(&x[0], &x[1]))
    })?;
    if let Some(e) = failures.into_iter().flatten().next() {
        return Err(ScenarioError::field(
            "three-tanks order",
            format!("{} at dt = {dt}", method.name()),
            e.to_string(),
        ));
    }
    Ok(worst)
}

/// Expected orders on the smooth start, with the accepted band.
fn expected(method: Method) -> (f64, f64) {
    match method {
        Method::Rk4 => (3.7, 4.3),
        _ => (0.9, 1.1),
    }
}

/// Convergence orders of explicit Euler and RK4 from smooth and non-Lipschitz starts.
pub(crate) fn orders(_quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut pass = true;
    // How converged the reference is near the non-Lipschitz points: the errors against it and
    // against one ten times looser differ by about the looser one's own error.
    let looser = Tolerance {
        rtol: 1e-13,
        atol: 1e-13,
    };
    let mut reference_spread = 0.0f64;
    let mut smallest = f64::INFINITY;
    for (label, start) in STARTS {
        for (method, dts) in METHODS {
            let errors: Vec<f64> = dts
                .iter()
                .map(|&dt| order_error(start, method, dt, ORDER_REFERENCE))
                .collect::<Result<_, _>>()?;
            smallest = errors.iter().cloned().fold(smallest, f64::min);
            let fit = fit_loglog(&dts, &errors);
            let steps: Vec<String> = dts.iter().map(f64::to_string).collect();
            let mut row = vec![
                Cell::from(label),
                method.name().into(),
                steps.join(", ").into(),
            ];
            row.extend(errors.iter().map(|&e| Cell::from(e)));
            row.push(fit.map_or(Cell::from("—"), |f| f.slope.into()));
            row.push(fit.map_or(Cell::from("—"), |f| f.r2.into()));
            rows.push(row);
            if let Some(f) = fit {
                findings.push(format!(
                    "{label}: {} error ∝ dt^{:.2} (r² = {:.3}; formal order {})",
                    method.name(),
                    f.slope,
                    f.r2,
                    method.order()
                ));
                if label == STARTS[0].0 {
                    let (lo, hi) = expected(method);
                    pass &= (lo..=hi).contains(&f.slope);
                }
            }
        }
        let finest = METHODS[1].1[3];
        let a = order_error(start, Method::Rk4, finest, ORDER_REFERENCE)?;
        let b = order_error(start, Method::Rk4, finest, looser)?;
        reference_spread = reference_spread.max((a - b).abs());
    }
    findings.push(format!(
        "reference DOP853 at 1e-14: loosening it to 1e-13 moves the errors by at most \
         {reference_spread:.1e} m, against a smallest fitted error of {smallest:.1e} m"
    ));
    pass &= reference_spread * 10.0 <= smallest;
    Ok(StudyResult {
        system: "three-tanks",
        name: "order",
        title: ORDER,
        columns: [
            "start",
            "method",
            "dt1 … dt4 [s]",
            "err dt1",
            "err dt2",
            "err dt3",
            "err dt4",
            "order",
            "r²",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}
