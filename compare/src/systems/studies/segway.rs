//! The segway (exercise 1.7).

use analytic::Signal;
use rapier_scenes::EngineSettings;

use rapier_scenes::scenes::segway::FRICTION;

use crate::error::ScenarioError;
use crate::run::{RunOptions, RunReport, run};
use crate::scenario::Scenario;
use crate::study::{Cell, StudyResult};
use crate::systems::toolkit::HANGING;
use crate::systems::toolkit::{fit, slope_finding};

/// The torque of the rolling study, N·m.
const TORQUE: f64 = 20.0;

/// `|F_x|/N` at the start of the rolling study, by the model: the wheel's rotation gives
/// `F_x = (J_M·α̈ − u)/a`, the vertical balance `N = (M + m)g − mℓ(θ̈·sin θ + θ̇²·cos θ)`.
fn friction_needed(u: f64) -> Result<f64, ScenarioError> {
    let r = Scenario::default_for("segway")?.resolve()?;
    let seg = analytic::systems::segway::Segway::from_params(&r.params);
    let x = [0.0, HANGING, 0.0, 0.0];
    let mut dx = [0.0; 4];
    r.model.f(0.0, &x, &[u], &mut dx);
    let fx = (seg.J_M * dx[2] - u) / seg.a;
    let (s, c) = x[1].sin_cos();
    let normal = (seg.M + seg.m) * seg.g - seg.m * seg.l * (dx[3] * s + x[3] * x[3] * c);
    Ok(fx.abs() / normal)
}

/// A 20 N·m torque from hanging at rest for 2 s: the motor accelerating the wheel.
fn driven(flavour: &str, dt: f64, quick: bool) -> Result<RunReport, ScenarioError> {
    let mut scenario = Scenario::default_for("segway")?;
    scenario.flavour = Some(flavour.to_string());
    scenario.initial_state = vec![0.0, HANGING, 0.0, 0.0];
    scenario.input = vec![Signal::Constant { value: TORQUE }];
    scenario.horizon = if quick { 0.5 } else { 2.0 };
    scenario.engine = EngineSettings::with_dt(dt);
    run(&scenario.resolve()?, RunOptions::default())
}

/// Steps of the rolling study, s: Rapier's default and three halvings (4 substeps each).
const ROLLING_DTS: [f64; 4] = [1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0, 1.0 / 480.0];

/// Rolling without slipping under a torque: scene A's friction contact against scene B's
/// coupling, the wheel slip (the contact point's speed) and the state error, as dt shrinks.
pub(crate) fn rolling_under_torque(quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut slips = Vec::new();
    for dt in ROLLING_DTS {
        for flavour in ["contact", "coupled"] {
            let r = driven(flavour, dt, quick)?;
            let slip = r.metrics.engine.constraint_residual_max;
            if flavour == "contact" {
                slips.push(slip);
            }
            rows.push(vec![
                Cell::from(flavour),
                Cell::Number(dt),
                Cell::Number(slip.unwrap_or(f64::NAN)),
                Cell::Number(r.metrics.engine.error.max),
            ]);
        }
    }
    let findings = vec![
        slope_finding("contact's max slip", "dt", fit(&ROLLING_DTS, &slips)),
        format!(
            "at Rapier's default dt = 1/60 the friction contact lets the wheel slip at up to \
             {:.3e} m/s, though rolling needs a friction coefficient of only {:.3} at the start \
             (|F_x|/N by the model) and the scene has {FRICTION}; the coupling holds the slip \
             to round-off",
            slips[0].unwrap_or(f64::NAN),
            friction_needed(TORQUE)?
        ),
    ];
    Ok(StudyResult {
        system: "segway",
        name: "rolling-under-torque",
        title: "rolling without slipping under a 20 N·m torque: friction contact against coupling",
        columns: ["flavour", "dt, s", "max slip, m/s", "max state error"]
            .map(String::from)
            .to_vec(),
        rows,
        findings,
        pass: None,
    })
}
