//! `xval check FILE`: is the derivation in a user's system file right? (issue 14)
//!
//! A system file (`examples/systems/*.toml`, read by the `sysfile` crate) gives a state model
//! `ẋ = f(x, u)` and, optionally, the system's Lagrangian `L(q, q̇)` with its generalised forces
//! `Q`. Every opinion `check` can form is compared with the user's `f`:
//!
//! * **the Lagrangian's equations of motion**, `d/dt ∂L/∂q̇ − ∂L/∂q = Q`, solved for `q̈` with
//!   exact derivatives, at [`sysfile::agreement::LAGRANGIAN_SAMPLES`] seeded states of the file's
//!   sampling box, to [`sysfile::agreement::LAGRANGIAN_TOL`] relative;
//! * **an engine's physics**, through the agreement verdict (`crate::agreement`), once the
//!   file's mechanism (`[[body]]`, `[[joint]]`) can be built into a scene — not yet: such files
//!   are refused, and this opinion is `inconclusive` with that reason.
//!
//! The verdict is `disagree` when an opinion disagrees, `agree` when one agrees and none
//! disagrees, else `inconclusive`; the text names what was compared, so an `agree` never hides
//! that only one opinion was formed.

use analytic::{Num, Params};
use serde::Serialize;
use sysfile::agreement::{LAGRANGIAN_SAMPLES, LAGRANGIAN_TOL};
use sysfile::{FieldMismatch, SystemFile, compare_fields};

use crate::agreement::Verdict;
use crate::eval::per_second;

/// The seed of the sampled states: fixed, so the same file gives the same bytes.
pub const SEED: u64 = 0x5EED_0014;

/// One opinion on the user's `f`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Opinion {
    /// What the user's `f` was compared with.
    pub against: &'static str,
    /// What the comparison says.
    pub verdict: Verdict,
    /// The finding, or why nothing was compared, in words.
    pub text: String,
    /// The state component that differs most, on `disagree`.
    pub component: Option<&'static str>,
    /// Sampled states compared (0 when nothing was).
    pub samples: usize,
    /// Largest relative difference `|a − b| / (1 + |b|)` over components and samples, on
    /// `agree`.
    pub worst: Option<f64>,
}

/// What `xval check` found for one file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckReport {
    /// The file as named.
    pub file: String,
    /// The system's id and title, from `[system]`.
    pub system: &'static str,
    /// See [`CheckReport::system`].
    pub title: &'static str,
    /// The verdict over every opinion.
    pub verdict: Verdict,
    /// Each opinion, in the order they are formed.
    pub opinions: Vec<Opinion>,
}

/// Checks `file`'s `f` with the parameter values `params` (the file's `[params]` with any
/// overrides applied, see [`Params::resolve`]).
pub fn check(file: &SystemFile, params: &Params) -> Result<CheckReport, analytic::ModelError> {
    let info = file.info();
    let mut opinions = Vec::new();
    opinions.push(match info.variants.get(1) {
        None => Opinion {
            against: "its Lagrangian",
            verdict: Verdict::Inconclusive,
            text: "the file has no [lagrangian]: give L and Q to have f checked against \
                   the equations of motion they imply"
                .to_string(),
            component: None,
            samples: 0,
            worst: None,
        },
        Some(_) => {
            let f = file.build(params, 0)?;
            let lagrangian = file.build(params, 1)?;
            let bounds = analytic::DynModel::sampling_box(&f);
            match compare_fields(
                &f,
                &lagrangian,
                &bounds,
                LAGRANGIAN_SAMPLES,
                SEED,
                LAGRANGIAN_TOL,
            ) {
                Ok(a) => Opinion {
                    against: "its Lagrangian",
                    verdict: Verdict::Agree,
                    text: format!(
                        "f and the equations of motion of L agree at {} sampled states (largest \
                         relative difference {:.2e}, tolerance {})",
                        a.samples,
                        a.worst,
                        Num(LAGRANGIAN_TOL)
                    ),
                    component: None,
                    samples: a.samples,
                    worst: Some(a.worst),
                },
                Err(m) => mismatch(&m),
            }
        }
    });
    opinions.push(Opinion {
        against: "an engine",
        verdict: Verdict::Inconclusive,
        text: "no mechanism to build a scene from: [[body]] and [[joint]] are not supported yet, \
               so no engine was run"
            .to_string(),
        component: None,
        samples: 0,
        worst: None,
    });
    let verdict = if opinions.iter().any(|o| o.verdict == Verdict::Disagree) {
        Verdict::Disagree
    } else if opinions.iter().any(|o| o.verdict == Verdict::Agree) {
        Verdict::Agree
    } else {
        Verdict::Inconclusive
    };
    Ok(CheckReport {
        file: file.path.clone(),
        system: info.id,
        title: info.title,
        verdict,
        opinions,
    })
}

fn mismatch(m: &FieldMismatch) -> Opinion {
    let rate = per_second(m.unit);
    let every = if m.failing == m.samples {
        format!("at every one of {} sampled states", m.samples)
    } else {
        format!("at {} of {} sampled states", m.failing, m.samples)
    };
    Opinion {
        against: "its Lagrangian",
        verdict: Verdict::Disagree,
        text: format!(
            "{}: your f differs from the equations of motion of L {every}; largest near {}: \
             your f gives {:.6e} {rate}, L's gives {:.6e} (difference {:.3e})",
            m.component,
            m.at,
            m.a,
            m.b,
            m.a - m.b
        ),
        component: Some(m.component),
        samples: m.samples,
        worst: None,
    }
}

impl CheckReport {
    /// The text `xval check` prints: the system, one line per opinion, the verdict.
    pub fn text(&self) -> String {
        let mut out = format!("{} ({}) from {}\n", self.system, self.title, self.file);
        for o in &self.opinions {
            out.push_str(&format!(
                "against {}: {} — {}\n",
                o.against, o.verdict, o.text
            ));
        }
        let formed: Vec<&str> = self
            .opinions
            .iter()
            .filter(|o| o.verdict != Verdict::Inconclusive)
            .map(|o| o.against)
            .collect();
        out.push_str(&format!(
            "verdict: {}{}\n",
            self.verdict,
            if formed.is_empty() {
                String::new()
            } else {
                format!(" (formed against {})", formed.join(" and "))
            }
        ));
        out
    }
}
