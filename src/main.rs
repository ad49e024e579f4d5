//! `xval`: the command line of the cross-validation harness. This file only dispatches: the
//! flags are read in `flags.rs`, turned into library values in `config.rs`, and each command's
//! text lives beside its report type in `compare`.
//!
//! Exit codes: 0 success; 1 a `--check`ed verdict was not `pass`, `tune` found no setting, or
//! `baseline` found a change; 2 bad usage or bad input (the message on stderr names the flag
//! or field and the value); 3 the work could not be done (an output could not be written, an
//! input could not be read); 130 interrupted by Ctrl-C.

mod config;
mod failure;
mod flags;
mod interrupt;
mod progress;

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use compare::eval::EvalReport;
use compare::front::{FrontPlan, FrontReport};
use compare::report;
use compare::shard::{Plan, Shard, Shards};
use compare::sweep::{SweepPlan, SweepReport};
use compare::{RunOptions, Verdict};
use serde_json::json;

use crate::failure::{Failure, Usage};
use crate::flags::{
    BaselineArgs, BenchArgs, Command, EvalArgs, FrontArgs, LocalArgs, MergeArgs, OutputArgs,
    ReportArgs, RunArgs, SweepArgs, TuneArgs,
};

fn main() -> ExitCode {
    let cli = flags::parse();
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let threads = std::env::var("RAYON_NUM_THREADS").ok();
    let outcome = config::check_threads(threads.as_deref(), cores)
        .map_err(Failure::from)
        .and_then(|()| match cli.command {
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
        Err(failure) => {
            eprintln!("error: {}", config::shorten_words(&failure.message()));
            failure.exit_code()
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
        std::process::exit(3);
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

/// Exit 1 for a `--check`ed run whose `failed` is true.
fn check_code(failed: bool) -> ExitCode {
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn list(as_json: bool) -> Result<ExitCode, Failure> {
    if as_json {
        print_json(&compare::listing::json());
    } else {
        say(&compare::listing::text());
    }
    Ok(ExitCode::SUCCESS)
}

fn eval(args: &EvalArgs) -> Result<ExitCode, Failure> {
    let (model, info, variant) = config::model(&args.model)?;
    let (x, u) = config::eval_point(args, model.as_ref())?;
    let evaluation = analytic::evaluate(model.as_ref(), args.t, &x, &u)?;
    let report = EvalReport::new(info, variant, evaluation);
    if args.json {
        print_json(&report);
    } else {
        say(&report.text());
    }
    Ok(ExitCode::SUCCESS)
}

fn run(args: &RunArgs) -> Result<ExitCode, Failure> {
    let (scenario, resolved) = config::run_scenario(args)?;
    if let Some(path) = &args.save_scenario {
        compare::files::write_atomically(path, &compare::scenario_file::to_toml(&scenario))
            .map_err(|e| Failure::write("--save-scenario", e))?;
        say(&format!("wrote {}\n", path.display()));
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(path) = &args.csv {
        compare::files::check_output(path).map_err(|e| Failure::write("--csv", e))?;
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
        compare::files::write_atomically(path, &csv).map_err(|e| Failure::write("--csv", e))?;
    }
    emit(&result, &args.output, || result.text());
    Ok(check_code(args.check && result.verdict != Verdict::Pass))
}

fn report(args: &ReportArgs) -> Result<ExitCode, Failure> {
    let (plan, options) = config::report_plan(args)?;
    compare::files::prepare_dir(&args.out).map_err(|e| Failure::write("--out", e))?;
    let bar = Arc::new(progress::Bar::new("report", args.quiet));
    let watch = interrupt::Watch::install(Arc::clone(&bar), args.out.clone())?;
    let built = report::build(&plan, options, bar.as_ref())?;
    bar.finish();
    let written = watch
        .writing(|| report::write(&built, &args.out, options.csv, !args.no_timings))
        .map_err(|e| Failure::write("--out", e))?;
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

fn sweep(args: &SweepArgs) -> Result<ExitCode, Failure> {
    let base = config::sweep_scenario(args)?;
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
) -> Result<ExitCode, Failure>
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
fn merge(args: &MergeArgs) -> Result<ExitCode, Failure> {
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
            return Err(Failure::from(Usage(format!(
                "{}: the shards hold a '{other}' study; xval merges sweep and front",
                args.dir.display()
            ))));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn local(args: &LocalArgs) -> Result<ExitCode, Failure> {
    let resolved = config::base_scenario(&args.scenario)?.resolve()?;
    let spec = config::local_spec(args, &resolved)?;
    let result = compare::local::local(&resolved, &spec)?;
    emit(&result, &args.output, || result.table());
    Ok(ExitCode::SUCCESS)
}

fn front(args: &FrontArgs) -> Result<ExitCode, Failure> {
    let base = config::tolerated_scenario(&args.scenario, args.tol)?;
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
fn tune(args: &TuneArgs) -> Result<ExitCode, Failure> {
    let base = config::tolerated_scenario(&args.scenario, Some(args.tol))?;
    let grid = config::grid(&args.grid, &base.resolve()?)?;
    let bar = progress::Bar::new("tune", args.output.quiet);
    let result = compare::front::tune(&base, &grid, &bar);
    bar.finish();
    let result = result?;
    emit(&result, &args.output, || result.table());
    Ok(check_code(result.chosen.is_none()))
}

/// Check: exit 1 when a baseline is missing or a metric left its band. Update: write them.
fn baseline(args: &BaselineArgs) -> Result<ExitCode, Failure> {
    use compare::baseline;
    let only = args.system.as_deref();
    let dir = config::baselines_dir(args.dir.as_deref())?;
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
    Ok(check_code(!ok))
}

fn bench(args: &BenchArgs) -> Result<ExitCode, Failure> {
    let (plan, spec) = config::bench_plan(args)?;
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
