//! Raw command-line flags (clap). Nothing outside `main.rs` sees these types: they are turned
//! into validated library values by [`crate::config`].

use std::path::PathBuf;

use clap::error::ErrorKind;
use clap::{Args, Parser, Subcommand};

/// Parses the command line. A usage error is one line on stderr (clap's message, its tip and
/// the usage joined) and exit code 2; `--help` and `--version` print as clap writes them.
pub fn parse() -> Cli {
    Cli::try_parse().unwrap_or_else(|e| match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
        _ => {
            let message = one_line(&e.render().to_string());
            eprintln!("error: {}", crate::config::shorten_words(&message));
            std::process::exit(2)
        }
    })
}

/// clap's multi-line error as one line: `MESSAGE ITEMS (tip: …) (usage: …)`.
fn one_line(rendered: &str) -> String {
    let mut message = String::new();
    let mut usage = None;
    for line in rendered.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(u) = line.strip_prefix("Usage: ") {
            usage = Some(u.to_string());
        } else if line.starts_with("For more information") {
            continue;
        } else if let Some(tip) = line.strip_prefix("tip: ") {
            message.push_str(&format!(" (tip: {tip})"));
        } else {
            if !message.is_empty() {
                message.push(' ');
            }
            message.push_str(line.strip_prefix("error: ").unwrap_or(line));
        }
    }
    if let Some(u) = usage {
        message.push_str(&format!(" (usage: {u})"));
    }
    message
}

/// A count flag's value: a whole number ≥ 0 (a negative one is refused here, not mistaken for
/// a flag).
fn whole(text: &str) -> Result<usize, String> {
    text.trim()
        .parse()
        .map_err(|_| "must be a whole number >= 0".to_string())
}

/// A number flag's value (`inf` and `nan` parse: the checks that follow refuse them by name).
fn number(text: &str) -> Result<f64, String> {
    text.trim().parse().map_err(|_| "not a number".to_string())
}

/// A step's value, s: a number or a fraction `A/B` (`1/60`); also each entry of a step list
/// ([`crate::config::parse_steps`]).
pub fn seconds(text: &str) -> Result<f64, String> {
    let parsed = match text.split_once('/') {
        Some((a, b)) => number(a).and_then(|a| Ok(a / number(b)?)),
        None => number(text),
    };
    parsed.map_err(|_| "not a number or a fraction A/B".to_string())
}

/// Cross-validates the state models of a robotics textbook chapter against Rapier scenes and
/// independent formulations, from identical states and inputs.
#[derive(Debug, Parser)]
#[command(name = "xval", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// List every system with its states, inputs, parameters and flavours.
    List {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Evaluate f(x, u) (ẋ, or x(k+1) for discrete systems), the output y and the energy.
    Eval(EvalArgs),
    /// Run a scenario: the engine, the reference and the same-class integrator side by side.
    Run(RunArgs),
    /// Run every system's default scenario in every flavour; write index.html, report.json, …
    Report(ReportArgs),
    /// Convergence study: error at the horizon for a ladder of steps, fitted orders, floors.
    Sweep(SweepArgs),
    /// One-step error over sampled states: one engine step against one reference step.
    Local(LocalArgs),
    /// Speed–accuracy front over engine settings: solver work against error, Pareto front.
    Front(FrontArgs),
    /// The cheapest engine setting whose run meets the tolerance, as Rust to paste.
    Tune(TuneArgs),
    /// Check the metrics against the committed baselines (exit 1 on a change), or refresh them.
    Baseline(BaselineArgs),
    /// Benchmark report: per system and flavour, engine µs/step, analytic ns/step, reference
    /// cost over the engine's, harness overhead (thread CPU time, measured by this command).
    Bench(BenchArgs),
    /// Merge the shard files of a sharded sweep or front (`--shard I/N`) into its report.
    Merge(MergeArgs),
    /// Check a derivation of your own: a system file's f against its Lagrangian (and, once
    /// mechanisms are supported, an engine). Exit 0 agree, 1 disagree or inconclusive.
    Check(CheckArgs),
}

/// What selects a model and its parameters.
#[derive(Debug, Args)]
pub struct ModelArgs {
    /// System id (see `xval list`).
    pub system: String,
    /// Parameter override NAME=VALUE (book symbols in ASCII; case matters). Repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub params: Vec<String>,
    /// Model variant (default: the first; see `xval list`).
    #[arg(long)]
    pub variant: Option<String>,
}

#[derive(Debug, Args)]
pub struct EvalArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// State, comma-separated in the book's order.
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    pub state: String,
    /// Input, comma-separated in the book's order (default: all zero).
    #[arg(long, value_name = "U1,U2,...", allow_hyphen_values = true)]
    pub input: Option<String>,
    /// Time t (or event number k) at which f is evaluated.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = number)]
    pub t: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What selects a scenario: a scenario file or the system's default, with these overrides.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// System id (see `xval list`); optional with --scenario, whose file names it.
    #[arg(required_unless_present = "scenario_file")]
    pub system: Option<String>,
    /// Scenario file (TOML; see examples/): the flags given beside it override its fields.
    #[arg(long = "scenario", value_name = "FILE")]
    pub scenario_file: Option<PathBuf>,
    /// Parameter override NAME=VALUE (book symbols in ASCII; case matters). Repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub params: Vec<String>,
    /// A parameter for the model only, NAME=VALUE (on top of --param). Repeatable.
    #[arg(
        long = "model-param",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true
    )]
    pub model_params: Vec<String>,
    /// A parameter for the second formulation (the scene) only, NAME=VALUE (on top of
    /// --param). Repeatable.
    #[arg(
        long = "scene-param",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true
    )]
    pub scene_params: Vec<String>,
    /// Model variant (default: the first; see `xval list`).
    #[arg(long)]
    pub variant: Option<String>,
    /// Initial state, comma-separated in the book's order.
    #[arg(long, value_name = "X1,X2,...", allow_hyphen_values = true)]
    pub state: Option<String>,
    /// Input signal, one per input, in the book's order (repeat the flag, or separate with ';'):
    /// zero | constant:value=V | step:at=T,before=A,after=B |
    /// sine:amplitude=A,frequency=HZ,phase=RAD,offset=C | square:amplitude=A,period=S,duty=D,offset=C
    #[arg(long = "input-signal", value_name = "SPEC", allow_hyphen_values = true)]
    pub input_signal: Vec<String>,
    /// Horizon, s.
    #[arg(
        long,
        visible_alias = "horizon",
        value_name = "S",
        allow_hyphen_values = true,
        value_parser = number
    )]
    pub t_end: Option<f64>,
}

/// Output switches every measuring command shares.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Leave the wall-clock `timings` out of the JSON (for byte-for-byte comparisons).
    #[arg(long)]
    pub no_timings: bool,
    /// No progress bar (one is drawn on stderr only when it is a terminal).
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Engine step, s (a fraction allowed: 1/240).
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = seconds)]
    pub dt: Option<f64>,
    /// Engine substeps per step (Rapier's num_solver_iterations).
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole)]
    pub substeps: Option<usize>,
    /// Rapier's num_internal_stabilization_iterations.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole)]
    pub stabilization_iterations: Option<usize>,
    /// Rapier's num_internal_pgs_iterations.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole)]
    pub pgs_iterations: Option<usize>,
    /// Joint flavour: impulse | multibody.
    #[arg(long, value_name = "KIND")]
    pub joints: Option<String>,
    /// Second-formulation flavour by name (see `xval list`).
    #[arg(long, value_name = "NAME")]
    pub flavour: Option<String>,
    /// Accuracy asked for: the largest allowed error of each state component as a fraction
    /// of its scale, inside the trust horizon (overrides the scenario's; default 0.01).
    #[arg(long, value_name = "FRACTION", allow_hyphen_values = true, value_parser = number)]
    pub tol: Option<f64>,
    /// Regression band of the overall state error, SI (the band verdict; overrides the
    /// scenario's `tolerances.state`).
    #[arg(long, value_name = "E", allow_hyphen_values = true, value_parser = number)]
    pub state_tol: Option<f64>,
    /// Exit 1 when the (accuracy) verdict is not `pass`.
    #[arg(long)]
    pub check: bool,
    /// Write the scenario as it would run (file and flags applied) to FILE as TOML, and stop.
    #[arg(long, value_name = "FILE")]
    pub save_scenario: Option<PathBuf>,
    /// Write the trajectories of every tick as CSV to FILE.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Skip the agreement verdict (its field and trajectory ladders).
    #[arg(long)]
    pub no_agreement: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Steps to sweep, s, comma-separated (fractions allowed: 1/60,1/120); default: the
    /// scenario's dt × 2, 1, 1/2, 1/4, 1/8.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Substeps per step to sweep, comma-separated; default: the scenario's.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub substeps: Option<String>,
    /// Rapier's num_internal_stabilization_iterations.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole)]
    pub stabilization_iterations: Option<usize>,
    /// Flavours, comma-separated (default: all).
    #[arg(long, value_name = "LIST")]
    pub flavour: Option<String>,
    /// Harness integrators, comma-separated: explicit-euler, semi-implicit-euler,
    /// stormer-verlet, rk4 (default: all that apply).
    #[arg(long, value_name = "LIST")]
    pub method: Option<String>,
    #[command(flatten)]
    pub shard: ShardArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Running one slice of a large study.
#[derive(Debug, Args)]
pub struct ShardArgs {
    /// Run only shard I of N (I = 0 … N−1: the units k with k mod N = I) and write
    /// shard-I-of-N.jsonl into --out; `xval merge DIR` assembles the report.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Directory of the shard file.
    #[arg(long, value_name = "DIR", requires = "shard", default_value = ".")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct LocalArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Steps, s, comma-separated (fractions allowed); default: the scenario's dt × 1, 1/4, 1/16.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Engine substeps per step (default: the scenario's).
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = whole)]
    pub substeps: Option<usize>,
    /// Sampled states.
    #[arg(
        long,
        value_name = "N",
        default_value_t = compare::local::MODEST_SAMPLES,
        allow_hyphen_values = true,
        value_parser = whole
    )]
    pub samples: usize,
    /// Seed of the sampling (same seed, same states).
    #[arg(long, value_name = "S", default_value_t = compare::local::DEFAULT_SEED)]
    pub seed: u64,
    /// Flavours, comma-separated (default: all).
    #[arg(long, value_name = "LIST")]
    pub flavour: Option<String>,
    /// Measure each sample's second step, the first serving as warm-up (default: the first
    /// step of a freshly built scene, the step the state alone determines).
    #[arg(long)]
    pub warm: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The engine settings a front or a tune explores.
#[derive(Debug, Args)]
pub struct GridArgs {
    /// Steps, s, comma-separated (fractions allowed); default: the scenario's dt × 2 … 1/16.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub dt: Option<String>,
    /// Substeps, comma-separated (default: 1,2,4,8).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub substeps: Option<String>,
    /// Stabilisation iterations, comma-separated (default: 0,1).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub stabilization_iterations: Option<String>,
    /// Velocity (PGS) iterations, comma-separated (default: the scenario's).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub pgs_iterations: Option<String>,
    /// Flavours, comma-separated (default: all).
    #[arg(long, value_name = "LIST")]
    pub flavour: Option<String>,
}

#[derive(Debug, Args)]
pub struct FrontArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Largest allowed state error for the verdicts (overrides the scenario's).
    #[arg(long, value_name = "E", allow_hyphen_values = true, value_parser = number)]
    pub tol: Option<f64>,
    #[command(flatten)]
    pub shard: ShardArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Largest allowed engine-vs-reference state error over the horizon.
    #[arg(long, value_name = "E", allow_hyphen_values = true, value_parser = number)]
    pub tol: f64,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct BaselineArgs {
    /// Only this system (default: every registered system).
    pub system: Option<String>,
    /// Measure and write the baselines, printing what changed (the one way to refresh them).
    #[arg(long)]
    pub update: bool,
    /// Directory of the baseline files (default: `tests/baselines` of the workspace that holds
    /// the current directory, else of the workspace xval was built from).
    #[arg(long, visible_alias = "baselines", value_name = "DIR")]
    pub dir: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The system file (TOML: `[system]`, `[params]`, `[model]`, `[lagrangian]`; see
    /// examples/systems/).
    pub file: PathBuf,
    /// Parameter override NAME=VALUE (the file's `[params]` names). Repeatable.
    #[arg(long = "param", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub params: Vec<String>,
    /// One JSON object on stdout instead of the text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Directory holding shard-0-of-N.jsonl … shard-(N−1)-of-N.jsonl of one split.
    pub dir: PathBuf,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Output directory.
    #[arg(long, default_value = "target/xval-report", value_name = "DIR")]
    pub out: PathBuf,
    /// Shorter horizons: a quick look, not the numbers to quote.
    #[arg(long)]
    pub quick: bool,
    /// Run the scenario files (*.toml) of DIR instead of every system's defaults.
    #[arg(long, value_name = "DIR")]
    pub scenarios: Option<PathBuf>,
    /// Also write the plotted trajectories of every run as CSV under DIR/csv/.
    #[arg(long)]
    pub csv: bool,
    /// Accuracy asked for in every run: each state component's largest allowed error as a
    /// fraction of its scale (default: each scenario's, 0.01 unless its file says otherwise).
    #[arg(long, value_name = "FRACTION", allow_hyphen_values = true, value_parser = number)]
    pub tol: Option<f64>,
    /// No progress bar (one is drawn on stderr only when it is a terminal).
    #[arg(long)]
    pub quiet: bool,
    /// Print the report as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Leave the wall-clock figures out: no `timings.json` (`--json` never holds them).
    #[arg(long)]
    pub no_timings: bool,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Systems to benchmark (default: every system), each in every flavour.
    pub systems: Vec<String>,
    /// Runs of each scenario; a row is the run with the smallest total, its parts as that run measured them.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub repeat: u32,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar (one is drawn on stderr only when it is a terminal).
    #[arg(long)]
    pub quiet: bool,
}
