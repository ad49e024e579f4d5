//! `xval`: the command line of the cross-validation harness.
//!
//! Exit codes: 0 success; 1 a `--check`ed verdict was not `pass`; 2 bad usage or bad input
//! (the message on stderr names the flag or field and the value).

mod config;
mod flags;
mod interrupt;
mod progress;

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use analytic::{Kind, ModelInfo, Num};
use compare::front::{FrontPlan, FrontReport};
use compare::report::{self, ReportOptions};
use compare::shard::{Plan, Shard, Shards};
use compare::sweep::{SweepPlan, SweepReport};
use compare::text::{input_words, sci, table};
use compare::{RunOptions, RunReport, SYSTEMS, Verdict};
use serde_json::{Value, json};

use crate::config::Usage;
use crate::flags::{
    BaselineArgs, BenchArgs, Command, EvalArgs, FrontArgs, LocalArgs, MergeArgs, OutputArgs,
    ReportArgs, RunArgs, SweepArgs, TuneArgs,
};

fn main() -> ExitCode {
    let cli = flags::parse();
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let threads = std::env::var("RAYON_NUM_THREADS").ok();
    let outcome =
        config::check_threads(threads.as_deref(), cores).and_then(|()| match cli.command {
            Command::List { json } => list(json),
            Command::Eval(args) => eval(&args),
            Command::Run(args) => run(&args),
            Command::Report(args) => report(&args),
            Command::Sweep(args) => sweep(&args),
            Command::Local(args) => local(&args),
            Command::Front(args) => front(&args),
            Command::Tune(args) => tune(&args),
            Command::Baseline(args) => baseline(&args),
            Command::Bench(args) => bench(&args),
            Command::Merge(args) => merge(&args),
        });
    match outcome {
        Ok(code) => code,
        Err(Usage(message)) => {
            eprintln!("error: {}", config::shorten_words(&message));
            ExitCode::from(2)
        }
    }
}

/// Writes `text` to stdout; a reader that went away (`xval … | head`) ends xval quietly, as
/// a Unix tool does, instead of a panic.
fn say(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: writing stdout: {e}");
        std::process::exit(2);
    }
}

/// Prints a JSON value on one line of stdout.
fn print_json(value: &impl serde::Serialize) {
    let mut line = serde_json::to_string(value).expect("xval's outputs serialise");
    line.push('\n');
    say(&line);
}

/// Prints `value` as one JSON line (without `timings` under `--no-timings`), or the human text.
fn emit(value: &impl serde::Serialize, output: &OutputArgs, human: impl FnOnce() -> String) {
    if output.json {
        let mut value = serde_json::to_value(value).expect("xval's outputs serialise");
        if output.no_timings {
            report::strip_timings(&mut value);
        }
        print_json(&value);
    } else {
        say(&human());
    }
}

fn names(vars: &[analytic::Var]) -> Vec<&'static str> {
    vars.iter().map(|v| v.name).collect()
}

fn list(as_json: bool) -> Result<ExitCode, Usage> {
    if as_json {
        let systems: Vec<Value> = SYSTEMS
            .iter()
            .map(|s| {
                let info = s.model.info;
                let scenario = (s.default_scenario)();
                let params: serde_json::Map<String, Value> = info
                    .params
                    .iter()
                    .map(|p| (p.name.to_string(), json!(p.default)))
                    .collect();
                json!({
                    "id": info.id,
                    "exercise": info.exercise,
                    "title": info.title,
                    "kind": info.kind,
                    "states": names(info.states),
                    "inputs": names(info.inputs),
                    "outputs": names(info.outputs),
                    "params": params,
                    "param_order": info.params.iter().map(|p| p.name).collect::<Vec<_>>(),
                    "parameters": info.params.iter().map(|p| json!({
                        "name": p.name, "symbol": p.symbol, "unit": p.unit,
                        "default": p.default, "doc": p.doc,
                        "range": [p.range().0, p.range().1],
                    })).collect::<Vec<_>>(),
                    "default_state": scenario.initial_state,
                    "variants": info.variants.iter().map(|v| v.name).collect::<Vec<_>>(),
                    "flavours": s.flavours.iter().map(|f| f.name).collect::<Vec<_>>(),
                    "energy": info.energy,
                    "path": s.model.path.map(|p| [info.states[p.x].name, info.states[p.y].name]),
                })
            })
            .collect();
        print_json(&json!({ "systems": systems }));
        return Ok(ExitCode::SUCCESS);
    }
    let rows: Vec<Vec<String>> = SYSTEMS
        .iter()
        .map(|s| {
            let info = s.model.info;
            vec![
                info.id.to_string(),
                info.exercise.to_string(),
                format!("({})", names(info.states).join(", ")),
                format!("({})", names(info.inputs).join(", ")),
                info.params
                    .iter()
                    .map(|p| format!("{}={}", p.name, p.default))
                    .collect::<Vec<_>>()
                    .join(" "),
                s.flavour_names(),
            ]
        })
        .collect();
    say(&table(
        &["id", "ex.", "state", "input", "parameters", "flavours"],
        &rows,
    ));
    say(&format!(
        "\nparameters: each within 10^±{} × its default in magnitude (×1 for a default of 0; 0 \
         where the domain admits it); `xval list --json` gives each one's range\n",
        analytic::PARAM_SPAN.log10()
    ));
    Ok(ExitCode::SUCCESS)
}

fn eval(args: &EvalArgs) -> Result<ExitCode, Usage> {
    let (model, info) = config::model(&args.model)?;
    let (x, u) = config::eval_point(args, model.as_ref())?;
    let analytic::Evaluation { f, y, energy } = analytic::evaluate(model.as_ref(), args.t, &x, &u)?;
    if args.json {
        print_json(&json!({
            "system": info.id,
            "kind": info.kind,
            "variant": info.variants[variant_index(args, info)?].name,
            "states": names(info.states),
            "f": f,
            "y": if info.outputs.is_empty() { Value::Null } else { json!(y) },
            "energy": energy,
        }));
        return Ok(ExitCode::SUCCESS);
    }
    let lhs = |name: &str| match info.kind {
        Kind::Continuous => format!("d{name}/dt"),
        Kind::Discrete => format!("{name}(k+1)"),
    };
    let mut rows: Vec<Vec<String>> = info
        .states
        .iter()
        .zip(&f)
        .map(|(v, value)| {
            let unit = match info.kind {
                Kind::Continuous => per_second(v.unit),
                Kind::Discrete => v.unit.to_string(),
            };
            vec![lhs(v.name), format!("{value:.17e}"), unit]
        })
        .collect();
    for (v, value) in info.outputs.iter().zip(&y) {
        rows.push(vec![
            v.name.to_string(),
            format!("{value:.17e}"),
            v.unit.to_string(),
        ]);
    }
    if let (Some(name), Some(e)) = (info.energy, energy) {
        rows.push(vec![name.to_string(), format!("{e:.17e}"), String::new()]);
    }
    say(&table(&["quantity", "value", "unit"], &rows));
    Ok(ExitCode::SUCCESS)
}

/// The unit of a time derivative, in the spelling of the models' units (`m` → `m/s`, `m/s` →
/// `m/s^2`, `1` → `1/s`).
fn per_second(unit: &str) -> String {
    if unit == "1" {
        return "1/s".to_string();
    }
    match unit.strip_suffix("/s") {
        Some(base) => format!("{base}/s^2"),
        None => match unit.strip_suffix("/s^2") {
            Some(base) => format!("{base}/s^3"),
            None => format!("{unit}/s"),
        },
    }
}

fn variant_index(args: &EvalArgs, info: &ModelInfo) -> Result<usize, Usage> {
    Ok(match &args.model.variant {
        Some(name) => info.variant(name)?,
        None => 0,
    })
}

fn run(args: &RunArgs) -> Result<ExitCode, Usage> {
    let scenario = config::scenario(args)?;
    let resolved = scenario.resolve()?;
    // A horizon that is not a whole number of steps would silently become another one.
    if (resolved.horizon - scenario.horizon).abs() > 1e-9 * scenario.horizon {
        return Err(Usage(format!(
            "--t-end {} is not a whole number of steps of --dt {} s ({:.3} steps): give a \
             multiple of dt, e.g. {} s ({})",
            analytic::Num(scenario.horizon),
            analytic::Num(resolved.engine.dt),
            scenario.horizon / resolved.engine.dt,
            analytic::Num(resolved.horizon),
            count(resolved.ticks, "step")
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
        compare::files::write_atomically(path, &compare::scenario_file::to_toml(&scenario))
            .map_err(|e| Usage(format!("--save-scenario: {e}")))?;
        say(&format!("wrote {}\n", path.display()));
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(path) = &args.csv {
        compare::files::check_output(path).map_err(|e| Usage(format!("--csv: {e}")))?;
    }
    let options = RunOptions {
        // Every tick when the trajectories are asked for as CSV.
        samples: if args.csv.is_some() {
            resolved.ticks as usize + 1
        } else {
            0
        },
    };
    let mut result = compare::run(&resolved, options)?;
    if !args.no_agreement {
        compare::run::add_agreement(&resolved, &mut result);
    }
    if let (Some(path), Some(tr)) = (&args.csv, result.trajectory.take()) {
        let csv = report::trajectory_csv(&result.scenario.states, &tr);
        compare::files::write_atomically(path, &csv).map_err(|e| Usage(format!("--csv: {e}")))?;
    }
    emit(&result, &args.output, || human_run(&result));
    let passed = result.verdict == Verdict::Pass;
    Ok(if args.check && !passed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// `n` and the noun, plural unless `n` is 1 (`1 step`, `2 steps`).
fn count(n: u64, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn human_run(r: &RunReport) -> String {
    let s = &r.scenario;
    let mut out = format!(
        "{} (exercise {}), flavour {} — {}\n\
         dt = {} s, {} substeps, {} stabilisation iterations, horizon {} s ({})\n\
         initial state ({}) = {:?}; input {}\n{}\n",
        r.system,
        r.exercise,
        s.flavour,
        s.flavour_doc,
        Num(s.dt),
        s.substeps,
        s.stabilization_iterations,
        Num(s.horizon),
        count(s.ticks, "step"),
        s.states.join(", "),
        s.initial_state,
        input_words(&s.input),
        one_sided_words(s),
    );
    let m = &r.metrics;
    let mut rows: Vec<Vec<String>> = m
        .engine
        .error
        .components
        .iter()
        .zip(&m.same_class.error.components)
        .map(|(e, c)| {
            vec![
                format!("{} [{}]", e.name, e.unit),
                sci(Some(e.max)),
                sci(Some(e.rms)),
                sci(Some(e.last)),
                sci(Some(c.max)),
            ]
        })
        .collect();
    rows.push(vec![
        "overall".to_string(),
        sci(Some(m.engine.error.max)),
        sci(Some(m.engine.error.rms)),
        sci(Some(m.engine.error.last)),
        sci(Some(m.same_class.error.max)),
    ]);
    out.push_str(&table(
        &[
            "error vs reference",
            "engine max",
            "engine rms",
            "engine final",
            "sie max",
        ],
        &rows,
    ));
    if let Some(d) = &r.divergence {
        // The metrics cover the ticks before the divergence only.
        let first_tick = d.t <= s.dt * (1.0 + 1e-9);
        out.push_str(&format!(
            "(over the ticks before the {} diverged at {}{})\n",
            d.side,
            d.when(),
            if first_tick {
                ": only the initial state was compared, these errors say nothing"
            } else {
                ""
            }
        ));
    }
    let drift = |d: Option<compare::metrics::Drift>| {
        d.map_or("— (no energy, or the input does work)".to_string(), |d| {
            format!("max {:.3e}, final {:+.3e}", d.max, d.signed_final)
        })
    };
    out.push_str(&format!(
        "\nenergy drift / scale: engine {}; sie {}; reference {}\n",
        drift(m.engine.energy_drift),
        drift(m.same_class.energy_drift),
        drift(m.reference_energy_drift)
    ));
    if let Some(res) = m.engine.constraint_residual_max {
        out.push_str(&format!(
            "constraint residual ({}): max {:.3e}\n",
            m.engine.residual_unit, res
        ));
    }
    out.push_str(&format!(
        "engine vs sie: max {:.3e}\n",
        m.engine_vs_same_class
    ));
    out.push_str(&format!("{}\n", compare::sweep::trust_line(&m.trust)));
    if m.trust.engine_growth.kind != compare::trust::Growth::NoAmplification {
        let g = &m.trust.engine_growth;
        out.push_str(&format!(
            "divergence: {} (slope {} against perturbation growth, seed {}; engine error ×{} the \
             same-class integrator's over the growth phase, ×{} at its worst in the judged window)\n",
            g.kind.words(),
            g.slope.map_or("—".to_string(), |b| format!("{b:.2}")),
            sci(g.seed),
            sci(g.over_same_class),
            sci((m.trust.judged_same_class_max > 0.0)
                .then(|| m.trust.judged_error_max / m.trust.judged_same_class_max)),
        ));
    }
    if let (Some(t), Some(h), true) = (m.trust.exceeded_at, m.trust.horizon, m.trust.limits_run)
        && t > h
    {
        out.push_str(&format!(
            "the error exceeded the tolerance at t = {t:.3} s, beyond the trust horizon: not judged\n"
        ));
    }
    for flag in &r.audit {
        out.push_str(&format!(
            "audit {}: {}; fix: {}\n",
            flag.code, flag.saw, flag.fix
        ));
    }
    let t = &r.timings;
    out.push_str(&format!(
        "timings: engine {:.4} s ({:.2} µs/step), reference {:.4} s, analytic {:.4} s{}, total {:.4} s\n",
        t.engine,
        t.engine_us_per_step,
        t.reference,
        t.analytic,
        t.agreement
            .map_or(String::new(), |a| format!(", agreement {a:.4} s")),
        t.total
    ));
    if let Some(a) = &r.agreement {
        out.push_str(&a.lines());
    }
    out.push_str(&accuracy_table(&r.accuracy));
    let band = match (r.band_verdict, r.band_failures.is_empty()) {
        (Verdict::Fail, false) => format!("fail: {}", r.band_failures.join("; ")),
        (v, _) => v.word().to_string(),
    };
    out.push_str(&format!(
        "band verdict (regression band, tolerances.state = {} SI): {band}\n",
        Num(s.tolerance_state)
    ));
    let a = &r.accuracy;
    let verdict = match (a.verdict, &a.reason) {
        (Verdict::Diverged, Some(reason)) => format!("diverged: {reason}"),
        (Verdict::Fail, _) => format!("fail: {}", a.failures.join("; ")),
        (v, _) => v.word().to_string(),
    };
    out.push_str(&format!("verdict (accuracy): {verdict}\n"));
    out
}

/// The accuracy verdict's table: per component, the error over the judged window beside its
/// scale and tolerance, each with its unit.
fn accuracy_table(a: &compare::accuracy::Accuracy) -> String {
    let rows: Vec<Vec<String>> = a
        .components
        .iter()
        .map(|c| {
            vec![
                c.name.clone(),
                format!("{:.3e} {}", c.error, c.unit),
                format!("{:.3e} {} ({})", c.scale, c.unit, c.scale_from.words()),
                format!("{:.3e} {}", c.tolerance, c.unit),
                format!("{:.2e}", c.relative),
                if c.error <= c.tolerance { "ok" } else { "FAIL" }.to_string(),
            ]
        })
        .collect();
    format!(
        "\naccuracy over {}, tolerance {} × each component's scale:\n{}",
        a.window.words(),
        Num(a.relative_tolerance),
        table(
            &[
                "component",
                "error",
                "scale",
                "tolerance",
                "error/scale",
                ""
            ],
            &rows
        )
    )
}

fn report(args: &ReportArgs) -> Result<ExitCode, Usage> {
    let options = ReportOptions {
        quick: args.quick,
        csv: args.csv,
    };
    let scenarios = match &args.scenarios {
        Some(dir) => Some(compare::scenario_file::load_dir(dir)?),
        None => None,
    };
    let mut plan = report::plan(scenarios)?;
    if let Some(tol) = args.tol {
        let tol = config::tolerance("--tol", tol)?;
        for s in &mut plan {
            s.tolerances.accuracy = tol;
        }
    }
    let out_error = |e: compare::files::WriteError| Usage(format!("--out: {e}"));
    compare::files::prepare_dir(&args.out).map_err(out_error)?;
    let bar = Arc::new(progress::Bar::new("report", args.quiet));
    let watch = interrupt::Watch::install(Arc::clone(&bar), args.out.clone())?;
    let built = report::build(&plan, options, bar.as_ref())?;
    bar.finish();
    let written = watch
        .writing(|| report::write(&built, &args.out, options.csv, !args.no_timings))
        .map_err(out_error)?;
    if args.json {
        print_json(&report::json(&built));
    } else {
        say(&report::human_table(&built));
        for path in written {
            say(&format!("wrote {}\n", path.display()));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn sweep(args: &SweepArgs) -> Result<ExitCode, Usage> {
    let mut base = config::base_scenario(&args.scenario)?;
    if let Some(n) = args.stabilization_iterations {
        base.engine.stabilization_iterations = n;
    }
    let shard = config::shard(&args.shard)?;
    let spec = config::sweep_spec(args, &base.resolve()?)?;
    let plan = SweepPlan::new(&base, &spec)?;
    study(
        &plan,
        shard,
        &args.shard.out,
        &args.output,
        SweepReport::table,
    )
}

/// Runs a study whole (and prints it), or one shard of it (and writes the shard file), with a
/// progress bar over its units.
fn study<P: Plan>(
    plan: &P,
    shard: Option<Shard>,
    dir: &Path,
    output: &OutputArgs,
    table: impl FnOnce(&P::Report) -> String,
) -> Result<ExitCode, Usage>
where
    P::Report: serde::Serialize,
{
    let bar = progress::Bar::new(P::STUDY, output.quiet);
    let Some(s) = shard else {
        let result = compare::shard::run_whole(plan, &bar);
        bar.finish();
        let result = result?;
        emit(&result, output, || table(&result));
        return Ok(ExitCode::SUCCESS);
    };
    let written = compare::shard::write_shard(plan, s, dir, &bar);
    bar.finish();
    let (path, units) = written?;
    if output.json {
        print_json(&json!({
            "shard": s.index(), "of": s.count(), "units": units,
            "total_units": plan.ids().len(), "file": path,
        }));
    } else {
        say(&format!(
            "wrote {} ({units} of {} units)\n",
            path.display(),
            plan.ids().len()
        ));
    }
    Ok(ExitCode::SUCCESS)
}

/// Assembles the shards of a sharded sweep or front and prints it as the unsharded command
/// would.
fn merge(args: &MergeArgs) -> Result<ExitCode, Usage> {
    let shards = Shards::read(&args.dir)?;
    match shards.study() {
        SweepPlan::STUDY => {
            let r = shards.assemble::<SweepPlan>()?;
            emit(&r, &args.output, || r.table());
        }
        FrontPlan::STUDY => {
            let r = shards.assemble::<FrontPlan>()?;
            emit(&r, &args.output, || r.table());
        }
        other => {
            return Err(Usage(format!(
                "{}: the shards hold a '{other}' study; xval merges sweep and front",
                args.dir.display()
            )));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn local(args: &LocalArgs) -> Result<ExitCode, Usage> {
    let resolved = config::base_scenario(&args.scenario)?.resolve()?;
    let spec = config::local_spec(args, &resolved)?;
    let result = compare::local::local(&resolved, &spec)?;
    emit(&result, &args.output, || result.table());
    Ok(ExitCode::SUCCESS)
}

fn front(args: &FrontArgs) -> Result<ExitCode, Usage> {
    let mut base = config::base_scenario(&args.scenario)?;
    if let Some(tol) = args.tol {
        base.tolerances.state = config::tolerance("--tol", tol)?;
    }
    let shard = config::shard(&args.shard)?;
    let grid = config::grid(&args.grid, &base.resolve()?)?;
    let plan = FrontPlan::new(&base, &grid)?;
    study(
        &plan,
        shard,
        &args.shard.out,
        &args.output,
        FrontReport::table,
    )
}

/// Exit 1 when no setting in the grid meets the tolerance.
fn tune(args: &TuneArgs) -> Result<ExitCode, Usage> {
    let mut base = config::base_scenario(&args.scenario)?;
    base.tolerances.state = config::tolerance("--tol", args.tol)?;
    let grid = config::grid(&args.grid, &base.resolve()?)?;
    let bar = progress::Bar::new("tune", args.output.quiet);
    let result = compare::front::tune(&base, &grid, &bar);
    bar.finish();
    let result = result?;
    emit(&result, &args.output, || result.table());
    Ok(if result.chosen.is_some() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Check: exit 1 when a baseline is missing or a metric left its band. Update: write them.
fn baseline(args: &BaselineArgs) -> Result<ExitCode, Usage> {
    use compare::baseline;
    let only = args.system.as_deref();
    let dir = baselines_dir(args.dir.as_deref())?;
    if args.update {
        let updates = baseline::update(&dir, only)?;
        if args.json {
            print_json(&json!({ "dir": dir, "updates": updates }));
        } else {
            say(&baseline::update_table(&updates));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let checks = baseline::check(&dir, only)?;
    let ok = checks.iter().all(baseline::FileCheck::ok);
    if args.json {
        print_json(&json!({ "dir": dir, "ok": ok, "files": checks }));
    } else {
        say(&format!("baselines in {}\n", dir.display()));
        say(&baseline::check_table(&checks));
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The baselines' directory: `--baselines DIR` as given, else `tests/baselines` of the nearest
/// workspace holding the current directory (a directory with `Cargo.toml` and
/// `tests/baselines`), else of the workspace this binary was built from. The error says where
/// it looked.
fn baselines_dir(given: Option<&Path>) -> Result<std::path::PathBuf, Usage> {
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

fn bench(args: &BenchArgs) -> Result<ExitCode, Usage> {
    let scenarios = if args.systems.is_empty() {
        None
    } else {
        let given: Result<Vec<_>, _> = args
            .systems
            .iter()
            .map(|id| compare::Scenario::default_for(id))
            .collect();
        Some(given?)
    };
    let plan = report::plan(scenarios)?;
    let spec = compare::bench::BenchSpec {
        repeat: args.repeat as usize,
    };
    let bar = progress::Bar::new("bench", args.quiet);
    let result = compare::bench::bench(&plan, spec, &bar)?;
    bar.finish();
    if args.json {
        print_json(&serde_json::to_value(&result).expect("a bench report serialises"));
    } else {
        say(&result.table());
    }
    Ok(ExitCode::SUCCESS)
}

/// `model only: g = 9.9; scene only: l = 1.01` lines of the echo (empty without one-sided
/// parameters).
fn one_sided_words(s: &compare::run::ScenarioEcho) -> String {
    let words = |label: &str, m: &compare::run::OrderedMap| {
        (!m.is_empty()).then(|| {
            format!(
                "{label}: {}\n",
                m.0.iter()
                    .map(|(k, v)| format!("{k} = {}", Num(*v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
    };
    [
        words("model-only parameters", &s.model_params),
        words("scene-only parameters", &s.scene_params),
    ]
    .into_iter()
    .flatten()
    .collect()
}
