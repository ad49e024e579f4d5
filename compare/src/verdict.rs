//! A run's verdict: pass, fail or diverged — the word every report prints for it.

use serde::{Deserialize, Serialize};

/// Pass, fail or diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every checked metric within its tolerance.
    Pass,
    /// A metric exceeded its tolerance (see [`RunReport::failures`](crate::run::RunReport::failures)).
    Fail,
    /// A side became non-finite, left the model's domain or blew up, or a metric is not
    /// finite.
    Diverged,
}

impl Verdict {
    /// `pass`, `fail` or `diverged`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Diverged => "diverged",
        }
    }
}
