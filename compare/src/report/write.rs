//! Writing a report directory: `report.json` (without timings or trajectories), `timings.json`,
//! `summary.md`, `index.html` and the CSV trajectories, each written atomically, then the
//! stale files of an older report removed by its manifest.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::files::{self, WriteError, write_atomically};
use crate::registry::SYSTEMS;
use crate::run::Timings;

use super::markdown::summary_markdown;
use super::model::{Budget, BuildTimings, Report, SCHEMA_VERSION};

/// Wall-clock figures of a report, kept apart from `report.json` so that file is the same
/// bytes from run to run.
#[derive(Debug, Serialize)]
struct TimingsFile<'a> {
    schema_version: u32,
    runs: Vec<RunTimings<'a>>,
    build: &'a BuildTimings,
    /// Work per section and the longest piece (see [`Budget`]).
    budget: Budget,
}

#[derive(Debug, Serialize)]
struct RunTimings<'a> {
    system: &'a str,
    flavour: &'a str,
    timings: Timings,
}

/// Removes every `timings` field, at any depth: wall-clock figures are the only fields that
/// differ from run to run, and all of them live under that name.
pub fn strip_timings(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("timings");
            map.values_mut().for_each(strip_timings);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_timings),
        _ => {}
    }
}

/// The content of `report.json`: the report without wall-clock timings (in `timings.json`)
/// and trajectories (in the plots and the CSV files), so it is the same bytes from run to run.
pub fn json(report: &Report) -> serde_json::Value {
    let mut value = serde_json::to_value(report).expect("a report serialises");
    strip_timings(&mut value);
    if let Some(runs) = value.get_mut("runs").and_then(|r| r.as_array_mut()) {
        for run in runs {
            if let Some(obj) = run.as_object_mut() {
                obj.remove("trajectory");
            }
        }
    }
    value
}

/// Writes `index.html`, `report.json`, `timings.json`, `summary.md` (and with `csv` the
/// trajectories; without `timings` no `timings.json`) into `dir`, created if needed. Once they are complete, the files an older
/// report wrote there and this one did not are removed — only those, as listed in the
/// directory's manifest ([`files::MANIFEST`]; without one, the names a report writes) — and
/// the manifest is replaced.
pub fn write(
    report: &Report,
    dir: &Path,
    csv: bool,
    timings: bool,
) -> Result<Vec<PathBuf>, WriteError> {
    fs::create_dir_all(dir).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        source,
    })?;
    let rendering_started = Instant::now();
    let value = json(report);
    let html = super::html::render(report);
    let summary = summary_markdown(report);
    let report_json = pretty(&value);
    let rendering = rendering_started.elapsed().as_secs_f64();
    let timings_file = TimingsFile {
        schema_version: SCHEMA_VERSION,
        runs: report
            .runs
            .iter()
            .map(|r| RunTimings {
                system: r.system,
                flavour: r.scenario.flavour,
                timings: r.timings,
            })
            .collect(),
        build: &report.timings,
        budget: Budget::of(&report.timings, rendering),
    };
    let mut files = vec![
        ("index.html".to_string(), html),
        ("report.json".to_string(), report_json),
        ("summary.md".to_string(), summary),
    ];
    if timings {
        files.insert(2, ("timings.json".to_string(), pretty(&timings_file)));
    }
    if csv {
        fs::create_dir_all(dir.join("csv")).map_err(|source| WriteError {
            path: dir.join("csv"),
            source,
        })?;
        for r in &report.runs {
            if let Some(tr) = &r.trajectory {
                files.push((
                    csv_name(r.system, r.scenario.flavour),
                    trajectory_csv(&r.scenario.states, tr),
                ));
            }
        }
    }
    let old = files::read_manifest(dir).unwrap_or_else(names_a_report_writes);
    let mut written = Vec::new();
    let mut names = Vec::new();
    for (name, content) in files {
        let path = dir.join(&name);
        write_atomically(&path, &content)?;
        written.push(path);
        names.push(name);
    }
    files::replace_manifest(dir, &old, &names)?;
    Ok(written)
}

/// The name of a run's trajectory file in a report directory.
fn csv_name(system: &str, flavour: &str) -> String {
    format!("csv/{system}-{flavour}.csv")
}

/// What a report of an xval without manifests may have written: its four files and a CSV per
/// system and flavour.
fn names_a_report_writes() -> std::collections::BTreeSet<String> {
    let mut names: std::collections::BTreeSet<String> =
        ["index.html", "report.json", "timings.json", "summary.md"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    for s in SYSTEMS {
        for f in s.flavours {
            names.insert(csv_name(s.model.info.id, f.name));
        }
    }
    names
}

/// Trajectories as CSV: `t`, then `reference_<state>`, `engine_<state>`, `same_class_<state>`
/// per state, `engine_error`, and the energies when the model has one.
pub fn trajectory_csv(states: &[&str], tr: &crate::run::Trajectory) -> String {
    let mut header = vec!["t".to_string()];
    for side in ["reference", "engine", "same_class"] {
        header.extend(states.iter().map(|s| format!("{side}_{s}")));
    }
    header.push("engine_error".to_string());
    let energy = !tr.engine_energy.is_empty();
    if energy {
        header.extend(["engine_energy".to_string(), "reference_energy".to_string()]);
    }
    let mut out = header.join(",");
    out.push('\n');
    for k in 0..tr.t.len() {
        let mut row = vec![tr.t[k]];
        for side in [&tr.reference, &tr.engine, &tr.same_class] {
            row.extend(side.iter().map(|c| c[k]));
        }
        row.push(tr.engine_error[k]);
        if energy {
            row.extend([tr.engine_energy[k], tr.reference_energy[k]]);
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

fn pretty<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("report values serialise");
    s.push('\n');
    s
}
