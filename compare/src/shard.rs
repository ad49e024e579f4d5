//! Sharded studies: a large study — a convergence sweep ([`crate::sweep::SweepPlan`]), a
//! speed–accuracy front ([`crate::front::FrontPlan`]) — cut into independent **units** of work
//! in a fixed order, run on many machines and merged into the report one machine would give.
//!
//! A [`Plan`] lists its units by id (a run id such as `engine impulse dt=0.004166 substeps=4`)
//! before running any of them. Shard `I` of `N` runs the units `k` with `k mod N = I` (round
//! robin: the costly small steps are spread over the shards) and writes
//! `shard-I-of-N.jsonl`, through a temporary file and a rename: a header line (the study, the
//! shard, the number of units and what rebuilds the plan), then one line per unit it ran,
//! `{"unit": k, "id": …, "output": …}`. [`Shards::read`] reads a directory of them back and
//! checks that they are one split of one plan — the same header in every file, every shard
//! present once, every unit once and in the file that owns it — and [`Shards::assemble`]
//! rebuilds the plan from the header (running nothing) and assembles the outputs with the same
//! code the unsharded study uses ([`run_whole`]): N shards merged give the same report.
//!
//! The units draw no random numbers (every run is deterministic), so a unit's id is its whole
//! identity; a unit's output is the same bytes wherever it runs on one platform (across
//! platforms, build with `enhanced-determinism`; the merge refuses shards whose plans differ).
//! Outputs travel as JSON with `serde_json`'s `float_roundtrip`: every `f64` comes back bit
//! for bit. Wall-clock figures live under `timings` keys, in the outputs as in the reports.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::ScenarioError;
use crate::files::{WriteError, write_atomically};
use crate::progress::Progress;

/// The `format` of a shard file's header.
pub const FORMAT: &str = "xval-shard";

/// Version of the shard file layout; a merge refuses other versions.
pub const VERSION: u32 = 1;

/// Shard `index` of `count`: the units `k` with `k mod count = index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Every unit: the unsharded study.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` (counted from 0) of `count`; `None` unless `index < count`.
    pub fn new(index: usize, count: usize) -> Option<Shard> {
        (index < count).then_some(Shard { index, count })
    }

    pub fn index(self) -> usize {
        self.index
    }

    pub fn count(self) -> usize {
        self.count
    }

    /// Whether unit `unit` is this shard's.
    pub fn owns(self, unit: usize) -> bool {
        unit % self.count == self.index
    }

    /// `shard-I-of-N.jsonl`.
    pub fn file_name(self) -> String {
        format!("shard-{}-of-{}.jsonl", self.index, self.count)
    }
}

/// A study cut into units of work that run independently, in any order, anywhere.
pub trait Plan: Sized {
    /// The study's name in a shard file's header (`sweep`, `front`).
    const STUDY: &'static str;
    /// What rebuilds the plan without running anything.
    type Header: Serialize + DeserializeOwned;
    /// What one unit gives.
    type Output: Serialize + DeserializeOwned;
    /// The assembled study.
    type Report;

    /// The units' ids, in order.
    fn ids(&self) -> &[String];
    /// Runs unit `unit`.
    fn run_unit(&self, unit: usize) -> Result<Self::Output, ScenarioError>;
    fn header(&self) -> Self::Header;
    fn from_header(header: Self::Header) -> Result<Self, ScenarioError>;
    /// The study from every unit's output, in unit order; `seconds` of wall clock were spent.
    fn assemble(
        &self,
        outputs: Vec<Self::Output>,
        seconds: f64,
    ) -> Result<Self::Report, ScenarioError>;
}

/// Runs the units `shard` owns, in order, telling `progress` of each; returns `(unit, output)`.
pub fn run_units<P: Plan>(
    plan: &P,
    shard: Shard,
    progress: &dyn Progress,
) -> Result<Vec<(usize, P::Output)>, ScenarioError> {
    let owned: Vec<usize> = (0..plan.ids().len()).filter(|&k| shard.owns(k)).collect();
    progress.begin(owned.len());
    owned
        .into_iter()
        .map(|k| {
            let output = plan.run_unit(k)?;
            progress.done(&plan.ids()[k]);
            Ok((k, output))
        })
        .collect()
}

/// Runs every unit and assembles the study: the unsharded run.
pub fn run_whole<P: Plan>(plan: &P, progress: &dyn Progress) -> Result<P::Report, ScenarioError> {
    let started = Instant::now();
    let outputs = run_units(plan, Shard::WHOLE, progress)?
        .into_iter()
        .map(|(_, output)| output)
        .collect();
    plan.assemble(outputs, started.elapsed().as_secs_f64())
}

/// The first line of a shard file.
#[derive(Debug, Serialize, Deserialize)]
struct HeaderLine {
    format: String,
    version: u32,
    study: String,
    shard: usize,
    of: usize,
    units: usize,
    plan: Value,
    timings: ShardTimings,
}

/// Wall-clock seconds the shard took.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct ShardTimings {
    total: f64,
}

/// One unit's line.
#[derive(Debug, Serialize, Deserialize)]
struct UnitLine {
    unit: usize,
    id: String,
    output: Value,
}

/// Runs the units `shard` owns and writes them to `dir/shard-I-of-N.jsonl` (the directory is
/// created if needed); returns the path and the number of units written.
pub fn write_shard<P: Plan>(
    plan: &P,
    shard: Shard,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<(PathBuf, usize), ShardError> {
    // Before the work: a directory that cannot be made or written into, or a shard file that
    // cannot be replaced, fails now, not after hours.
    crate::files::check_output(&dir.join(shard.file_name()))?;
    let started = Instant::now();
    let outputs = run_units(plan, shard, progress)?;
    let header = HeaderLine {
        format: FORMAT.to_string(),
        version: VERSION,
        study: P::STUDY.to_string(),
        shard: shard.index,
        of: shard.count,
        units: plan.ids().len(),
        plan: to_value(&plan.header()),
        timings: ShardTimings {
            total: started.elapsed().as_secs_f64(),
        },
    };
    let mut text = json_line(&header);
    for (k, output) in &outputs {
        text.push_str(&json_line(&UnitLine {
            unit: *k,
            id: plan.ids()[*k].clone(),
            output: to_value(output),
        }));
    }
    let path = dir.join(shard.file_name());
    write_atomically(&path, &text)?;
    Ok((path, outputs.len()))
}

/// Serialises a value the study's own types describe.
fn to_value(value: &impl Serialize) -> Value {
    // The plans' headers and outputs are plain data with finite numbers: they serialise.
    serde_json::to_value(value).expect("shard values serialise")
}

/// A record as one line of JSON.
fn json_line(value: &impl Serialize) -> String {
    let mut line = serde_json::to_string(value).expect("shard lines serialise");
    line.push('\n');
    line
}

/// Why shards could not be written or merged. Each names the file (and line) and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum ShardError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{}: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: no shard files (shard-I-of-N.jsonl) in it", dir.display())]
    NoShards { dir: PathBuf },
    #[error("{}:{line}: {message}", path.display())]
    Line {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
}

/// The shard files of one split of one plan, read back and checked.
#[derive(Debug)]
pub struct Shards {
    dir: PathBuf,
    study: String,
    /// The header's plan, the same in every file.
    plan: Value,
    /// The output of each unit, in unit order, with its id and the file it came from.
    units: Vec<(String, Value, PathBuf)>,
    /// Wall-clock seconds summed over the shards.
    seconds: f64,
}

impl Shards {
    /// Reads every `shard-I-of-N.jsonl` of `dir`: one N, shards 0 … N−1 each present once,
    /// the same plan in every header, every unit once and in the file of the shard that owns
    /// it.
    pub fn read(dir: &Path) -> Result<Shards, ShardError> {
        let read_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| ShardError::Read { path, source }
        };
        let mut files: Vec<(Shard, PathBuf)> = Vec::new();
        for entry in fs::read_dir(dir).map_err(read_err(dir))? {
            let path = entry.map_err(read_err(dir))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if let Some(shard) = parse_file_name(name) {
                files.push((shard, path));
            }
        }
        files.sort_by_key(|(s, _)| s.index);
        let Some((first, _)) = files.first() else {
            return Err(ShardError::NoShards {
                dir: dir.to_path_buf(),
            });
        };
        let count = first.count;
        if let Some((other, path)) = files.iter().find(|(s, _)| s.count != count) {
            return Err(ShardError::File {
                path: dir.to_path_buf(),
                message: format!(
                    "{} beside {}: splits into {} and into {count} shards; one split per \
                     directory",
                    path.file_name().unwrap_or_default().to_string_lossy(),
                    first.file_name(),
                    other.count
                ),
            });
        }
        for index in 0..count {
            if !files.iter().any(|(s, _)| s.index == index) {
                return Err(ShardError::File {
                    path: dir.join(Shard { index, count }.file_name()),
                    message: format!("missing: shard {index} of {count} has not been written"),
                });
            }
        }
        let mut header: Option<(HeaderLine, PathBuf)> = None;
        let mut units: Vec<Option<(String, Value, PathBuf)>> = Vec::new();
        let mut seconds = 0.0;
        for (shard, path) in &files {
            let text = fs::read_to_string(path).map_err(read_err(path))?;
            let bad = |line: usize, message: String| ShardError::Line {
                path: path.clone(),
                line,
                message,
            };
            let mut lines = text.lines().enumerate();
            let this: HeaderLine = match lines.next() {
                None => return Err(bad(1, "empty: not a shard file".to_string())),
                Some((_, l)) => serde_json::from_str(l)
                    .map_err(|e| bad(1, format!("not a shard header: {e}")))?,
            };
            if this.format != FORMAT {
                return Err(bad(1, format!("format '{}', not '{FORMAT}'", this.format)));
            }
            if this.version != VERSION {
                return Err(bad(
                    1,
                    format!(
                        "shard layout version {}; this xval reads version {VERSION}",
                        this.version
                    ),
                ));
            }
            if (this.shard, this.of) != (shard.index, shard.count) {
                return Err(bad(
                    1,
                    format!(
                        "the header says shard {} of {}, the file name {} of {}",
                        this.shard, this.of, shard.index, shard.count
                    ),
                ));
            }
            match &header {
                None => units = vec![None; this.units],
                Some((h, first)) => {
                    if (&h.study, h.units, &h.plan) != (&this.study, this.units, &this.plan) {
                        return Err(bad(
                            1,
                            format!(
                                "a different plan from {} (another command, another build or \
                                 another platform): shards of one split must come from one \
                                 command line",
                                first.display()
                            ),
                        ));
                    }
                }
            }
            seconds += this.timings.total;
            for (n, l) in lines {
                let line: UnitLine = serde_json::from_str(l)
                    .map_err(|e| bad(n + 1, format!("not a unit line: {e}")))?;
                let k = line.unit;
                if k >= this.units || !shard.owns(k) {
                    return Err(bad(
                        n + 1,
                        format!(
                            "unit {k} ({}) does not belong to shard {} of {} (of {} units)",
                            line.id, shard.index, shard.count, this.units
                        ),
                    ));
                }
                if units[k].is_some() {
                    return Err(bad(n + 1, format!("unit {k} ({}) twice", line.id)));
                }
                units[k] = Some((line.id, line.output, path.clone()));
            }
            if header.is_none() {
                header = Some((this, path.clone()));
            }
        }
        // Every file has a header and the first was kept: `files` is not empty.
        let (header, _) = header.expect("a shard file was read");
        let units = units
            .into_iter()
            .enumerate()
            .map(|(k, unit)| {
                unit.ok_or_else(|| ShardError::File {
                    path: dir.join(
                        Shard {
                            index: k % count,
                            count,
                        }
                        .file_name(),
                    ),
                    message: format!(
                        "unit {k} is missing (the shard was cut short?): run that shard again"
                    ),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(Shards {
            dir: dir.to_path_buf(),
            study: header.study,
            plan: header.plan,
            units,
            seconds,
        })
    }

    /// The study the shards hold (`sweep`, `front`).
    pub fn study(&self) -> &str {
        &self.study
    }

    /// Rebuilds the plan from the header and assembles the study from every unit's output.
    pub fn assemble<P: Plan>(self) -> Result<P::Report, ShardError> {
        let file = |message: String| ShardError::File {
            path: self.dir.clone(),
            message,
        };
        if self.study != P::STUDY {
            return Err(file(format!(
                "the shards hold a {} study, not a {}",
                self.study,
                P::STUDY
            )));
        }
        let header: P::Header = serde_json::from_value(self.plan)
            .map_err(|e| file(format!("the shards' plan does not read: {e}")))?;
        let plan = P::from_header(header)?;
        if plan.ids().len() != self.units.len() {
            return Err(file(format!(
                "the plan has {} units, the shards {}",
                plan.ids().len(),
                self.units.len()
            )));
        }
        let mut outputs = Vec::with_capacity(self.units.len());
        for (k, ((id, output, path), expected)) in
            self.units.into_iter().zip(plan.ids()).enumerate()
        {
            let bad = |message: String| ShardError::File {
                path: path.clone(),
                message,
            };
            if &id != expected {
                return Err(bad(format!(
                    "unit {k} is '{id}', the plan's unit {k} is '{expected}'"
                )));
            }
            outputs.push(
                serde_json::from_value(output)
                    .map_err(|e| bad(format!("unit {k} ({id}) does not read: {e}")))?,
            );
        }
        Ok(plan.assemble(outputs, self.seconds)?)
    }
}

/// `shard-I-of-N.jsonl` → shard I of N.
fn parse_file_name(name: &str) -> Option<Shard> {
    let (i, n) = name
        .strip_prefix("shard-")?
        .strip_suffix(".jsonl")?
        .split_once("-of-")?;
    Shard::new(i.parse().ok()?, n.parse().ok()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_own_units_round_robin_and_name_their_files() {
        let s = Shard::new(1, 3).unwrap();
        let owned: Vec<usize> = (0..8).filter(|&k| s.owns(k)).collect();
        assert_eq!(owned, [1, 4, 7]);
        assert_eq!(s.file_name(), "shard-1-of-3.jsonl");
        assert_eq!(parse_file_name("shard-1-of-3.jsonl"), Some(s));
        assert_eq!(parse_file_name("shard-3-of-3.jsonl"), None);
        assert_eq!(parse_file_name("shard-1-of-3.tmp"), None);
        assert!(Shard::new(3, 3).is_none() && Shard::new(0, 0).is_none());
        assert!((0..5).all(|k| Shard::WHOLE.owns(k)));
    }
}
