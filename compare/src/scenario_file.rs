//! Scenario files (TOML): every field of a [`Scenario`], each optional but `system`; what a
//! file leaves out comes from the system's default scenario.
//!
//! ```toml
//! system = "pendulum"
//! flavour = "multibody"              # default: every flavour (report) / the first (run)
//! horizon = 20.0                     # s
//! initial_state = [0.5, 0.0]         # book order: q, qdot
//! input = [{ kind = "sine", amplitude = 0.2, frequency = 0.5 }]   # one per input
//!
//! [params]                           # book symbols in ASCII
//! m = 2.0
//!
//! [engine]
//! dt = 0.004166666666666667
//! substeps = 4
//!
//! [tolerances]
//! accuracy = 0.01                    # each component's error / its scale (the verdict)
//! state = 0.25                       # the regression band, SI (the band verdict)
//! ```
//!
//! Unknown keys, wrong types and bad values are refused with the file, the line and the key.

use std::collections::BTreeMap;
use std::path::Path;

use analytic::Signal;
use serde::Deserialize;
use toml::Spanned;

use crate::error::ScenarioError;
use crate::scenario::Scenario;

/// Why a scenario file was refused: `FILE:LINE: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", line.map_or(String::new(), |l| format!(":{l}")))]
pub struct FileError {
    pub file: String,
    pub line: Option<usize>,
    pub message: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    system: Spanned<String>,
    variant: Option<Spanned<String>>,
    flavour: Option<Spanned<String>>,
    horizon: Option<Spanned<f64>>,
    initial_state: Option<Spanned<Vec<f64>>>,
    input: Option<Spanned<Vec<Signal>>>,
    #[serde(default)]
    params: BTreeMap<Spanned<String>, Spanned<f64>>,
    /// Parameters for the model only.
    #[serde(default)]
    model_params: BTreeMap<Spanned<String>, Spanned<f64>>,
    /// Parameters for the second formulation only.
    #[serde(default)]
    scene_params: BTreeMap<Spanned<String>, Spanned<f64>>,
    engine: Option<Spanned<EngineFile>>,
    tolerances: Option<Spanned<TolerancesFile>>,
    reference: Option<Spanned<ReferenceFile>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EngineFile {
    dt: Option<Spanned<f64>>,
    substeps: Option<Spanned<usize>>,
    stabilization_iterations: Option<Spanned<usize>>,
    pgs_iterations: Option<Spanned<usize>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TolerancesFile {
    accuracy: Option<Spanned<f64>>,
    state: Option<Spanned<f64>>,
    energy: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceFile {
    rtol: Option<Spanned<f64>>,
    atol: Option<Spanned<f64>>,
}

/// 1-based line of byte offset `at` in `text` (counted in bytes: an offset inside a
/// multi-byte character cannot make it panic).
fn line_of(text: &str, at: usize) -> usize {
    let before = &text.as_bytes()[..at.min(text.len())];
    before.iter().filter(|&&b| b == b'\n').count() + 1
}

/// A scenario read from TOML `text` (`name` is used in messages), checked with
/// [`Scenario::resolve`] so that every error points at its line.
pub fn parse(name: &str, text: &str) -> Result<Scenario, FileError> {
    let fail = |line: Option<usize>, message: String| FileError {
        file: name.to_string(),
        line,
        message,
    };
    let file: File = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        // serde's names of Rust types mean nothing to a person writing TOML.
        let mut message = e
            .message()
            .trim()
            .replace("expected usize", "expected a whole number >= 0")
            .replace("expected f64", "expected a number");
        // The line as written: a message such as `duplicate key` does not name the key.
        if let Some(written) = line
            .and_then(|l| text.lines().nth(l - 1))
            .map(str::trim)
            .filter(|w| !w.is_empty())
        {
            message.push_str(&format!(" (in `{written}`)"));
        }
        fail(line, message)
    })?;
    let at = |span: std::ops::Range<usize>| Some(line_of(text, span.start));
    // Where each field was written, for errors found when the scenario is resolved.
    let mut lines: Vec<(String, Option<usize>)> = Vec::new();
    let system_line = at(file.system.span());
    let mut s = Scenario::default_for(file.system.get_ref())
        .map_err(|e| fail(system_line, e.to_string()))?;
    lines.push(("system".into(), system_line));
    if let Some(v) = file.variant {
        lines.push(("variant".into(), at(v.span())));
        s.variant = Some(v.into_inner());
    }
    if let Some(f) = file.flavour {
        lines.push(("flavour".into(), at(f.span())));
        s.flavour = Some(f.into_inner());
    }
    if let Some(h) = file.horizon {
        lines.push(("horizon".into(), at(h.span())));
        s.horizon = h.into_inner();
    }
    if let Some(x) = file.initial_state {
        lines.push(("state".into(), at(x.span())));
        s.initial_state = x.into_inner();
    }
    if let Some(u) = file.input {
        lines.push(("input".into(), at(u.span())));
        s.input = u.into_inner();
    }
    s.params = Vec::new();
    for (k, v) in file.params {
        lines.push((format!("parameter {}", k.get_ref()), at(k.span())));
        s.params.push((k.into_inner(), v.into_inner()));
    }
    s.model_params = Vec::new();
    for (k, v) in file.model_params {
        lines.push(("model_params".into(), at(k.span())));
        s.model_params.push((k.into_inner(), v.into_inner()));
    }
    s.scene_params = Vec::new();
    for (k, v) in file.scene_params {
        lines.push(("scene_params".into(), at(k.span())));
        s.scene_params.push((k.into_inner(), v.into_inner()));
    }
    if let Some(engine) = file.engine {
        let e = engine.into_inner();
        if let Some(v) = e.dt {
            lines.push(("dt".into(), at(v.span())));
            s.engine.dt = v.into_inner();
        }
        if let Some(v) = e.substeps {
            lines.push(("substeps".into(), at(v.span())));
            s.engine.substeps = v.into_inner();
        }
        if let Some(v) = e.stabilization_iterations {
            lines.push(("stabilization_iterations".into(), at(v.span())));
            s.engine.stabilization_iterations = v.into_inner();
        }
        if let Some(v) = e.pgs_iterations {
            lines.push(("pgs_iterations".into(), at(v.span())));
            s.engine.pgs_iterations = v.into_inner();
        }
    }
    if let Some(t) = file.tolerances {
        let t = t.into_inner();
        if let Some(v) = t.accuracy {
            lines.push(("tolerances.accuracy".into(), at(v.span())));
            s.tolerances.accuracy = v.into_inner();
        }
        if let Some(v) = t.state {
            lines.push(("tolerances.state".into(), at(v.span())));
            s.tolerances.state = v.into_inner();
        }
        if let Some(v) = t.energy {
            lines.push(("tolerances.energy".into(), at(v.span())));
            s.tolerances.energy = Some(v.into_inner());
        }
    }
    if let Some(r) = file.reference {
        let r = r.into_inner();
        if let Some(v) = r.rtol {
            lines.push(("reference.rtol".into(), at(v.span())));
            s.reference.rtol = v.into_inner();
        }
        if let Some(v) = r.atol {
            lines.push(("reference.atol".into(), at(v.span())));
            s.reference.atol = v.into_inner();
        }
    }
    if let Err(e) = s.resolve() {
        return Err(fail(locate(&e, &lines), e.to_string()));
    }
    Ok(s)
}

/// The line of the field an error names (the longest matching field name wins, so
/// `parameter m` is found before `m`).
fn locate(error: &ScenarioError, lines: &[(String, Option<usize>)]) -> Option<usize> {
    let message = error.to_string();
    let named = |field: &str| {
        message.starts_with(&format!("{field} "))
            || message.contains(&format!("'{}'", field.trim_start_matches("parameter ")))
                && field.starts_with("parameter ")
    };
    lines
        .iter()
        .filter(|(field, _)| named(field))
        .max_by_key(|(field, _)| field.len())
        .and_then(|(_, line)| *line)
        .or_else(|| {
            // Errors phrased around a vector ("state has 3 entries", "state q = NaN").
            lines
                .iter()
                .find(|(field, _)| message.contains(field.as_str()))
                .and_then(|(_, line)| *line)
        })
}

#[derive(serde::Serialize)]
struct FileOut<'a> {
    system: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    variant: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    flavour: Option<&'a str>,
    horizon: f64,
    initial_state: &'a [f64],
    input: &'a [Signal],
    params: BTreeMap<&'a str, f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    model_params: BTreeMap<&'a str, f64>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    scene_params: BTreeMap<&'a str, f64>,
    engine: &'a rapier_scenes::EngineSettings,
    tolerances: &'a crate::scenario::Tolerances,
    reference: &'a analytic::Tolerance,
}

/// The scenario as a file [`parse`] reads back to the same scenario.
pub fn to_toml(s: &Scenario) -> String {
    let out = FileOut {
        system: &s.system,
        variant: s.variant.as_deref(),
        flavour: s.flavour.as_deref(),
        horizon: s.horizon,
        initial_state: &s.initial_state,
        input: &s.input,
        params: s.params.iter().map(|(k, v)| (k.as_str(), *v)).collect(),
        model_params: s
            .model_params
            .iter()
            .map(|(k, v)| (k.as_str(), *v))
            .collect(),
        scene_params: s
            .scene_params
            .iter()
            .map(|(k, v)| (k.as_str(), *v))
            .collect(),
        engine: &s.engine,
        tolerances: &s.tolerances,
        reference: &s.reference,
    };
    toml::to_string(&out).expect("a scenario is plain data")
}

/// Reads a scenario file.
pub fn load(path: &Path) -> Result<Scenario, FileError> {
    let name = path.display().to_string();
    let text = crate::files::read_capped(path).map_err(|e| FileError {
        file: name.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    parse(&name, &text)
}

/// Every `*.toml` scenario in `dir`, in file-name order.
pub fn load_dir(dir: &Path) -> Result<Vec<Scenario>, FileError> {
    let fail = |message: String| FileError {
        file: dir.display().to_string(),
        line: None,
        message,
    };
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| fail(format!("cannot read directory: {e}")))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(fail("no *.toml scenario in this directory".to_string()));
    }
    paths.iter().map(|p| load(p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
system = "pendulum"
flavour = "multibody"
horizon = 2.0
initial_state = [0.5, 0.0]
input = [{ kind = "sine", amplitude = 0.2, frequency = 0.5 }]

[params]
m = 2.0

[engine]
dt = 0.004

[tolerances]
state = 0.5
"#;

    #[test]
    fn a_file_overrides_the_defaults_it_names_and_keeps_the_rest() {
        let s = parse("good.toml", GOOD).unwrap();
        let default = Scenario::default_for("pendulum").unwrap();
        assert_eq!(s.flavour.as_deref(), Some("multibody"));
        assert_eq!(s.horizon, 2.0);
        assert_eq!(s.params, vec![("m".to_string(), 2.0)]);
        assert_eq!(s.engine.dt, 0.004);
        assert_eq!(s.engine.substeps, default.engine.substeps);
        assert_eq!(s.tolerances.energy, default.tolerances.energy);
        assert!(matches!(s.input[0], Signal::Sine { .. }));
    }

    #[test]
    fn every_default_scenario_round_trips_through_toml() {
        for system in crate::SYSTEMS {
            let mut s = (system.default_scenario)();
            s.params = system
                .model
                .info
                .params
                .iter()
                .map(|p| (p.name.to_string(), p.default))
                .collect();
            s.params.sort_by(|a, b| a.0.cmp(&b.0));
            let text = to_toml(&s);
            assert_eq!(
                parse("x.toml", &text).unwrap(),
                s,
                "{}:\n{text}",
                system.id()
            );
        }
        let s = parse("good.toml", GOOD).unwrap();
        assert_eq!(parse("again.toml", &to_toml(&s)).unwrap(), s);
    }

    fn error(text: &str) -> FileError {
        parse("s.toml", text).unwrap_err()
    }

    #[test]
    fn errors_name_the_key_and_the_line() {
        let e = error("system = \"pendulum\"\nhorizon = 2\nhorizn = 3\n");
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("horizn"), "{e}");

        let e = error("system = \"pendulum\"\n[engine]\ndt = 0.01\nsubsteps = \"four\"\n");
        assert_eq!(e.line, Some(4), "{e}");

        let e = error("system = \"pendulum\"\n[params]\nm = 1\nmass = 2\n");
        assert_eq!(e.line, Some(4), "{e}");
        assert!(e.message.contains("mass"), "{e}");

        let e = error("system = \"pendulum\"\n[params]\nl = -1\n");
        assert_eq!(e.line, Some(3), "{e}");

        let e = error("system = \"pendulm\"\n");
        assert_eq!(e.line, Some(1), "{e}");

        let e = error("system = \"pendulum\"\n\ninitial_state = [1, 2, 3]\n");
        assert_eq!(e.line, Some(3), "{e}");

        let e = error(
            "system = \"pendulum\"\ninput = [{ kind = \"sine\", amplitud = 1, frequency = 1 }]\n",
        );
        assert_eq!(e.line, Some(2), "{e}");
        assert!(e.message.contains("amplitud"), "{e}");

        let e = error("system = \"pendulum\"\n[engine]\ndt = 0\n");
        assert_eq!(e.line, Some(3), "{e}");

        let e = error("system = [\n");
        assert_eq!(e.line, Some(1), "{e}");
        assert!(e.to_string().starts_with("s.toml:1: "), "{e}");
    }
}
