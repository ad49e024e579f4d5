//! The servomotors of section 1.3.

use analytic::Signal;
use rapier_scenes::EngineSettings;

use crate::error::ScenarioError;
use crate::scenario::Scenario;
use crate::study::{Cell, StudyResult};
use crate::systems::toolkit::{
    Outcome, Side, fit, overrides, resolve, slope_finding, stepper, track,
};

/// Two decades of gains from a sweep's base gain, in half-decade steps (three in a quick
/// report).
fn multiples(quick: bool) -> Vec<f64> {
    let steps = if quick {
        [0, 2, 4].to_vec()
    } else {
        (0..=4).collect()
    };
    steps
        .into_iter()
        .map(|j| 10f64.powf(j as f64 / 2.0))
        .collect()
}

/// One column of a gain sweep: a side, built from the sweep's scenario with `engine`.
struct Column {
    label: &'static str,
    side: Side,
    /// Settings other than the sweep's, if any.
    engine: Option<fn() -> EngineSettings>,
}

/// A servo's error against its kinematic ideal, swept over the gain `k`.
pub(crate) struct ServoSweep {
    system: &'static str,
    name: &'static str,
    title: &'static str,
    /// What is compared with the ideal, in words.
    error: &'static str,
    /// The smallest gain of the sweep: where the loop's error is already its plant term over
    /// `k` (the asymptotic regime the book speaks of).
    base_gain: f64,
    /// Sets the sweep's setpoint, initial state and settings on the default scenario.
    edit: fn(&mut Scenario),
    /// `|servoed quantity − ideal|` at time `t`, state `x`, setpoint `w`.
    watch: fn(t: f64, x: &[f64], w: f64) -> f64,
    /// Errors before this time are not counted (the start-up transient), s.
    settle: f64,
    columns: &'static [Column],
    /// A further finding of this servo.
    extra: Option<fn(quick: bool) -> Result<String, ScenarioError>>,
}

impl ServoSweep {
    pub(crate) fn run(&self, quick: bool) -> Result<StudyResult, ScenarioError> {
        let gains: Vec<f64> = multiples(quick)
            .iter()
            .map(|m| m * self.base_gain)
            .collect();
        let mut errors = vec![Vec::new(); self.columns.len()];
        let mut rows = Vec::new();
        for &k in &gains {
            let mut row = vec![Cell::Number(k)];
            for (c, column) in self.columns.iter().enumerate() {
                let r = resolve(self.system, |s| {
                    (self.edit)(s);
                    s.params = overrides(&[("k", k)]);
                    if let Some(engine) = column.engine {
                        s.engine = engine();
                    }
                    if quick {
                        s.horizon = self.settle + (s.horizon - self.settle) / 4.0;
                    }
                })?;
                // The held setpoint is the continuous one delayed by dt/2, to second order in dt:
                // comparing with w(t − dt/2) keeps the hold's own lag out of the servo's error.
                let (signal, half_tick) = (r.input[0].clone(), 0.5 * r.engine.dt);
                let settle = self.settle;
                let outcome = track(&r, &mut [stepper(&r, column.side)?], |t, x| {
                    if t < settle {
                        return 0.0;
                    }
                    (self.watch)(t, &x[0], signal.at(t - half_tick))
                });
                errors[c].push(outcome.value());
                row.push(outcome.cell());
            }
            rows.push(row);
        }
        let fits: Vec<_> = errors.iter().map(|e| fit(&gains, e)).collect();
        let mut findings: Vec<String> = self
            .columns
            .iter()
            .zip(&fits)
            .map(|(column, f)| {
                slope_finding(&format!("{} ({})", self.error, column.label), "k", *f)
            })
            .collect();
        let analytic = fits[0].map(|f| f.slope);
        let pass = analytic.is_some_and(|s| (-1.1..=-0.9).contains(&s));
        findings.push(format!(
            "expected ∝ k^-1 for the model (the loop's error is its plant term over k): {}",
            if pass { "yes" } else { "NO" }
        ));
        if let Some(extra) = self.extra {
            findings.push(extra(quick)?);
        }
        let mut columns = vec!["k".to_string()];
        columns.extend(self.columns.iter().map(|c| c.label.to_string()));
        Ok(StudyResult {
            system: self.system,
            name: self.name,
            title: self.title,
            columns,
            rows,
            findings,
            pass: Some(pass),
        })
    }
}

const MODEL: Column = Column {
    label: "model (DOP853)",
    side: Side::Reference,
    engine: None,
};

const MOTOR: Column = Column {
    label: "Rapier motor",
    side: Side::Flavour("motor"),
    engine: None,
};

/// The position servo tracking the default sine from on its path, with a 10 kHz loop (the
/// servo's ω_n·dt ≤ 0.03 over the sweep, so the held setpoint is w(t − dt/2) to second order).
/// Gains from 10 N·m/rad: `k ≫ Jω², αω` at the sine's ω = π rad/s. The error is counted from
/// 1 s on: the start-up transient (the path's start is not the loop's steady state) rings at
/// `√(k/J)` and decays as `e^(−αt/(2J))`, to 0.7 % by then, so what remains is the tracking
/// error proper, `|Jẅ + αẇ|/k`.
pub(crate) static POSITION_SWEEP: ServoSweep = ServoSweep {
    system: "servo-position",
    name: "gain-sweep",
    title: "position servo: |x − w| against the gain k (1 rad, 0.5 Hz sine, dt = 1e-4 s, 1 s to 3 s)",
    error: "max |x − w|",
    base_gain: 10.0,
    edit: |s| {
        s.engine = EngineSettings::with_dt(1e-4);
        s.horizon = 3.0;
    },
    watch: |_, x, w| (x[0] - w).abs(),
    settle: 1.0,
    columns: &[MODEL, MOTOR],
    extra: None,
};

/// The velocity servo holding a constant 5 rad/s from 5 rad/s: the error is the static
/// `αw/(k + α)`, exact under the hold at any dt. Gains from 1 N·m·s/rad = 10·α.
pub(crate) static VELOCITY_SWEEP: ServoSweep = ServoSweep {
    system: "servo-velocity",
    name: "gain-sweep",
    title: "velocity servo: |ẋ − w| against the gain k (w = 5 rad/s from 5 rad/s, 2 s)",
    error: "max |ẋ − w|",
    base_gain: 1.0,
    edit: |s| {
        s.input = vec![Signal::Constant { value: 5.0 }];
        s.initial_state = vec![0.0, 5.0];
        s.horizon = 2.0;
    },
    watch: |_, x, w| (x[1] - w).abs(),
    settle: 0.0,
    columns: &[MODEL, MOTOR],
    extra: None,
};

/// The acceleration servo from rest under a constant 10 rad/s²: the ideal speed is `w·t`.
/// Gains from 1 N·m·s²/rad = 100·J.
pub(crate) static ACCELERATION_SWEEP: ServoSweep = ServoSweep {
    system: "servo-acceleration",
    name: "gain-sweep",
    title: "acceleration servo: |ẋ − w·t| against the gain k (w = 10 rad/s² from rest, 2 s)",
    error: "max |ẋ − w·t|",
    base_gain: 1.0,
    edit: |s| {
        s.input = vec![Signal::Constant { value: 10.0 }];
        s.initial_state = vec![0.0, 0.0];
        s.horizon = 2.0;
    },
    watch: |t, x, w| (x[1] - w * t).abs(),
    settle: 0.0,
    extra: Some(sampled_limit),
    columns: &[
        MODEL,
        Column {
            label: "Rapier motor, 1 substep",
            side: Side::Flavour("motor"),
            engine: None,
        },
        Column {
            label: "Rapier motor, dt = 1/60, 4 substeps",
            side: Side::Flavour("motor"),
            engine: Some(EngineSettings::default),
        },
        Column {
            label: "Rapier sampled",
            side: Side::Flavour("sampled"),
            engine: None,
        },
    ],
};

/// Where the sampled acceleration loop stops being stable: its pole `−k/J` leaves the unit
/// circle at `k = J`. Runs it just below and just above.
fn sampled_limit(quick: bool) -> Result<String, ScenarioError> {
    let j = Scenario::default_for("servo-acceleration")?
        .resolve()?
        .params
        .get("J");
    let mut words = Vec::new();
    for k in [0.5 * j, 2.0 * j] {
        let r = resolve("servo-acceleration", |s| {
            (ACCELERATION_SWEEP.edit)(s);
            s.params = overrides(&[("k", k)]);
            if quick {
                s.horizon /= 4.0;
            }
        })?;
        let outcome = track(&r, &mut [stepper(&r, Side::Flavour("sampled"))?], |_, _| {
            0.0
        });
        words.push(match outcome {
            Outcome::Finished(_) => format!("stable at k = {k} (J/2)"),
            Outcome::Diverged(t) => format!("diverged at t = {t:.3} s for k = {k}"),
        });
    }
    Ok(format!(
        "the sampled loop (ẍ from the previous step) is {}, {} (2J): its pole −k/J limits it to \
         k < J = {j}, far below any gain that makes ẍ ≃ w",
        words[0], words[1]
    ))
}
