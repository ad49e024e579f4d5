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

/// `pass`, `fail` or `diverged`: the word every report prints, and the CSS class of the
/// HTML report's cell.
impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "fail",
            Verdict::Diverged => "diverged",
        })
    }
}
