//! One-step (local) error over the state space (`xval local`): the engine's effective vector
//! field `(x₁ − x₀)/dt` must tend to `f` for every system and flavour.

use analytic::{Kind, Params, Stepper};
use compare::SYSTEMS;
use compare::agreement::facts::{self, Explains, FLOOR_MARGIN};
use compare::local::{FINE_LADDER, LocalSpec, MODEST_LADDER, local};
use rapier_scenes::scenes::pendulum::PendulumScene;
use rapier_scenes::{EngineSettings, Flavour, Joints, SceneError};

/// Below this slope of the field error against dt the field does not tend to `f`.
/// Measured for the pendulums: 1.00 (every flavour, `xval local <id>`).
const TENDS_TO_F: f64 = 0.8;

/// The vehicles of exercises 1.9–1.13, checked down to dt/64 as well: the sailboat's field
/// stopped falling below dt/16 (its rig's mass on top of the book's `m`, see
/// `rapier_scenes::scenes::sailboat`), where the modest ladder's fit alone did not show it.
const VEHICLES: &[&str] = &[
    "omni-robot",
    "omni-tank",
    "tank",
    "car",
    "car-trailer",
    "sailboat",
];

/// Every flavour of `systems` on the step ladder `ladder` (multiples of the scenario's dt;
/// `None`: the modest one): tends to f, or a fact (`compare::agreement::facts`) says it does
/// not — and then, on the modest ladder, its floor is still that size within `FLOOR_MARGIN`,
/// and a cold-start fact's warm step tends to f. The failures, one line each.
fn fields_that_do_not_tend_to_f(
    systems: impl Fn(&str) -> bool,
    ladder: Option<&[f64]>,
) -> Vec<String> {
    let mut failures = Vec::new();
    for system in SYSTEMS.iter().filter(|s| systems(s.id())) {
        let resolved = (system.default_scenario)().resolve().unwrap();
        if resolved.model.info().kind == Kind::Discrete {
            continue;
        }
        let mut spec = LocalSpec::modest(&resolved);
        if let Some(ladder) = ladder {
            spec.dts = ladder.iter().map(|k| k * resolved.engine.dt).collect();
        }
        let report = local(&resolved, &spec).unwrap();
        for f in &report.flavours {
            // Box2D's one-step field has the f32 floor, which grows as dt falls: the agreement
            // verdict explains it (`facts::F32_PER_SUBSTEP`); this test is for the f64 engines.
            if f.flavour == "box2d" {
                continue;
            }
            let known = facts::find(system.id(), f.flavour);
            match known {
                None if !f.tends_to_f => {
                    failures.push(format!("{} / {}: {}", system.id(), f.flavour, f.finding))
                }
                None => {}
                Some(k) => {
                    if f.tends_to_f {
                        failures.push(format!(
                            "{} / {} now tends to f: drop it from the facts ({})",
                            k.system, k.flavour, k.why
                        ));
                    }
                    let finest = f
                        .steps
                        .last()
                        .and_then(|s| s.field.as_ref())
                        .map(|d| d.median);
                    let modest = spec.dts.len() == MODEST_LADDER.len();
                    if modest
                        && !finest.is_some_and(|m| {
                            m <= k.floor * FLOOR_MARGIN && m >= k.floor / FLOOR_MARGIN
                        })
                    {
                        failures.push(format!(
                            "{} / {}: the floor is {finest:?}, the fact says {:.3e} (±{FLOOR_MARGIN}×): \
                             measure it again ({})",
                            k.system, k.flavour, k.floor, k.why
                        ));
                    }
                    if k.explains == Explains::ColdStart {
                        let spec = LocalSpec {
                            warm: true,
                            flavours: vec![system.flavour(f.flavour).unwrap()],
                            ..spec.clone()
                        };
                        let warm = local(&resolved, &spec).unwrap();
                        if !warm.flavours[0].tends_to_f {
                            failures.push(format!(
                                "{} / {} warm: {}",
                                k.system, k.flavour, warm.flavours[0].finding
                            ));
                        }
                    }
                }
            }
        }
    }
    failures
}

#[test]
fn every_engine_field_tends_to_the_model_field() {
    let failures = fields_that_do_not_tend_to_f(|_| true, None);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_vehicles_fields_tend_to_the_model_field_down_to_dt_over_64() {
    let failures = fields_that_do_not_tend_to_f(|id| VEHICLES.contains(&id), Some(&FINE_LADDER));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The pendulum's multibody scene with its angular velocity read back 1e-6 rad/s too high:
/// a bias a trajectory hardly shows, which the effective field reveals as 1e-6/dt.
struct Biased(PendulumScene);

impl Stepper for Biased {
    fn reset(&mut self, t: f64, x: &[f64]) -> Result<(), analytic::StepError> {
        self.0.reset(t, x)
    }
    fn step(&mut self, u: &[f64]) -> Result<(), analytic::StepError> {
        self.0.step(u)
    }
    fn state(&self, x: &mut [f64]) {
        self.0.state(x);
        x[1] += 1e-6;
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn dt(&self) -> f64 {
        self.0.dt()
    }
}

fn biased(p: &Params, s: &EngineSettings) -> Result<Box<dyn Stepper>, SceneError> {
    Ok(Box::new(Biased(PendulumScene::new(
        p,
        s,
        Joints::Multibody,
    )?)))
}

static BIASED: Flavour = Flavour {
    name: "biased",
    doc: "multibody pendulum reading q̇ back 1e-6 too high",
    joints: Some(Joints::Multibody),
    engine: analytic::Engine::Rapier,
    build: biased,
};

#[test]
fn a_read_back_bias_makes_the_field_check_fail() {
    let resolved = compare::Scenario::default_for("pendulum")
        .unwrap()
        .resolve()
        .unwrap();
    let mut spec = LocalSpec::modest(&resolved);
    spec.flavours = vec![&BIASED];
    spec.dts = vec![1e-3, 2.5e-4, 6.25e-5, 1.5625e-5];
    let report = local(&resolved, &spec).unwrap();
    let order = report.flavours[0].field_order.unwrap();
    // The field error is ~1e-6/dt at small dt: the slope turns negative.
    assert!(order.slope < TENDS_TO_F, "{}", report.flavours[0].finding);
    assert!(report.flavours[0].finding.contains("does NOT tend to f"));
}

#[test]
fn impulse_pendulum_step_error_falls_as_dt_squared_under_torque() {
    // The finding behind the impulse scene's read-back (see scenes/pendulum.rs): with torque
    // inputs sampled in [−1, 1] the one-step error falls as dt² (measured slope 2.00).
    let resolved = compare::Scenario::default_for("pendulum")
        .unwrap()
        .resolve()
        .unwrap();
    let mut spec = LocalSpec::modest(&resolved);
    spec.flavours = vec![resolved.system.flavour("impulse").unwrap()];
    let report = local(&resolved, &spec).unwrap();
    let order = report.flavours[0].step_order.unwrap();
    assert!(
        (1.9..=2.1).contains(&order.slope),
        "{}",
        report.flavours[0].finding
    );
}

#[test]
fn same_seed_same_samples() {
    let resolved = compare::Scenario::default_for("hamilton-pendulum")
        .unwrap()
        .resolve()
        .unwrap();
    let mut spec = LocalSpec::modest(&resolved);
    spec.samples = 50;
    let a = local(&resolved, &spec).unwrap();
    let b = local(&resolved, &spec).unwrap();
    assert_eq!(a.flavours, b.flavours);
    spec.seed += 1;
    let c = local(&resolved, &spec).unwrap();
    assert_ne!(a.flavours[0].steps[0].step, c.flavours[0].steps[0].step);
}
