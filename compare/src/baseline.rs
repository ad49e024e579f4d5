//! Regression baselines: the metrics of every system × scenario × flavour, committed as JSON
//! under `tests/baselines/`, and the check that each metric stays in its band
//! `|value − baseline| ≤ atol + rtol·|baseline|`.
//!
//! A baseline holds the run's metrics (state error, energy drift, constraint residual, engine
//! against the same-class integrator, Lyapunov exponent and trust horizon), the convergence
//! orders of the modest sweep (this flavour's and each harness integrator's), the one-step
//! error distribution and field order, the verdict and the audit codes. `xval baseline
//! --update` is the one way to write them: it prints what changed.
//!
//! **Bands.** Every metric is computed deterministically: run to run the values repeat bit for
//! bit (measured: `xval baseline` twice, identical files). What a band must absorb is a
//! different platform's `libm` (sin, cos differ by an ulp: relative changes ~1e-15, amplified a
//! few orders in an error metric) — and what it must catch is a change of physics: a 0.1 %
//! change of one parameter moves the errors by ≥ 1e-4 relative (see the tests). So errors carry
//! `rtol = 1e-6`, with an `atol` at the reference's own accuracy (1e-12: differences below it
//! are not changes of accuracy); fitted orders `atol = 0.01`; r² `atol = 1e-4`.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use crate::local::{LocalReport, LocalSpec, local};
use crate::registry::SYSTEMS;
use crate::run::{RunOptions, RunReport, run};
use crate::scenario::Scenario;
use crate::sweep::{SideKind, SweepReport, SweepSpec, modest_base, sweep};
use crate::system::System;

/// Layout version of a baseline file.
pub const SCHEMA_VERSION: u32 = 1;

/// Where baselines live, relative to the repository root.
pub const DEFAULT_DIR: &str = "tests/baselines";

/// A metric's family, which sets its band.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// A state error, residual or energy drift (SI or relative to the energy scale).
    Error,
    /// A one-step error: small by nature, so its `atol` is at round-off.
    StepError,
    /// A fitted order.
    Order,
    /// A fit's r².
    R2,
    /// A Lyapunov exponent (1/s) or a horizon (s).
    Rate,
}

impl Family {
    /// `(atol, rtol)`.
    pub fn band(self) -> (f64, f64) {
        match self {
            Family::Error => (1e-12, 1e-6),
            Family::StepError => (1e-15, 1e-6),
            Family::Order => (0.01, 0.0),
            Family::R2 => (1e-4, 0.0),
            Family::Rate => (1e-6, 1e-6),
        }
    }
}

/// One metric of a baseline, with its band.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metric {
    pub name: String,
    pub value: f64,
    pub atol: f64,
    pub rtol: f64,
}

impl Metric {
    fn new(name: impl Into<String>, value: f64, family: Family) -> Self {
        let (atol, rtol) = family.band();
        Metric {
            name: name.into(),
            value,
            atol,
            rtol,
        }
    }

    /// `|value − self.value| ≤ atol + rtol·|self.value|`.
    pub fn admits(&self, value: f64) -> bool {
        (value - self.value).abs() <= self.atol + self.rtol * self.value.abs()
    }
}

/// The committed metrics of one system × scenario × flavour.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Baseline {
    pub schema_version: u32,
    pub system: String,
    pub scenario: String,
    pub flavour: String,
    pub generator: String,
    /// The accuracy verdict (the run's verdict).
    pub verdict: String,
    /// The regression-band verdict (`tolerances.state`).
    #[serde(default)]
    pub band_verdict: String,
    /// The agreement verdict (issue 12 §1a) with the components it names.
    pub agreement: String,
    /// Codes of the audit flags raised.
    pub audit: Vec<String>,
    pub metrics: Vec<Metric>,
}

impl Baseline {
    /// `<system>.<scenario>.<flavour>.json`.
    pub fn file_name(&self) -> String {
        file_name(&self.system, &self.scenario, &self.flavour)
    }
}

/// `<system>.<scenario>.<flavour>.json`.
pub fn file_name(system: &str, scenario: &str, flavour: &str) -> String {
    format!("{system}.{scenario}.{flavour}.json")
}

/// The named scenarios of a system that baselines cover.
pub fn scenarios(system: &System) -> Vec<(&'static str, Scenario)> {
    vec![("default", (system.default_scenario)())]
}

/// Measures the baselines of every flavour of `system` in `scenario` (named `name`).
pub fn measure(
    system: &System,
    name: &str,
    scenario: &Scenario,
) -> Result<Vec<Baseline>, ScenarioError> {
    let resolved = scenario.resolve()?;
    let continuous = resolved.model.info().kind == analytic::Kind::Continuous;
    let modest = modest_base(scenario);
    let swept = if continuous {
        Some(sweep(&modest, &SweepSpec::modest(&modest.resolve()?))?)
    } else {
        None
    };
    let stepped = local(&resolved, &LocalSpec::modest(&resolved))?;
    let mut out = Vec::new();
    for flavour in system.flavours {
        let mut s = scenario.clone();
        s.flavour = Some(flavour.name.to_string());
        let resolved = s.resolve()?;
        let mut report = run(&resolved, RunOptions::default())?;
        crate::run::add_agreement(&resolved, &mut report);
        let mut metrics = run_metrics(&report);
        if let Some(swept) = &swept {
            metrics.extend(sweep_metrics(swept, flavour.name));
        }
        metrics.extend(local_metrics(&stepped, flavour.name));
        out.push(Baseline {
            schema_version: SCHEMA_VERSION,
            system: system.id().to_string(),
            scenario: name.to_string(),
            flavour: flavour.name.to_string(),
            generator: format!("xval {}", env!("CARGO_PKG_VERSION")),
            verdict: report.verdict.to_string(),
            band_verdict: report.band_verdict.to_string(),
            agreement: crate::report::tables::agreement_cell(&report),
            audit: report.audit.iter().map(|f| f.code.to_string()).collect(),
            metrics,
        });
    }
    Ok(out)
}

fn run_metrics(r: &RunReport) -> Vec<Metric> {
    let m = &r.metrics;
    let mut out = vec![
        Metric::new("run.engine.error.max", m.engine.error.max, Family::Error),
        Metric::new("run.engine.error.rms", m.engine.error.rms, Family::Error),
        Metric::new("run.engine.error.final", m.engine.error.last, Family::Error),
        Metric::new(
            "run.same_class.error.max",
            m.same_class.error.max,
            Family::Error,
        ),
        Metric::new(
            "run.engine_vs_same_class",
            m.engine_vs_same_class,
            Family::Error,
        ),
    ];
    if let Some(d) = m.engine.energy_drift {
        out.push(Metric::new(
            "run.engine.energy_drift.max",
            d.max,
            Family::Error,
        ));
        out.push(Metric::new(
            "run.engine.energy_drift.signed_final",
            d.signed_final,
            Family::Error,
        ));
    }
    if let Some(res) = m.engine.constraint_residual_max {
        out.push(Metric::new(
            "run.engine.constraint_residual.max",
            res,
            Family::Error,
        ));
    }
    for c in &r.accuracy.components {
        out.push(Metric::new(
            format!("run.accuracy.{}.error", c.name),
            c.error,
            Family::Error,
        ));
        out.push(Metric::new(
            format!("run.accuracy.{}.scale", c.name),
            c.scale,
            Family::Error,
        ));
    }
    if let Some(l) = m.trust.lambda {
        out.push(Metric::new("run.trust.lambda", l, Family::Rate));
    }
    if let Some(h) = m.trust.horizon {
        out.push(Metric::new("run.trust.horizon", h, Family::Rate));
    }
    out
}

fn sweep_metrics(s: &SweepReport, flavour: &str) -> Vec<Metric> {
    let mut out = Vec::new();
    for c in &s.convergence {
        if c.kind == SideKind::Engine && c.side != flavour {
            continue;
        }
        let side = match c.kind {
            SideKind::Engine => "engine".to_string(),
            SideKind::Harness => c.side.clone(),
        };
        if let Some(fit) = c.fit {
            out.push(Metric::new(
                format!("sweep.{side}.order"),
                fit.slope,
                Family::Order,
            ));
            out.push(Metric::new(format!("sweep.{side}.r2"), fit.r2, Family::R2));
        }
    }
    out
}

fn local_metrics(l: &LocalReport, flavour: &str) -> Vec<Metric> {
    let Some(f) = l.flavours.iter().find(|f| f.flavour == flavour) else {
        return Vec::new();
    };
    let first = &f.steps[0];
    let mut out = vec![
        Metric::new("local.step.median", first.step.median, Family::StepError),
        Metric::new("local.step.p95", first.step.p95, Family::StepError),
        Metric::new("local.step.max", first.step.max, Family::StepError),
    ];
    if let Some(field) = &first.field {
        out.push(Metric::new(
            "local.field.median",
            field.median,
            Family::StepError,
        ));
    }
    if let Some(fit) = f.step_order {
        out.push(Metric::new("local.step_order", fit.slope, Family::Order));
    }
    if let Some(fit) = f.field_order {
        out.push(Metric::new("local.field_order", fit.slope, Family::Order));
    }
    out
}

/// One metric against its baseline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricCheck {
    pub name: String,
    pub baseline: f64,
    pub value: f64,
    /// `atol + rtol·|baseline|`.
    pub band: f64,
    pub within: bool,
}

/// What a check of one file found.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "status")]
pub enum FileStatus {
    /// Every metric within its band, verdict and audit unchanged.
    Ok,
    /// No baseline file.
    Missing,
    /// Something left its band or changed.
    Changed {
        /// Metrics outside their band.
        outside: Vec<MetricCheck>,
        /// Metrics in the baseline that were not measured.
        disappeared: Vec<String>,
        /// Metrics measured that are not in the baseline.
        appeared: Vec<String>,
        /// `(baseline, now)` when the verdict changed.
        verdict: Option<(String, String)>,
        /// `(baseline, now)` when the audit codes changed.
        audit: Option<(Vec<String>, Vec<String>)>,
    },
}

/// A check of one system × scenario × flavour.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileCheck {
    pub file: String,
    #[serde(flatten)]
    pub status: FileStatus,
    /// Every metric against its baseline (empty when the file is missing).
    pub metrics: Vec<MetricCheck>,
}

impl FileCheck {
    pub fn ok(&self) -> bool {
        self.status == FileStatus::Ok
    }
}

/// The accuracy, band and agreement verdicts of a baseline, `pass (band pass, agree)`.
fn verdicts(b: &Baseline) -> String {
    format!("{} (band {}, {})", b.verdict, b.band_verdict, b.agreement)
}

/// Compares measured metrics with a committed baseline.
pub fn compare(baseline: &Baseline, now: &Baseline) -> FileCheck {
    let mut metrics = Vec::new();
    let mut disappeared = Vec::new();
    for b in &baseline.metrics {
        match now.metrics.iter().find(|m| m.name == b.name) {
            None => disappeared.push(b.name.clone()),
            Some(m) => metrics.push(MetricCheck {
                name: b.name.clone(),
                baseline: b.value,
                value: m.value,
                band: b.atol + b.rtol * b.value.abs(),
                within: b.admits(m.value),
            }),
        }
    }
    let appeared: Vec<String> = now
        .metrics
        .iter()
        .filter(|m| baseline.metrics.iter().all(|b| b.name != m.name))
        .map(|m| m.name.clone())
        .collect();
    let outside: Vec<MetricCheck> = metrics.iter().filter(|m| !m.within).cloned().collect();
    let verdict =
        (verdicts(baseline) != verdicts(now)).then(|| (verdicts(baseline), verdicts(now)));
    let audit = (baseline.audit != now.audit).then(|| (baseline.audit.clone(), now.audit.clone()));
    let status = if outside.is_empty()
        && disappeared.is_empty()
        && appeared.is_empty()
        && verdict.is_none()
        && audit.is_none()
    {
        FileStatus::Ok
    } else {
        FileStatus::Changed {
            outside,
            disappeared,
            appeared,
            verdict,
            audit,
        }
    };
    FileCheck {
        file: now.file_name(),
        status,
        metrics,
    }
}

/// The human lines of a check: one per file, then each change.
pub fn check_table(checks: &[FileCheck]) -> String {
    let mut out = String::new();
    for c in checks {
        match &c.status {
            FileStatus::Ok => out.push_str(&format!(
                "ok       {} ({} metrics)\n",
                c.file,
                c.metrics.len()
            )),
            FileStatus::Missing => out.push_str(&format!(
                "MISSING  {}: no baseline; write it with `xval baseline --update`\n",
                c.file
            )),
            FileStatus::Changed {
                outside,
                disappeared,
                appeared,
                verdict,
                audit,
            } => {
                out.push_str(&format!("CHANGED  {}\n", c.file));
                for m in outside {
                    out.push_str(&format!(
                        "  {}: {:e} → {:e} ({:+.3e}, band ±{:.1e})\n",
                        m.name,
                        m.baseline,
                        m.value,
                        m.value - m.baseline,
                        m.band
                    ));
                }
                for name in disappeared {
                    out.push_str(&format!("  {name}: in the baseline, no longer measured\n"));
                }
                for name in appeared {
                    out.push_str(&format!("  {name}: measured, not in the baseline\n"));
                }
                if let Some((a, b)) = verdict {
                    out.push_str(&format!("  verdict: {a} → {b}\n"));
                }
                if let Some((a, b)) = audit {
                    out.push_str(&format!("  audit: {a:?} → {b:?}\n"));
                }
            }
        }
    }
    let bad = checks.iter().filter(|c| !c.ok()).count();
    out.push_str(&format!(
        "{} files, {} ok, {bad} missing or changed{}\n",
        checks.len(),
        checks.len() - bad,
        if bad > 0 {
            " (if the change is intended: `xval baseline --update`, and commit the diff)"
        } else {
            ""
        }
    ));
    out
}

/// The human diff of an update.
pub fn update_table(updates: &[FileUpdate]) -> String {
    let mut out = String::new();
    for u in updates {
        match u.change {
            "unchanged" => out.push_str(&format!("unchanged {}\n", u.file)),
            "removed" => out.push_str(&format!(
                "removed   {} (no such system, scenario or flavour)\n",
                u.file
            )),
            "new" => out.push_str(&format!(
                "new       {} ({} metrics)\n",
                u.file,
                u.metrics.len()
            )),
            _ => {
                out.push_str(&format!("changed   {}\n", u.file));
                for m in &u.metrics {
                    let line = match (m.old, m.new) {
                        (Some(a), Some(b)) => format!(
                            "{a:e} → {b:e} ({:+.3e} relative{})",
                            (b - a) / a.abs().max(f64::MIN_POSITIVE),
                            if m.within_old_band {
                                ", within the old band"
                            } else {
                                ", OUTSIDE the old band"
                            }
                        ),
                        (None, Some(b)) => format!("new: {b:e}"),
                        (Some(a), None) => format!("removed (was {a:e})"),
                        (None, None) => String::new(),
                    };
                    out.push_str(&format!("  {}: {line}\n", m.name));
                }
                if let Some((a, b)) = &u.verdict {
                    out.push_str(&format!("  verdict: {a} → {b}\n"));
                }
                if let Some((a, b)) = &u.audit {
                    out.push_str(&format!("  audit: {a:?} → {b:?}\n"));
                }
            }
        }
    }
    out
}

/// Why a baseline file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum BaselineError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("{}: not a baseline file ({reason}); refresh it with `xval baseline --update`", path.display())]
    Parse { path: PathBuf, reason: String },
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// Reads a baseline file; `None` when it does not exist.
pub fn load(path: &Path) -> Result<Option<Baseline>, BaselineError> {
    match fs::read_to_string(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(source) => Err(BaselineError::Io {
            path: path.to_path_buf(),
            source,
        }),
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| BaselineError::Parse {
                path: path.to_path_buf(),
                reason: e.to_string(),
            }),
    }
}

/// The systems to cover: all, or the one named.
fn selected(only: Option<&str>) -> Result<Vec<&'static System>, ScenarioError> {
    Ok(match only {
        None => SYSTEMS.iter().collect(),
        Some(id) => vec![crate::registry::find(id)?],
    })
}

/// Measures every (selected) system and checks it against the files in `dir`.
pub fn check(dir: &Path, only: Option<&str>) -> Result<Vec<FileCheck>, BaselineError> {
    let mut out = Vec::new();
    for system in selected(only)? {
        for (name, scenario) in scenarios(system) {
            for now in measure(system, name, &scenario)? {
                let path = dir.join(now.file_name());
                out.push(match load(&path)? {
                    None => FileCheck {
                        file: now.file_name(),
                        status: FileStatus::Missing,
                        metrics: Vec::new(),
                    },
                    Some(baseline) => compare(&baseline, &now),
                });
            }
        }
    }
    Ok(out)
}

/// What `--update` changed in one file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileUpdate {
    pub file: String,
    /// `new`, `changed` or `unchanged`.
    pub change: &'static str,
    /// Metrics whose value changed at all (old `None`: new metric; new `None`: removed).
    pub metrics: Vec<MetricChange>,
    pub verdict: Option<(String, String)>,
    pub audit: Option<(Vec<String>, Vec<String>)>,
}

/// One metric's old and new value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricChange {
    pub name: String,
    pub old: Option<f64>,
    pub new: Option<f64>,
    /// Whether the new value lies in the old band.
    pub within_old_band: bool,
}

/// Measures every (selected) system, writes its files into `dir` and says what changed;
/// files of systems, scenarios or flavours no longer registered are removed (all systems
/// only).
pub fn update(dir: &Path, only: Option<&str>) -> Result<Vec<FileUpdate>, BaselineError> {
    fs::create_dir_all(dir).map_err(|source| BaselineError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    let mut written = Vec::new();
    for system in selected(only)? {
        for (name, scenario) in scenarios(system) {
            for now in measure(system, name, &scenario)? {
                let path = dir.join(now.file_name());
                let old = load(&path).ok().flatten();
                out.push(diff(old.as_ref(), &now));
                let mut text = serde_json::to_string_pretty(&now).expect("a baseline serialises");
                text.push('\n');
                crate::files::write_atomically(&path, &text).map_err(|e| BaselineError::Io {
                    path: e.path,
                    source: e.source,
                })?;
                written.push(now.file_name());
            }
        }
    }
    if only.is_none() {
        out.extend(remove_stale(dir, &written)?);
    }
    Ok(out)
}

fn remove_stale(dir: &Path, keep: &[String]) -> Result<Vec<FileUpdate>, BaselineError> {
    let io = |source| BaselineError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut stale = Vec::new();
    for entry in fs::read_dir(dir).map_err(io)? {
        let name = entry.map_err(io)?.file_name().to_string_lossy().to_string();
        if name.ends_with(".json") && !keep.contains(&name) {
            let path = dir.join(&name);
            fs::remove_file(&path).map_err(|source| BaselineError::Io { path, source })?;
            stale.push(name);
        }
    }
    stale.sort();
    Ok(stale
        .into_iter()
        .map(|file| FileUpdate {
            file,
            change: "removed",
            metrics: Vec::new(),
            verdict: None,
            audit: None,
        })
        .collect())
}

fn diff(old: Option<&Baseline>, now: &Baseline) -> FileUpdate {
    let Some(old) = old else {
        return FileUpdate {
            file: now.file_name(),
            change: "new",
            metrics: now
                .metrics
                .iter()
                .map(|m| MetricChange {
                    name: m.name.clone(),
                    old: None,
                    new: Some(m.value),
                    within_old_band: false,
                })
                .collect(),
            verdict: None,
            audit: None,
        };
    };
    let mut metrics = Vec::new();
    for m in &now.metrics {
        match old.metrics.iter().find(|o| o.name == m.name) {
            Some(o) if o.value.to_bits() == m.value.to_bits() => {}
            Some(o) => metrics.push(MetricChange {
                name: m.name.clone(),
                old: Some(o.value),
                new: Some(m.value),
                within_old_band: o.admits(m.value),
            }),
            None => metrics.push(MetricChange {
                name: m.name.clone(),
                old: None,
                new: Some(m.value),
                within_old_band: false,
            }),
        }
    }
    for o in &old.metrics {
        if now.metrics.iter().all(|m| m.name != o.name) {
            metrics.push(MetricChange {
                name: o.name.clone(),
                old: Some(o.value),
                new: None,
                within_old_band: false,
            });
        }
    }
    let verdict = (verdicts(old) != verdicts(now)).then(|| (verdicts(old), verdicts(now)));
    let audit = (old.audit != now.audit).then(|| (old.audit.clone(), now.audit.clone()));
    let same_bands = old
        .metrics
        .iter()
        .zip(&now.metrics)
        .all(|(a, b)| a.name == b.name && a.atol == b.atol && a.rtol == b.rtol)
        && old.metrics.len() == now.metrics.len();
    let change = if metrics.is_empty() && verdict.is_none() && audit.is_none() && same_bands {
        "unchanged"
    } else {
        "changed"
    };
    FileUpdate {
        file: now.file_name(),
        change,
        metrics,
        verdict,
        audit,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn baseline(metrics: Vec<Metric>) -> Baseline {
        Baseline {
            schema_version: SCHEMA_VERSION,
            system: "s".into(),
            scenario: "default".into(),
            flavour: "f".into(),
            generator: "test".into(),
            verdict: "pass".into(),
            band_verdict: "pass".into(),
            agreement: "agree".into(),
            audit: vec![],
            metrics,
        }
    }

    #[test]
    fn band_is_atol_plus_rtol_of_the_baseline() {
        let m = Metric {
            name: "x".into(),
            value: 2.0,
            atol: 0.1,
            rtol: 0.05,
        };
        // Band 0.1 + 0.05·2 = 0.2.
        assert!(m.admits(2.199) && m.admits(1.801));
        assert!(!m.admits(2.201) && !m.admits(1.799));
    }

    #[test]
    fn compare_reports_outside_disappeared_and_appeared() {
        let old = baseline(vec![
            Metric::new("a", 1.0, Family::Error),
            Metric::new("b", 1.0, Family::Error),
        ]);
        let mut now = baseline(vec![
            Metric::new("a", 1.0 + 1e-9, Family::Error),
            Metric::new("c", 1.0, Family::Error),
        ]);
        now.audit = vec!["energy-drift".into()];
        let check = compare(&old, &now);
        let FileStatus::Changed {
            outside,
            disappeared,
            appeared,
            verdict,
            audit,
        } = check.status
        else {
            panic!("{check:?}")
        };
        assert!(outside.is_empty(), "1e-9 is within rtol 1e-6");
        assert_eq!(disappeared, ["b"]);
        assert_eq!(appeared, ["c"]);
        assert!(verdict.is_none());
        assert!(audit.is_some());
        assert!(compare(&old, &old).ok());
    }

    #[test]
    fn diff_names_changed_new_and_removed_metrics() {
        let old = baseline(vec![
            Metric::new("a", 1.0, Family::Error),
            Metric::new("b", 1.0, Family::Error),
        ]);
        let now = baseline(vec![
            Metric::new("a", 2.0, Family::Error),
            Metric::new("c", 1.0, Family::Error),
        ]);
        let d = diff(Some(&old), &now);
        assert_eq!(d.change, "changed");
        let names: Vec<(&str, bool, bool)> = d
            .metrics
            .iter()
            .map(|m| (m.name.as_str(), m.old.is_some(), m.new.is_some()))
            .collect();
        assert_eq!(
            names,
            [("a", true, true), ("c", false, true), ("b", true, false)]
        );
        assert_eq!(diff(Some(&old), &old).change, "unchanged");
        assert_eq!(diff(None, &old).change, "new");
    }
}
