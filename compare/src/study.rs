//! Studies: system-specific experiments the report runs beside the default scenarios — a
//! servo's error against its gain, a no-slip constraint's convergence order, the high-gain loop
//! turning a dynamic model into a kinematic one. Each gives a table and its findings in words.

use serde::Serialize;

use crate::error::ScenarioError;

/// One table cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Cell {
    Number(f64),
    Text(String),
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Cell::Number(v)
    }
}

impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Cell::Text(v.to_string())
    }
}

impl From<String> for Cell {
    fn from(v: String) -> Self {
        Cell::Text(v)
    }
}

impl std::fmt::Display for Cell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cell::Number(v) => f.write_str(&crate::text::sci(Some(*v))),
            Cell::Text(t) => f.write_str(t),
        }
    }
}

/// What a study found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyResult {
    pub system: &'static str,
    pub name: &'static str,
    pub title: &'static str,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
    /// The conclusions, with their numbers (`error ∝ k^-1.00 (r² = 0.9999)`).
    pub findings: Vec<String>,
    /// `Some(false)` when what the study expected did not happen.
    pub pass: Option<bool>,
}

/// A registered study.
pub struct Study {
    /// Kebab-case name, unique within its system.
    pub name: &'static str,
    pub title: &'static str,
    /// Runs the study; `quick` asks for fewer or shorter runs.
    pub run: fn(quick: bool) -> Result<StudyResult, ScenarioError>,
}
