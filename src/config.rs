//! Raw flags → validated library values. Every error names the flag and the value.

use std::path::{Path, PathBuf};

use analytic::{DynModel, Method, ModelInfo, Num, Params, Signal};
use compare::bench::BenchSpec;
use compare::front::Grid;
use compare::local::LocalSpec;
use compare::report::ReportOptions;
use compare::shard::Shard;
use compare::sweep::{SweepSpec, applicable_methods};
use compare::{Resolved, Scenario};
use rapier_scenes::{Flavour, Joints};

use crate::failure::Usage;
use crate::flags::{
    BenchArgs, EvalArgs, GridArgs, LocalArgs, ModelArgs, ReportArgs, RunArgs, ScenarioArgs,
    ShardArgs, SweepArgs,
};

/// Parses `1.0,0.5,-2` for flag `flag`.
pub fn parse_vector(flag: &str, text: &str) -> Result<Vec<f64>, Usage> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            let value = item.parse::<f64>().map_err(|_| {
                Usage(format!(
                    "{flag}: entry {} is '{item}', which is not a number",
                    i + 1
                ))
            })?;
            exact(&format!("{flag}: entry {}", i + 1), item, value)
        })
        .collect()
}

/// `value` parsed from `text`, refused when `text` is a whole number that an f64 cannot hold
/// exactly (`9007199254740993` would become 2⁵³): a model that counts (Fibonacci's rabbits,
/// exercise 1.18) would silently compute with another number.
fn exact(what: &str, text: &str, value: f64) -> Result<f64, Usage> {
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Ok(value);
    }
    // Whole numbers up to 2⁵³ are exact; beyond, the decimal text and the f64 differ.
    let typed = digits.trim_start_matches('0');
    let held = format!("{:.0}", value.abs());
    if typed == held || (typed.is_empty() && value == 0.0) {
        Ok(value)
    } else {
        Err(Usage(format!(
            "{what} is {}, which an f64 cannot hold exactly (it would be {}); whole numbers are \
             exact up to 2^53 = 9007199254740992",
            shorten(text),
            analytic::Num(value)
        )))
    }
}

/// The longest echo of a user's text in a message, in characters: longer ones are cut.
const ECHO: usize = 80;

/// `text` as an error message echoes it: cut after [`ECHO`] characters, saying how long it was.
pub fn shorten(text: &str) -> String {
    let n = text.chars().count();
    if n <= ECHO {
        text.to_string()
    } else {
        let head: String = text.chars().take(ECHO).collect();
        format!("{head}… ({n} characters)")
    }
}

/// An error message with every over-long word of it (an echoed name, value or path, longer
/// than 1.5 × [`ECHO`] characters) cut by [`shorten`]: a 100 000-character name is not echoed
/// whole.
pub fn shorten_words(message: &str) -> String {
    if message.chars().count() <= ECHO * 3 / 2 {
        return message.to_string();
    }
    message
        .split(' ')
        .map(|w| {
            if w.chars().count() > ECHO * 3 / 2 {
                shorten(w)
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The most worker threads `RAYON_NUM_THREADS` may ask for, per available core.
pub const THREADS_PER_CORE: usize = 4;

/// Checks `RAYON_NUM_THREADS` (when set): a whole number from 1 to [`THREADS_PER_CORE`] × the
/// available cores. Rayon itself ignores `abc` and `-1` silently and spawns 100 000 threads
/// when asked.
pub fn check_threads(value: Option<&str>, cores: usize) -> Result<(), Usage> {
    let Some(text) = value else {
        return Ok(());
    };
    let cap = THREADS_PER_CORE * cores.max(1);
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=cap).contains(&n) => Ok(()),
        _ => Err(Usage(format!(
            "RAYON_NUM_THREADS = '{}': must be a whole number from 1 to {cap} \
             ({THREADS_PER_CORE} × the {cores} available cores)",
            shorten(text)
        ))),
    }
}

/// Parses repeated `--param NAME=VALUE`.
pub fn parse_params(items: &[String]) -> Result<Vec<(String, f64)>, Usage> {
    items
        .iter()
        .map(|item| {
            let (name, value) = item.split_once('=').ok_or_else(|| {
                Usage(format!("--param '{}': expected NAME=VALUE", shorten(item)))
            })?;
            let text = value.trim();
            let value = text.parse::<f64>().map_err(|_| {
                Usage(format!(
                    "--param {}: '{}' is not a number",
                    shorten(name),
                    shorten(text)
                ))
            })?;
            let value = exact(&format!("--param {}", shorten(name)), text, value)?;
            Ok((name.trim().to_string(), value))
        })
        .collect()
}

/// A model built from `--param` and `--variant`, with its description and variant number.
pub fn model(args: &ModelArgs) -> Result<(Box<dyn DynModel>, &'static ModelInfo, usize), Usage> {
    let spec = compare::registry::model(&args.system)?;
    let info = spec.info;
    let variant = match &args.variant {
        Some(name) => info.variant(name)?,
        None => 0,
    };
    let params = Params::resolve(info, &parse_params(&args.params)?)?;
    Ok((spec.build(&params, variant)?, info, variant))
}

/// The state and input of `xval eval` (`evaluate` checks them).
pub fn eval_point(args: &EvalArgs, model: &dyn DynModel) -> Result<(Vec<f64>, Vec<f64>), Usage> {
    let x = parse_vector("--state", &args.state)?;
    let u = match &args.input {
        Some(text) => parse_vector("--input", text)?,
        None => vec![0.0; model.info().m()],
    };
    Ok((x, u))
}

/// The scenario file's scenario, or the system's default, with the scenario flags applied
/// (a `--param` replaces the file's value of that parameter).
pub fn base_scenario(args: &ScenarioArgs) -> Result<Scenario, Usage> {
    let mut s = match (&args.scenario_file, &args.system) {
        (Some(path), system) => {
            let s = compare::scenario_file::load(path)?;
            if let Some(id) = system.as_ref().filter(|id| **id != s.system) {
                return Err(Usage(format!(
                    "system '{id}' on the command line, but {} is a scenario of '{}'",
                    path.display(),
                    s.system
                )));
            }
            s
        }
        (None, Some(id)) => Scenario::default_for(id)?,
        (None, None) => return Err(Usage("give a system id or --scenario FILE".to_string())),
    };
    let overrides = parse_params(&args.params)?;
    if let Some((name, _)) = overrides
        .iter()
        .enumerate()
        .find_map(|(k, p)| overrides[..k].iter().find(|q| q.0 == p.0))
    {
        return Err(Usage(format!("parameter '{name}' given twice")));
    }
    for (name, value) in overrides {
        s.params.retain(|(n, _)| *n != name);
        s.params.push((name, value));
    }
    for (flag, items, side) in [
        ("--model-param", &args.model_params, &mut s.model_params),
        ("--scene-param", &args.scene_params, &mut s.scene_params),
    ] {
        let given = parse_params(items).map_err(|e| Usage(e.0.replacen("--param", flag, 1)))?;
        if let Some((name, _)) = given
            .iter()
            .enumerate()
            .find_map(|(k, p)| given[..k].iter().find(|q| q.0 == p.0))
        {
            return Err(Usage(format!("{flag}: parameter '{name}' given twice")));
        }
        for (name, value) in given {
            side.retain(|(n, _)| *n != name);
            side.push((name, value));
        }
    }
    if let Some(v) = &args.variant {
        s.variant = Some(v.clone());
    }
    if let Some(text) = &args.state {
        s.initial_state = parse_vector("--state", text)?;
    }
    if !args.input_signal.is_empty() {
        s.input = args
            .input_signal
            .iter()
            .flat_map(|spec| spec.split(';'))
            .map(|spec| Signal::parse(spec.trim()))
            .collect::<Result<_, _>>()?;
    }
    if let Some(t) = args.t_end {
        s.horizon = t;
    }
    Ok(s)
}

/// The scenario of `xval run`: the system's default with the flags applied.
pub fn scenario(args: &RunArgs) -> Result<Scenario, Usage> {
    let mut s = base_scenario(&args.scenario)?;
    if let Some(dt) = args.dt {
        s.engine.dt = dt;
    }
    if let Some(n) = args.substeps {
        s.engine.substeps = n;
    }
    if let Some(n) = args.stabilization_iterations {
        s.engine.stabilization_iterations = n;
    }
    if let Some(n) = args.pgs_iterations {
        s.engine.pgs_iterations = n;
    }
    if let Some(j) = &args.joints {
        let joints = Joints::parse(j)
            .ok_or_else(|| Usage(format!("--joints '{j}': expected impulse or multibody")))?;
        s.set_joints(joints)?;
    }
    if let Some(f) = &args.flavour {
        if let (Some(j), Some(chosen)) = (&args.joints, &s.flavour)
            && chosen != f
        {
            return Err(Usage(format!(
                "--joints {j} and --flavour {}: they conflict (--joints {j} is flavour \
                 {chosen}); give one",
                shorten(f)
            )));
        }
        s.flavour = Some(f.clone());
    }
    if let Some(tol) = args.tol {
        s.tolerances.accuracy = tol;
    }
    if let Some(tol) = args.state_tol {
        s.tolerances.state = tol;
    }
    Ok(s)
}

/// The scenario of `xval run` and its resolution, with the flags' combinations checked: a
/// horizon that is a whole number of steps, outputs that are not inputs, and nothing asked of a
/// run that `--save-scenario` does not run.
pub fn run_scenario(args: &RunArgs) -> Result<(Scenario, Resolved), Usage> {
    let scenario = scenario(args)?;
    let resolved = scenario.resolve()?;
    // A horizon that is not a whole number of steps would silently become another one.
    if (resolved.horizon - scenario.horizon).abs() > 1e-9 * scenario.horizon {
        let steps = |n: u64| {
            if n == 1 {
                "1 step".to_string()
            } else {
                format!("{n} steps")
            }
        };
        return Err(Usage(format!(
            "--t-end {} is not a whole number of steps of --dt {} s ({:.3} steps): give a \
             multiple of dt, e.g. {} s ({})",
            Num(scenario.horizon),
            Num(resolved.engine.dt),
            scenario.horizon / resolved.engine.dt,
            Num(resolved.horizon),
            steps(resolved.ticks)
        )));
    }
    let mut inputs = Vec::new();
    if let Some(path) = &args.scenario.scenario_file {
        inputs.push(("--scenario", path.as_path()));
    }
    let mut outputs = Vec::new();
    if let Some(path) = &args.save_scenario {
        outputs.push(("--save-scenario", path.as_path()));
    }
    if let Some(path) = &args.csv {
        outputs.push(("--csv", path.as_path()));
    }
    compare::files::distinct(&inputs, &outputs).map_err(Usage)?;
    if let Some(path) = &args.save_scenario {
        // Saving a scenario runs nothing: the outputs of a run cannot come with it.
        let run_output = [
            (args.csv.is_some(), "--csv"),
            (args.output.json, "--json"),
            (args.check, "--check"),
        ];
        if let Some((_, flag)) = run_output.iter().find(|(given, _)| *given) {
            return Err(Usage(format!(
                "--save-scenario {} with {flag}: saving a scenario runs nothing, so {flag} \
                 would be skipped; save first, then `xval run --scenario {} {flag} …`",
                path.display(),
                path.display()
            )));
        }
    }
    Ok((scenario, resolved))
}

/// The scenario of `xval sweep`: `--stabilization-iterations` is a setting of every run.
pub fn sweep_scenario(args: &SweepArgs) -> Result<Scenario, Usage> {
    let mut s = base_scenario(&args.scenario)?;
    if let Some(n) = args.stabilization_iterations {
        s.engine.stabilization_iterations = n;
    }
    Ok(s)
}

/// The scenario of `xval front` and `xval tune`: `--tol` is the state tolerance a setting must
/// meet.
pub fn tolerated_scenario(args: &ScenarioArgs, tol: Option<f64>) -> Result<Scenario, Usage> {
    let mut s = base_scenario(args)?;
    if let Some(tol) = tol {
        s.tolerances.state = tolerance("--tol", tol)?;
    }
    Ok(s)
}

/// The scenarios of `xval report` (every system's default, or the files of `--scenarios`),
/// with `--tol` as every run's accuracy tolerance, and the report's options.
pub fn report_plan(args: &ReportArgs) -> Result<(Vec<Scenario>, ReportOptions), Usage> {
    let scenarios = match &args.scenarios {
        Some(dir) => Some(compare::scenario_file::load_dir(dir)?),
        None => None,
    };
    let mut plan = compare::report::plan(scenarios)?;
    if let Some(tol) = args.tol {
        let tol = tolerance("--tol", tol)?;
        for s in &mut plan {
            s.tolerances.accuracy = tol;
        }
    }
    let options = ReportOptions {
        quick: args.quick,
        csv: args.csv,
    };
    Ok((plan, options))
}

/// The runs of `xval bench` (every system's default, or the systems named) and its repetitions.
pub fn bench_plan(args: &BenchArgs) -> Result<(Vec<Scenario>, BenchSpec), Usage> {
    let scenarios = if args.systems.is_empty() {
        None
    } else {
        let given: Result<Vec<_>, _> = args
            .systems
            .iter()
            .map(|id| Scenario::default_for(id))
            .collect();
        Some(given?)
    };
    let spec = BenchSpec {
        repeat: args.repeat as usize,
    };
    Ok((compare::report::plan(scenarios)?, spec))
}

/// Parses a list of steps `0.01,1/120,5e-3` for flag `flag`: each a positive, finite number.
pub fn parse_steps(flag: &str, text: &str) -> Result<Vec<f64>, Usage> {
    let steps = text
        .split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            let bad = || {
                Usage(format!(
                    "{flag}: entry {} is '{item}', which is not a number or a fraction A/B",
                    i + 1
                ))
            };
            let value = crate::flags::seconds(item).map_err(|_| bad())?;
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                // A fraction is shown with its value (1/0 = inf); a plain number as typed.
                let shown = if item.contains('/') {
                    format!("{item} = {}", analytic::Num(value))
                } else {
                    item.to_string()
                };
                Err(Usage(format!(
                    "{flag}: entry {} is {shown}: must be a finite number > 0 (s)",
                    i + 1
                )))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    non_empty(flag, steps)
}

/// Parses a list of counts `1,2,4` for flag `flag`, each at least `min`.
pub fn parse_counts(flag: &str, text: &str, min: usize) -> Result<Vec<usize>, Usage> {
    let counts = text
        .split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            match item.parse::<usize>() {
                Ok(n) if n >= min => Ok(n),
                _ => Err(Usage(format!(
                    "{flag}: entry {} is '{item}': must be a whole number >= {min}",
                    i + 1
                ))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    non_empty(flag, counts)
}

fn non_empty<T>(flag: &str, v: Vec<T>) -> Result<Vec<T>, Usage> {
    if v.is_empty() {
        Err(Usage(format!("{flag}: give at least one value")))
    } else {
        Ok(v)
    }
}

/// The flavours named in `--flavour a,b` (default: all of the system's).
fn flavours(scenario: &Resolved, list: Option<&str>) -> Result<Vec<&'static Flavour>, Usage> {
    match list {
        None => Ok(scenario.system.flavours.iter().collect()),
        Some(text) => text
            .split(',')
            .map(|name| Ok(scenario.system.flavour(name.trim())?))
            .collect(),
    }
}

/// The convergence study of `xval sweep`.
pub fn sweep_spec(args: &SweepArgs, scenario: &Resolved) -> Result<SweepSpec, Usage> {
    let mut spec = SweepSpec::modest(scenario);
    if let Some(text) = &args.dt {
        spec.dts = parse_steps("--dt", text)?;
    }
    if let Some(text) = &args.substeps {
        spec.substeps = parse_counts("--substeps", text, 1)?;
    }
    spec.flavours = flavours(scenario, args.flavour.as_deref())?;
    if let Some(text) = &args.method {
        let applicable = applicable_methods(scenario);
        spec.methods = text
            .split(',')
            .map(|name| {
                let name = name.trim();
                Method::parse(name)
                    .filter(|m| applicable.contains(m))
                    .ok_or_else(|| {
                        Usage(format!(
                            "--method '{name}': expected one of {}",
                            applicable
                                .iter()
                                .map(|m| m.name())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    })
            })
            .collect::<Result<_, _>>()?;
    }
    Ok(spec)
}

/// The one-step study of `xval local`.
pub fn local_spec(args: &LocalArgs, scenario: &Resolved) -> Result<LocalSpec, Usage> {
    let mut spec = LocalSpec::modest(scenario);
    if let Some(text) = &args.dt {
        spec.dts = parse_steps("--dt", text)?;
    }
    if let Some(n) = args.substeps {
        if n == 0 {
            return Err(Usage("--substeps = 0: must be >= 1".to_string()));
        }
        spec.substeps = n;
    }
    if args.samples == 0 {
        return Err(Usage("--samples = 0: must be >= 1".to_string()));
    }
    spec.samples = args.samples;
    spec.seed = args.seed;
    spec.flavours = flavours(scenario, args.flavour.as_deref())?;
    spec.warm = args.warm;
    Ok(spec)
}

/// The settings of `xval front` and `xval tune`.
pub fn grid(args: &GridArgs, scenario: &Resolved) -> Result<Grid, Usage> {
    let mut grid = Grid::default_for(scenario);
    if let Some(text) = &args.dt {
        grid.dts = parse_steps("--dt", text)?;
    }
    if let Some(text) = &args.substeps {
        grid.substeps = parse_counts("--substeps", text, 1)?;
    }
    if let Some(text) = &args.stabilization_iterations {
        grid.stabilization_iterations = parse_counts("--stabilization-iterations", text, 0)?;
    }
    if let Some(text) = &args.pgs_iterations {
        grid.pgs_iterations = parse_counts("--pgs-iterations", text, 1)?;
    }
    grid.flavours = flavours(scenario, args.flavour.as_deref())?;
    for &dt in &grid.dts {
        if dt > scenario.horizon {
            return Err(Usage(format!(
                "--dt: {dt} s exceeds the horizon ({} s)",
                scenario.horizon
            )));
        }
    }
    Ok(grid)
}

/// `--shard I/N`: shard I (counted from 0) of N.
pub fn shard(args: &ShardArgs) -> Result<Option<Shard>, Usage> {
    let Some(text) = &args.shard else {
        return Ok(None);
    };
    let parsed = text.split_once('/').and_then(|(i, n)| {
        Some((
            i.trim().parse::<usize>().ok()?,
            n.trim().parse::<usize>().ok()?,
        ))
    });
    let Some((index, count)) = parsed else {
        return Err(Usage(format!(
            "--shard '{text}': expected I/N, two whole numbers (shard I of N, I = 0 … N−1)"
        )));
    };
    if count == 0 {
        return Err(Usage(format!(
            "--shard {text}: the number of shards N must be at least 1"
        )));
    }
    Shard::new(index, count).map(Some).ok_or_else(|| {
        Usage(format!(
            "--shard {text}: the shard index {index} must be below the number of shards {count} \
             (shards are 0 … N−1)"
        ))
    })
}

/// A tolerance flag's value: finite and > 0.
pub fn tolerance(flag: &str, value: f64) -> Result<f64, Usage> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Usage(format!(
            "{flag} = {value}: must be a finite number > 0"
        )))
    }
}

/// The baselines' directory: `--baselines DIR` as given, else `tests/baselines` of the nearest
/// workspace holding the current directory (a directory with `Cargo.toml` and
/// `tests/baselines`), else of the workspace this binary was built from. The error says where
/// it looked.
pub fn baselines_dir(given: Option<&Path>) -> Result<PathBuf, Usage> {
    if let Some(dir) = given {
        return Ok(dir.to_path_buf());
    }
    let mut looked = Vec::new();
    let cwd = std::env::current_dir().unwrap_or_else(|_| ".".into());
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR"));
    for root in cwd.ancestors().chain([built_from]) {
        let dir = root.join(compare::baseline::DEFAULT_DIR);
        if root.join("Cargo.toml").is_file() && dir.is_dir() {
            return Ok(dir);
        }
        if root == cwd || root == built_from {
            looked.push(dir.display().to_string());
        }
    }
    Err(Usage(format!(
        "--baselines: no {} found in a workspace above {} nor in {}; give --baselines DIR \
         (looked in {})",
        compare::baseline::DEFAULT_DIR,
        cwd.display(),
        built_from.display(),
        looked.join(", ")
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_name_the_bad_entry() {
        assert_eq!(parse_vector("--state", "1, -2.5").unwrap(), vec![1.0, -2.5]);
        let e = parse_vector("--state", "1,x").unwrap_err().0;
        assert!(
            e.contains("--state") && e.contains("'x'") && e.contains("entry 2"),
            "{e}"
        );
    }

    #[test]
    fn step_lists_take_fractions_and_name_the_bad_entry() {
        assert_eq!(
            parse_steps("--dt", "1/60, 0.5").unwrap(),
            vec![1.0 / 60.0, 0.5]
        );
        let e = parse_steps("--dt", "0.1,x").unwrap_err().0;
        assert!(
            e.contains("--dt") && e.contains("entry 2") && e.contains("'x'"),
            "{e}"
        );
        let e = parse_steps("--dt", "0.1,-1").unwrap_err().0;
        assert!(e.contains("entry 2") && e.contains("> 0"), "{e}");
        let e = parse_counts("--substeps", "1,0", 1).unwrap_err().0;
        assert!(e.contains("--substeps") && e.contains("'0'"), "{e}");
    }

    #[test]
    fn shards_are_i_of_n_with_i_below_n() {
        let shard = |text: &str| {
            shard(&ShardArgs {
                shard: Some(text.to_string()),
                out: ".".into(),
            })
        };
        assert_eq!(shard("2/4").unwrap(), Shard::new(2, 4));
        for bad in ["4/4", "1/0", "x", "1/", "-1/4", "1.5/4"] {
            let e = shard(bad).unwrap_err().0;
            assert!(e.contains("--shard") && e.contains(bad), "{e}");
        }
    }

    #[test]
    fn params_need_a_name_and_a_number() {
        assert_eq!(
            parse_params(&["m=2".into()]).unwrap(),
            vec![("m".to_string(), 2.0)]
        );
        assert!(
            parse_params(&["m".into()])
                .unwrap_err()
                .0
                .contains("NAME=VALUE")
        );
        assert!(
            parse_params(&["m=heavy".into()])
                .unwrap_err()
                .0
                .contains("'heavy'")
        );
    }
}
