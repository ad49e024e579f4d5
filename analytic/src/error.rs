//! Typed errors of the models: every one names the offending field and value.

use thiserror::Error;

use crate::num::Num;

/// Why a model, a parameter set, a state or an input was refused.
///
/// The `field` strings are what a user typed or can type (`m`, `state[1]`, `input[0]`), so a
/// front end can print the error as it stands.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// No registered model has this id; `suggestion` is ` — did you mean 'ID'?` for a known
    /// id that differs only in case or by at most two letters, else empty.
    #[error("unknown system '{id}'{suggestion} (known: {known})")]
    UnknownSystem {
        /// The id as typed.
        id: String,
        /// ` — did you mean 'ID'?`, or empty.
        suggestion: String,
        /// The known ids, comma-separated.
        known: String,
    },
    /// The model has no parameter with this name.
    #[error("unknown parameter '{name}' for {system} (parameters: {allowed})")]
    UnknownParam {
        /// The system's id.
        system: &'static str,
        /// The name as given.
        name: String,
        /// The system's parameter names, comma-separated.
        allowed: String,
    },
    /// The same parameter was given twice.
    #[error("parameter '{name}' given twice")]
    DuplicateParam {
        /// The parameter's name.
        name: String,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{field} = {}: must be a finite number", Num(*value))]
    NonFinite {
        /// What the number is (`state q`, `parameter g`, `t`).
        field: String,
        /// The value given.
        value: f64,
    },
    /// A value outside the physical domain of the model.
    #[error("{field} = {}: {allowed}", Num(*value))]
    OutOfDomain {
        /// What the number is (`parameter m`, `state h1`).
        field: String,
        /// The value given.
        value: f64,
        /// What the model admits, in words (`must be > 0 (kg)`).
        allowed: String,
    },
    /// A vector with the wrong number of entries.
    #[error(
        "{field} has {got} {}; {system} takes {expected} ({names})",
        if *got == 1 { "entry" } else { "entries" }
    )]
    WrongLength {
        /// The system's id.
        system: &'static str,
        /// Which vector (`state`, `input`).
        field: &'static str,
        /// The model's length.
        expected: usize,
        /// The length given.
        got: usize,
        /// The entries' names, comma-separated.
        names: String,
    },
    /// The model has no variant with this name.
    #[error("unknown variant '{name}' for {system} (variants: {allowed})")]
    UnknownVariant {
        /// The system's id.
        system: &'static str,
        /// The name as given.
        name: String,
        /// The system's variant names, comma-separated.
        allowed: String,
    },
}

impl ModelError {
    /// An unknown system id among the `known` ones, with a "did you mean" for the closest.
    pub fn unknown_system<'a>(id: &str, known: impl Iterator<Item = &'a str> + Clone) -> Self {
        let suggestion = closest(id, known.clone())
            .map_or_else(String::new, |k| format!(" — did you mean '{k}'?"));
        ModelError::UnknownSystem {
            id: id.to_string(),
            suggestion,
            known: known.collect::<Vec<_>>().join(", "),
        }
    }
}

/// The name among `known` that `typed` most likely meant: equal ignoring case, else the
/// nearest within two edits (Levenshtein), else none.
pub fn closest<'a>(typed: &str, known: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let lower = typed.to_lowercase();
    // Names longer than any id are not typos of one (and would cost time).
    if lower.chars().count() > 64 {
        return None;
    }
    known
        .map(|k| {
            let d = if k.to_lowercase() == lower {
                0
            } else {
                edit_distance(&lower, &k.to_lowercase())
            };
            (d, k)
        })
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

/// Why a stepper could not advance.
///
/// Displayed as what went wrong and when (`… at t = 1.5 s`); a caller that prints the time
/// itself (or, for a discrete system, the event number) uses [`StepError::cause`].
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The state became NaN or infinite.
    NonFinite {
        /// Simulated time of the failed step (s).
        t: f64,
        /// The state component's name.
        component: String,
        /// Its value (NaN or ±inf).
        value: f64,
    },
    /// A state component grew beyond the magnitude the comparator treats as a blow-up (still
    /// finite, but no physical trajectory of the model gets there).
    BlownUp {
        /// Simulated time of the failed step (s).
        t: f64,
        /// The state component's name.
        component: String,
        /// Its value.
        value: f64,
        /// The magnitude it exceeded.
        bound: f64,
    },
    /// The state left the domain in which the model is defined.
    LeftDomain {
        /// Simulated time of the failed step (s).
        t: f64,
        /// Which bound of the domain was crossed, in words.
        reason: String,
    },
    /// The reference integrator gave up (step size underflow, too many steps, stiffness).
    Integrator {
        /// Simulated time at which it gave up (s).
        t: f64,
        /// The integrator's own reason.
        reason: String,
    },
    /// An exact (integer) formulation of a discrete system ran out of range at event `k`:
    /// reported, never wrapped.
    Overflow {
        /// The event number.
        k: u64,
        /// Which quantity ran out of range.
        reason: String,
    },
}

impl StepError {
    /// Simulated time at which the failure happened (the event number `k` for a discrete
    /// system).
    pub fn time(&self) -> f64 {
        match self {
            StepError::NonFinite { t, .. }
            | StepError::BlownUp { t, .. }
            | StepError::LeftDomain { t, .. }
            | StepError::Integrator { t, .. } => *t,
            StepError::Overflow { k, .. } => *k as f64,
        }
    }

    /// What went wrong, without when.
    pub fn cause(&self) -> String {
        match self {
            StepError::NonFinite {
                component, value, ..
            } => format!("state became non-finite ({component} = {})", Num(*value)),
            StepError::BlownUp {
                component,
                value,
                bound,
                ..
            } => format!(
                "state blew up ({component} = {}, beyond the bound ±{bound:e})",
                Num(*value)
            ),
            StepError::LeftDomain { reason, .. } => format!("left the model's domain: {reason}"),
            StepError::Integrator { reason, .. } => {
                format!("reference integrator failed: {reason}")
            }
            StepError::Overflow { reason, .. } => format!("exact integers out of range: {reason}"),
        }
    }
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::Overflow { k, .. } => write!(f, "{} at k = {k}", self.cause()),
            _ => write!(f, "{} at t = {} s", self.cause(), Num(self.time())),
        }
    }
}

impl std::error::Error for StepError {}
