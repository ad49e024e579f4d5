//! Studies of the co-simulated systems: how much of a co-simulation's error its exchange
//! causes, and the pneumatic cylinder's invariants.
//!
//! The `coupling` study steps six things side by side from the default scenario's state with
//! its input, for several engine steps `dt` and substep counts `N`:
//!
//! | side | what it is |
//! |---|---|
//! | reference | the book's model, DOP853 at 1e-12 |
//! | lockstep | [`analytic::cosim::Lockstep`]: the scenes' exchange (force held over `dt`) with semi-implicit Euler in place of Rapier |
//! | every substep | the same with one exchange per substep `dt/N` ([`Lockstep::every_substep`]) |
//! | impulse, multibody | the Rapier scenes |
//! | same-class | the run's same-class integrator: semi-implicit Euler at `dt/N` on the whole model |
//!
//! and reports, relative to each component's largest magnitude on the reference trajectory
//! (max over time and components — current and speed, length, speed and pressure are in
//! different units), the decomposition
//!
//! ```text
//! impulse − ref = (scene − lockstep) + (lockstep − every substep) + (every substep − ref)
//!       total        engine             coupling                    discretisation
//! ```
//!
//! * **engine**: what Rapier does beyond semi-implicit Euler (joint softness, clamps);
//! * **coupling**: the cost of exchanging once per engine step instead of as often as the
//!   engine integrates — the co-simulation's own error, 0 with one substep; first order in
//!   `dt` (the force is held), which the fit checks;
//! * **discretisation**: the split integrators' error at the substep.
//!
//! A side that leaves the domain or blows up is reported with the time it did.

use analytic::cosim::{CoSimulated, Lockstep};
use analytic::{StepError, Stepper};
use rapier_scenes::{EngineSettings, Flavour};

use crate::error::ScenarioError;
use crate::run::SAME_CLASS;
use crate::scenario::{Resolved, Scenario};
use crate::stats::fit_loglog;
use crate::study::{Cell, StudyResult};

/// Steps `steppers` side by side from the scenario's initial state with its input, calling
/// `observe(states, live)` after each tick. A stepper that fails is frozen at its last state
/// (`live[i] == false`) while the others go on; returns each one's failure.
pub(crate) fn race(
    s: &Resolved,
    steppers: &mut [Box<dyn Stepper>],
    mut observe: impl FnMut(&[Vec<f64>], &[bool]),
) -> Result<Vec<Option<StepError>>, ScenarioError> {
    let n = s.initial_state.len();
    for stepper in steppers.iter_mut() {
        stepper.reset(0.0, &s.initial_state).map_err(|e| {
            ScenarioError::field(
                "initial_state",
                format!("{:?}", s.initial_state),
                e.to_string(),
            )
        })?;
    }
    let mut states = vec![s.initial_state.clone(); steppers.len()];
    let mut failures: Vec<Option<StepError>> = vec![None; steppers.len()];
    let mut live = vec![true; steppers.len()];
    let mut u = vec![0.0; s.model.info().m()];
    for k in 0..s.ticks {
        s.sample_input(k as f64 * s.engine.dt, &mut u);
        for (i, stepper) in steppers.iter_mut().enumerate() {
            if !live[i] {
                continue;
            }
            match stepper.step(&u) {
                Ok(()) => stepper.state(&mut states[i]),
                Err(e) => {
                    failures[i] = Some(e);
                    live[i] = false;
                }
            }
        }
        debug_assert_eq!(states[0].len(), n);
        observe(&states, &live);
        if !live.iter().any(|&l| l) {
            break;
        }
    }
    Ok(failures)
}

/// Largest differences between sides, per component, over the ticks where both were live,
/// and each component's largest magnitude on side 0 (the reference).
pub(crate) struct Spread {
    scale: Vec<f64>,
    /// `diff[i][j][c]`: max over time of `|x_i − x_j|` in component `c`.
    diff: Vec<Vec<Vec<f64>>>,
}

impl Spread {
    pub(crate) fn new(sides: usize, x0: &[f64]) -> Self {
        Spread {
            scale: x0.iter().map(|v| v.abs()).collect(),
            diff: vec![vec![vec![0.0; x0.len()]; sides]; sides],
        }
    }

    pub(crate) fn observe(&mut self, states: &[Vec<f64>], live: &[bool]) {
        if live[0] {
            for (c, s) in self.scale.iter_mut().enumerate() {
                *s = s.max(states[0][c].abs());
            }
        }
        for i in 0..states.len() {
            for j in i + 1..states.len() {
                if !(live[i] && live[j]) {
                    continue;
                }
                let pair = states[i].iter().zip(&states[j]);
                for (d, (a, b)) in self.diff[i][j].iter_mut().zip(pair) {
                    *d = d.max((a - b).abs());
                }
            }
        }
    }

    /// `max_c max_t |x_i − x_j|_c / scale_c`.
    pub(crate) fn relative(&self, i: usize, j: usize) -> f64 {
        let (i, j) = (i.min(j), i.max(j));
        self.diff[i][j]
            .iter()
            .zip(&self.scale)
            .map(|(d, s)| if *s > 0.0 { d / s } else { *d })
            .fold(0.0, f64::max)
    }
}

/// Title of the DC motors' coupling study.
pub(crate) const MOTOR_COUPLING: &str =
    "Co-simulation coupling error: torque held per engine step (4 substeps)";

/// Title of the cylinder's coupling study.
pub(crate) const CYLINDER_COUPLING: &str =
    "Co-simulation coupling error: gas and spring force held per engine step";

/// Title of the cylinder's invariants study.
pub(crate) const INVARIANTS: &str =
    "Invariants without flow (u = 0): p·z and E = ½mż² + ½kz² − p·a·z·ln z";

/// Engine configurations `(dt, substeps)` of the DC motors' coupling study: Rapier's 4
/// substeps, dt from 1/30 to 1/480 s (the default scenario's is 1/60).
pub(crate) const MOTOR_CONFIGS: [(f64, usize); 5] = [
    (1.0 / 30.0, 4),
    (1.0 / 60.0, 4),
    (1.0 / 120.0, 4),
    (1.0 / 240.0, 4),
    (1.0 / 480.0, 4),
];

/// Engine configurations of the cylinder's coupling study: 1 substep (the default scenario's
/// is 1/240 s) and Rapier's 4, where the held forces pump energy in.
pub(crate) const CYLINDER_CONFIGS: [(f64, usize); 9] = [
    (1.0 / 60.0, 1),
    (1.0 / 120.0, 1),
    (1.0 / 240.0, 1),
    (1.0 / 480.0, 1),
    (1.0 / 960.0, 1),
    (1.0 / 60.0, 4),
    (1.0 / 240.0, 4),
    (1.0 / 480.0, 4),
    (1.0 / 960.0, 4),
];

const REFERENCE: usize = 0;
const LOCKSTEP: usize = 1;
const EVERY_SUBSTEP: usize = 2;
const IMPULSE: usize = 3;
const MULTIBODY: usize = 4;
const SAME: usize = 5;
const SIDES: [&str; 6] = [
    "reference",
    "lockstep",
    "every substep",
    "impulse",
    "multibody",
    "same-class",
];

/// The sides of the coupling study, in the order of [`SIDES`].
fn sides<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    s: &Resolved,
    flavours: &[Flavour],
) -> Result<Vec<Box<dyn Stepper>>, ScenarioError> {
    let dt = s.engine.dt;
    let n = s.engine.substeps;
    let variant = s.model.info().variant(s.variant)?;
    let twin = || T::new(&s.params, variant);
    let scene = |name: &str| -> Result<Box<dyn Stepper>, ScenarioError> {
        let f = flavours
            .iter()
            .find(|f| f.name == name)
            .expect("every co-simulated system has impulse and multibody flavours");
        Ok((f.build)(&s.params, &s.engine)?)
    };
    Ok(vec![
        s.model.reference(dt, s.reference),
        Box::new(Lockstep::new(twin()?, dt, n)),
        Box::new(Lockstep::every_substep(twin()?, dt, n)),
        scene("impulse")?,
        scene("multibody")?,
        s.model.integrator(SAME_CLASS, dt, n),
    ])
}

/// The coupling study of a co-simulated system over engine configurations `(dt, substeps)`.
pub(crate) fn coupling<T: CoSimulated<N, M>, const N: usize, const M: usize>(
    system: &'static str,
    title: &'static str,
    default: fn() -> Scenario,
    flavours: &[Flavour],
    configs: &[(f64, usize)],
) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut fits: Vec<(usize, f64, f64)> = Vec::new();
    let mut engine_worst = 0.0f64;
    let mut at_default = None;
    let default_engine = default().engine;
    for &(dt, substeps) in configs {
        let mut scenario = default();
        scenario.engine = EngineSettings {
            dt,
            substeps,
            ..scenario.engine
        };
        let resolved = scenario.resolve()?;
        let mut steppers = sides::<T, N, M>(&resolved, flavours)?;
        let mut spread = Spread::new(SIDES.len(), &resolved.initial_state);
        let failures = race(&resolved, &mut steppers, |x, live| spread.observe(x, live))?;
        let cell = |i: usize, j: usize| -> Cell {
            if failures[i].is_some() || failures[j].is_some() {
                Cell::from("—")
            } else {
                spread.relative(i, j).into()
            }
        };
        let engine = spread
            .relative(IMPULSE, LOCKSTEP)
            .max(spread.relative(MULTIBODY, LOCKSTEP));
        let scenes_ran = [IMPULSE, MULTIBODY, LOCKSTEP]
            .iter()
            .all(|&i| failures[i].is_none());
        let note: Vec<String> = failures
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                f.as_ref()
                    .map(|e| format!("{} diverged at t = {:.3} s", SIDES[i], e.time()))
            })
            .collect();
        rows.push(vec![
            Cell::from(format!("1/{:.0}", 1.0 / dt)),
            Cell::from(substeps.to_string()),
            if scenes_ran {
                engine.into()
            } else {
                "—".into()
            },
            cell(LOCKSTEP, EVERY_SUBSTEP),
            cell(EVERY_SUBSTEP, REFERENCE),
            cell(IMPULSE, REFERENCE),
            cell(SAME, REFERENCE),
            Cell::from(if note.is_empty() {
                "—".to_string()
            } else {
                note.join("; ")
            }),
        ]);
        if scenes_ran {
            engine_worst = engine_worst.max(engine);
            if failures[EVERY_SUBSTEP].is_none() && substeps > 1 {
                fits.push((substeps, dt, spread.relative(LOCKSTEP, EVERY_SUBSTEP)));
            }
            if dt == default_engine.dt
                && substeps == default_engine.substeps
                && failures[REFERENCE].is_none()
            {
                at_default = Some((
                    spread.relative(LOCKSTEP, EVERY_SUBSTEP),
                    spread.relative(IMPULSE, REFERENCE),
                    dt,
                    substeps,
                ));
            }
        }
    }
    let mut findings = vec![format!(
        "Rapier adds nothing to the exchange beyond semi-implicit Euler: scene − lockstep ≤ \
         {engine_worst:.1e} (relative, both joint flavours, every configuration the scenes ran)"
    )];
    let mut orders_ok = true;
    let mut counts: Vec<usize> = fits.iter().map(|f| f.0).collect();
    counts.dedup();
    for n in counts {
        let (dts, errs): (Vec<f64>, Vec<f64>) =
            fits.iter().filter(|f| f.0 == n).map(|f| (f.1, f.2)).unzip();
        if let Some(fit) = fit_loglog(&dts, &errs) {
            findings.push(format!(
                "coupling error ∝ dt^{:.2} (r² = {:.4}; {n} substeps, dt from 1/{:.0} to \
                 1/{:.0} s)",
                fit.slope,
                fit.r2,
                1.0 / dts.iter().cloned().fold(0.0, f64::max),
                1.0 / dts.iter().cloned().fold(f64::INFINITY, f64::min),
            ));
            orders_ok &= (COUPLING_ORDER.0..=COUPLING_ORDER.1).contains(&fit.slope);
        }
    }
    if let Some((coupling, total, dt, n)) = at_default {
        findings.push(if n > 1 {
            format!(
                "at the default scenario's engine step (dt = 1/{:.0} s, {n} substeps) the \
                 coupling error is {coupling:.2e} of a {total:.2e} total (relative): the \
                 exchange is {:.0} % of the co-simulation's error",
                1.0 / dt,
                100.0 * coupling / total
            )
        } else {
            format!(
                "the default scenario runs 1 substep (dt = 1/{:.0} s): no coupling error, the \
                 {total:.2e} total is the split integrators' discretisation",
                1.0 / dt
            )
        });
    }
    Ok(StudyResult {
        system,
        name: "coupling",
        title,
        columns: [
            "dt [s]",
            "substeps",
            "engine (scene − lockstep)",
            "coupling (lockstep − every substep)",
            "discretisation (every substep − ref)",
            "total (impulse − ref)",
            "same-class − ref",
            "note",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(engine_worst <= ENGINE_AGREEMENT && orders_ok),
    })
}

/// The band the coupling error's fitted order must fall in: a held force is a first-order
/// exchange, still pre-asymptotic at these steps (measured 1.20 and 1.22 for the motors, 1.41
/// for the cylinder, `xval report`).
const COUPLING_ORDER: (f64, f64) = (0.9, 1.7);

/// Largest relative `scene − lockstep` the coupling study accepts: Rapier stepping a 1-DoF
/// joint under a held force *is* semi-implicit Euler (measured ≤ 3.3e-14, `xval report`);
/// 1e-9 leaves room for round-off over long runs, not for any model error.
const ENGINE_AGREEMENT: f64 = 1e-9;

/// The pneumatic cylinder's invariants with no flow: `p·z` and `E` along every side (its
/// Rapier `flavours`, impulse then multibody).
pub(crate) fn pneumatic_invariants(
    flavours: &[Flavour],
    quick: bool,
) -> Result<StudyResult, ScenarioError> {
    use analytic::systems::pneumatic_cylinder::PneumaticCylinder;

    let mut scenario = Scenario::default_for("pneumatic-cylinder")?;
    if quick {
        scenario.horizon /= 10.0;
    }
    let resolved = scenario.resolve()?;
    let model = PneumaticCylinder::from_params(&resolved.params);
    let mut steppers = sides::<PneumaticCylinder, 3, 1>(&resolved, flavours)?;
    let x0 = &resolved.initial_state;
    let pz0 = x0[0] * x0[2];
    let e0 = model.isothermal_energy(x0[0], x0[1], x0[2]);
    let mut pz = [0.0f64; SIDES.len()];
    let mut energy = [0.0f64; SIDES.len()];
    let failures = race(&resolved, &mut steppers, |states, live| {
        for (i, x) in states.iter().enumerate().filter(|(i, _)| live[*i]) {
            pz[i] = pz[i].max((x[0] * x[2] / pz0 - 1.0).abs());
            energy[i] = energy[i].max((model.isothermal_energy(x[0], x[1], x[2]) - e0).abs());
        }
    })?;
    if let Some((side, Some(e))) = failures.iter().enumerate().find(|(_, f)| f.is_some()) {
        return Err(ScenarioError::field(
            "pneumatic invariants",
            SIDES[side],
            format!("diverged: {e}"),
        ));
    }
    let rows = SIDES
        .iter()
        .enumerate()
        .map(|(i, name)| vec![Cell::from(*name), pz[i].into(), energy[i].into()])
        .collect();
    let exchange_pz = pz[LOCKSTEP].max(pz[IMPULSE]).max(pz[MULTIBODY]);
    Ok(StudyResult {
        system: "pneumatic-cylinder",
        name: "invariants",
        title: INVARIANTS,
        columns: ["side", "p·z drift (relative)", "E drift [J]"]
            .map(String::from)
            .to_vec(),
        rows,
        findings: vec![
            format!(
                "the lockstep exchange keeps p·z to {exchange_pz:.1e} (it advances p exactly \
                 along the piston's path); the same-class semi-implicit Euler, which advances \
                 p by Euler, loses {:.1e}; the reference {:.1e}",
                pz[SAME], pz[REFERENCE]
            ),
            format!(
                "E drifts by {:.2e} J in the scenes (forces held over dt = 1/{:.0} s) against \
                 {:.2e} J for the same-class semi-implicit Euler",
                energy[IMPULSE].max(energy[MULTIBODY]),
                1.0 / resolved.engine.dt,
                energy[SAME]
            ),
        ],
        pass: Some(exchange_pz <= PZ_KEPT),
    })
}

/// Largest `p·z` drift of the exchange the invariants study accepts: measured 4.9e-15 over
/// 5 s (`xval report`); 1e-12 fails on any update of `p` that is not exact along the path.
const PZ_KEPT: f64 = 1e-12;
