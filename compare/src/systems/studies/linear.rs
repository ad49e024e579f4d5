//! The linear systems: the integrator (exercise 1.1), the second-order system (1.2) and the
//! mass-spring system (1.3).

use analytic::Signal;
use rapier_scenes::EngineSettings;

use crate::error::ScenarioError;
use crate::run::{RunOptions, run};
use crate::scenario::Scenario;
use crate::stats::max_abs_diff;
use crate::study::{Cell, StudyResult};
use crate::systems::toolkit::{Side, overrides, resolve, stepper, track};

/// The two engine settings with Rapier's default substep h = 1/240 s: the force held over four
/// substeps, and recomputed at every one.
fn same_substep() -> [(&'static str, EngineSettings); 2] {
    [
        ("dt = 1/60, 4 substeps", EngineSettings::default()),
        (
            "dt = 1/240, 1 substep",
            EngineSettings {
                substeps: 1,
                ..EngineSettings::with_dt(1.0 / 240.0)
            },
        ),
    ]
}

/// The undamped, free system from its default state in each of `flavours` (the first explicit,
/// the others implicit), at the same substep with the step split into 4 substeps or not: which
/// realisation of the spring gains energy, which loses it.
pub(crate) fn energy_by_realisation(
    system: &'static str,
    damping: &'static str,
    flavours: &[&'static str],
    quick: bool,
) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut explicit_gains = false;
    let mut implicit_lose = true;
    for flavour in flavours {
        for (label, engine) in same_substep() {
            let mut scenario = Scenario::default_for(system)?;
            scenario.params = overrides(&[(damping, 0.0)]);
            scenario.input = vec![Signal::Zero];
            scenario.flavour = Some(flavour.to_string());
            scenario.engine = engine;
            if quick {
                scenario.horizon /= 4.0;
            }
            let report = run(&scenario.resolve()?, RunOptions::default())?;
            let m = &report.metrics;
            let drift = m.engine.energy_drift;
            let (max, signed) = drift.map_or((f64::NAN, f64::NAN), |d| (d.max, d.signed_final));
            rows.push(vec![
                Cell::from(*flavour),
                Cell::from(label),
                Cell::Number(m.engine.error.max),
                Cell::Number(max),
                Cell::Number(signed),
                Cell::Number(m.engine_vs_same_class),
            ]);
            if engine.substeps > 1 {
                if *flavour == "explicit-forces" {
                    explicit_gains = signed > 0.0;
                } else {
                    implicit_lose &= signed < 0.0;
                }
                findings.push(format!(
                    "{flavour} at {label}: energy {} by {:.3e} of the scale in {} s",
                    if signed > 0.0 { "gained" } else { "lost" },
                    signed.abs(),
                    report.scenario.horizon
                ));
            }
        }
    }
    findings.push(format!(
        "explicit user forces held over the substeps gain energy, implicit springs lose it: {}",
        if explicit_gains && implicit_lose {
            "yes"
        } else {
            "NO"
        }
    ));
    Ok(StudyResult {
        system,
        name: "energy-by-realisation",
        title: "the undamped spring made three ways: energy gained or lost at the same substep",
        columns: [
            "flavour",
            "engine",
            "max state error",
            "max |ΔE|/scale",
            "final ΔE/scale",
            "engine vs sie",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(explicit_gains && implicit_lose),
    })
}

/// Rapier's `linear_damping` (`v ← v/(1 + dt·α/m)` once per step) against the book's friction
/// force `−α·v` (held over the step like the springs), at the default α and at ten times it.
pub(crate) fn linear_damping(quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    for factor in [1.0, 10.0] {
        let r = resolve("mass-spring", |s| {
            if quick {
                s.horizon /= 4.0;
            }
        })?;
        let alpha = factor * r.params.get("alpha");
        let r = resolve("mass-spring", |s| {
            s.params = overrides(&[("alpha", alpha)]);
            if quick {
                s.horizon /= 4.0;
            }
        })?;
        let mut sides = [
            stepper(&r, Side::Reference)?,
            stepper(&r, Side::Flavour("explicit-forces"))?,
            stepper(&r, Side::Flavour("linear-damping"))?,
        ];
        let (mut force_error, mut damping_error) = (0.0f64, 0.0f64);
        let apart = track(&r, &mut sides, |_, x| {
            force_error = force_error.max(max_abs_diff(&x[0], &x[1]));
            damping_error = damping_error.max(max_abs_diff(&x[0], &x[2]));
            max_abs_diff(&x[1], &x[2])
        });
        rows.push(vec![
            Cell::Number(alpha),
            Cell::Number(force_error),
            Cell::Number(damping_error),
            apart.cell(),
        ]);
        if let Some(apart) = apart.value() {
            findings.push(format!(
                "α = {alpha}: linear_damping differs from the force −α·v by {apart:.3e} \
                 (state, max), against {force_error:.3e} for the force's own error"
            ));
        }
    }
    Ok(StudyResult {
        system: "mass-spring",
        name: "linear-damping",
        title: "Rapier's linear_damping α/m against the friction force −α·v",
        columns: [
            "α, N·s/m",
            "explicit −α·v vs reference",
            "linear_damping vs reference",
            "linear_damping vs −α·v",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: None,
    })
}
