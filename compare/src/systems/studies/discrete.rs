//! Studies of the discrete systems: where each Fibonacci formulation stops being exact, and
//! the bus network's cycle time and periodicity, computed from the matrix and observed in the
//! token game.

use analytic::formulations::event_graph::{TimedEventGraph, TokenSimulator};
use analytic::formulations::fibonacci_recurrence::Recurrence;
use analytic::formulations::rabbit_farm::RabbitFarm;
use analytic::maxplus::{EPSILON, Matrix, eventual_periodicity};
use analytic::systems::fibonacci::EXACT_LIMIT;
use analytic::{Method, Params, StepError, Stepper};

use crate::error::ScenarioError;
use crate::study::{Cell, StudyResult};

/// Title of the exactness study.
pub(crate) const EXACTNESS: &str = "Where each formulation stops being exact (from x(0) = (1, 0))";

/// Title of the eigenvalue study.
pub(crate) const EIGENVALUE: &str =
    "Max-plus eigenvalue and cyclicity against the token game's asymptotics";

/// The last event the exactness study tries: past every formulation's limit (92 at most).
const LAST: u64 = 150;

/// `F(0) … F(n)` in `u128` (exact through F(186)).
fn fibonacci_numbers(n: usize) -> Vec<u128> {
    let mut f = vec![0u128, 1];
    while f.len() <= n {
        let k = f.len();
        f.push(f[k - 1] + f[k - 2]);
    }
    f
}

/// The events a stepper gets through from `x(0) = (1, 0)` before it fails (at most `limit`),
/// whether every state until then was `(F(k−1), F(k))`, and the failure.
fn run_until_failure(
    stepper: &mut dyn Stepper,
    fib: &[u128],
    limit: u64,
) -> (u64, bool, Option<StepError>) {
    stepper
        .reset(0.0, &[1.0, 0.0])
        .expect("x(0) = (1, 0) is a valid state");
    let mut x = [0.0; 2];
    let mut exact = true;
    for k in 1..=limit {
        if let Err(e) = stepper.step(&[]) {
            return (k - 1, exact, Some(e));
        }
        stepper.state(&mut x);
        // The exact pair, rounded to the f64 state like any readout.
        let (a, b) = (fib[k as usize - 1], fib[k as usize]);
        exact &= x[0] == a as f64 && x[1] == b as f64;
    }
    (limit, exact, None)
}

/// How a formulation is expected to stop.
#[derive(Clone, Copy)]
enum Stop {
    /// The f64 model: its state leaves the domain of exact whole numbers.
    LeavesDomain,
    /// An exact formulation: its integers run out.
    Overflows,
}

/// One formulation of the exactness study and where it should stop.
struct Formulation {
    name: &'static str,
    stepper: Box<dyn Stepper>,
    predicted: Option<u64>,
    stops: Stop,
}

/// Where each formulation of the Fibonacci system stops being exact, against the `k`
/// predicted from exact `u128` Fibonacci numbers.
pub(crate) fn exactness(_quick: bool) -> Result<StudyResult, ScenarioError> {
    let fib = fibonacci_numbers(LAST as usize + 2);
    let spec = crate::registry::model("fibonacci")?;
    let model = spec.build(&Params::defaults(spec.info), 0)?;
    // Predictions: x(k) = (F(k−1), F(k)) leaves [0, 2^53] when F(k) does; the recurrence needs
    // y(k+1) = F(k+2) to hold x(k); the farm needs room for y(k) = F(k+1) couples.
    let first =
        |pred: &dyn Fn(usize) -> bool| (1..=LAST as usize).find(|&k| pred(k)).map(|k| k as u64);
    let f64_stop = first(&|k| fib[k] > EXACT_LIMIT as u128);
    let u64_stop = first(&|k| fib[k + 2] > u64::MAX as u128);
    let farm_stop = first(&|k| fib[k + 1] > RabbitFarm::CAPACITY as u128);
    let formulations = [
        Formulation {
            name: "book model, f64",
            stepper: model.integrator(Method::ExplicitEuler, 1.0, 1),
            predicted: f64_stop,
            stops: Stop::LeavesDomain,
        },
        Formulation {
            name: "recurrence, u64",
            stepper: Box::new(Recurrence::new()),
            predicted: u64_stop,
            stops: Stop::Overflows,
        },
        Formulation {
            name: "rabbit farm",
            stepper: Box::new(RabbitFarm::new()),
            predicted: farm_stop,
            stops: Stop::Overflows,
        },
    ];
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut pass = true;
    for Formulation {
        name,
        mut stepper,
        predicted,
        stops,
    } in formulations
    {
        let (done, exact, failure) = run_until_failure(stepper.as_mut(), &fib, LAST);
        let stopped = failure.as_ref().map(StepError::time).map(|t| t as u64);
        let kind_ok = matches!(
            (&failure, stops),
            (Some(StepError::LeftDomain { .. }), Stop::LeavesDomain)
                | (Some(StepError::Overflow { .. }), Stop::Overflows)
        );
        pass &= exact && kind_ok && stopped == predicted;
        let k = |v: Option<u64>| Cell::from(v.map_or("—".to_string(), |k| k.to_string()));
        rows.push(vec![
            Cell::from(name),
            done.to_string().into(),
            if exact { "yes" } else { "NO" }.into(),
            k(stopped),
            k(predicted),
            failure.map_or(Cell::from("—"), |e| e.to_string().into()),
        ]);
        findings.push(format!(
            "{name}: exact through k = {done}, stops at k = {} (predicted {})",
            stopped.map_or("—".to_string(), |k| k.to_string()),
            predicted.map_or("—".to_string(), |k| k.to_string())
        ));
    }
    findings.push(format!(
        "f64 holds every whole number up to 2^53 = {}; F(79) = {} is the first Fibonacci \
         number beyond it",
        EXACT_LIMIT as u64, fib[79]
    ));
    Ok(StudyResult {
        system: "fibonacci",
        name: "exactness",
        title: EXACTNESS,
        columns: [
            "formulation",
            "exact through k",
            "every x(k) = (F(k−1), F(k))",
            "stops at k",
            "predicted k",
            "why",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}

/// Matrices of the eigenvalue study: the book's, and variations with other critical cycles
/// (a self-loop, every cycle critical, a pure 2-cycle through ε entries), and a reducible one
/// (t₂ also waits for t₁, whose loop is slower).
fn matrices() -> Vec<(&'static str, Matrix)> {
    let m = |rows: &[&[f64]]| Matrix::new(rows).expect("the study's matrices are square and valid");
    vec![
        ("book [[2, 5], [3, 3]]", m(&[&[2.0, 5.0], &[3.0, 3.0]])),
        ("[[5, 1], [1, 3]]", m(&[&[5.0, 1.0], &[1.0, 3.0]])),
        ("[[4, 6], [2, 4]]", m(&[&[4.0, 6.0], &[2.0, 4.0]])),
        ("[[ε, 7], [1, ε]]", m(&[&[EPSILON, 7.0], &[1.0, EPSILON]])),
        ("[[0.5, ε], [2, 1.5]]", m(&[&[0.5, EPSILON], &[2.0, 1.5]])),
    ]
}

/// Events simulated for the asymptotics.
const EVENTS: usize = 200;

/// The max-plus eigenvalue (Karp) and cyclicity (critical graph) of each matrix, against the
/// growth rate and period of the token game's crossing times.
pub(crate) fn eigenvalue(_quick: bool) -> Result<StudyResult, ScenarioError> {
    let mut rows = Vec::new();
    let mut findings = Vec::new();
    let mut pass = true;
    for (name, a) in matrices() {
        let lambda = a.max_cycle_mean();
        let cyclicity = a.cyclicity();
        let net = TimedEventGraph::from_matrix(&a)
            .expect("every matrix of the study has a finite entry in each row");
        let mut sim = TokenSimulator::new(net);
        let mut x = vec![0.0; a.n()];
        sim.reset(0.0, &x).expect("any finite state is a marking");
        let mut seq = vec![x.clone()];
        for _ in 0..EVENTS {
            sim.step(&[])
                .map_err(|e| ScenarioError::field("bus-network eigenvalue", name, e.to_string()))?;
            sim.state(&mut x);
            seq.push(x.clone());
        }
        let observed = eventual_periodicity(&seq, 20, 1e-9);
        let agrees = match (lambda, cyclicity, observed) {
            (Some(l), Some(c), Some(p)) => {
                (p.growth - l).abs() <= 1e-12 * (1.0 + l.abs()) && c % p.period as u64 == 0
            }
            _ => false,
        };
        let text = |v: Option<String>| Cell::from(v.unwrap_or_else(|| "none".to_string()));
        let row = vec![
            Cell::from(name),
            text(lambda.map(|l| l.to_string())),
            text(cyclicity.map(|c| c.to_string())),
            text(observed.map(|p| p.growth.to_string())),
            text(observed.map(|p| p.period.to_string())),
            text(observed.map(|p| p.transient.to_string())),
            if agrees { "yes" } else { "no" }.into(),
        ];
        rows.push(row);
        if a.is_irreducible() {
            pass &= agrees;
        } else {
            findings.push(format!(
                "{name} is reducible (t₁ never waits for t₂): each transition keeps its own \
                 cycle time, {}; Karp's λ = {} is the largest of them",
                match observed {
                    Some(p) => format!("yet one growth rate {} was observed", p.growth),
                    None => "no common growth rate or period exists".to_string(),
                },
                lambda.map_or("—".to_string(), |l| l.to_string())
            ));
        }
    }
    findings.insert(
        0,
        format!(
            "for every irreducible matrix, the token game's crossing times grow by exactly λ \
             (Karp's maximum cycle mean) per event over {EVENTS} events, with a period dividing \
             the critical graph's cyclicity; the book's matrix: λ = 4, period 2 (its \
             \"periodicity of 2\")"
        ),
    );
    Ok(StudyResult {
        system: "bus-network",
        name: "eigenvalue",
        title: EIGENVALUE,
        columns: [
            "A",
            "λ (Karp)",
            "cyclicity",
            "observed growth/event",
            "observed period",
            "transient",
            "agree",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        findings,
        pass: Some(pass),
    })
}
