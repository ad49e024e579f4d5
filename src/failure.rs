//! Why a command stopped without doing its work, and the exit code that says so.
//!
//! Two kinds, told apart by type so that a disk that is full never reads as a typo:
//!
//! * [`Usage`] — the command line or an input file is wrong (a flag, a field, a value, a file
//!   that names an unknown system). Exit code 2; the message names the flag or field and the
//!   value, and running the same command again cannot help.
//! * [`Failure::Runtime`] — the input was fine but the work could not be done: an output could
//!   not be written (permission, disk full), an input could not be read, Ctrl-C could not be
//!   watched. Exit code 3; the message carries the context chain (`--out report: cannot write
//!   report/report.json: No space left on device`).
//!
//! An interrupted report exits with 130 from its own handler (`interrupt.rs`); a `--check`ed
//! verdict that failed is not an error and exits with 1 through the command's `ExitCode`.

use std::process::ExitCode;

use compare::baseline::BaselineError;
use compare::files::WriteError;
use compare::shard::ShardError;

/// A bad command line or bad input: printed as `error: …`, exit code 2.
#[derive(Debug)]
pub struct Usage(pub String);

/// Why a command failed.
#[derive(Debug)]
pub enum Failure {
    /// Bad usage or bad input (exit 2).
    Usage(Usage),
    /// The work could not be done (exit 3).
    Runtime(anyhow::Error),
}

impl Failure {
    /// The exit code of this failure.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Usage(_) => ExitCode::from(2),
            Failure::Runtime(_) => ExitCode::from(3),
        }
    }

    /// The one line printed on stderr, without the `error: ` prefix.
    pub fn message(&self) -> String {
        match self {
            Failure::Usage(Usage(message)) => message.clone(),
            Failure::Runtime(e) => chain(e),
        }
    }

    /// A write that failed: bad usage when the path as given is wrong (a directory where a file
    /// is wanted, a missing parent), a runtime failure when the system could not write a right
    /// one (a full disk); `flag` names the option that gave the path.
    pub fn write(flag: &str, e: WriteError) -> Failure {
        if e.is_wrong_path() {
            Usage(format!("{flag}: {e}")).into()
        } else {
            Failure::Runtime(anyhow::Error::new(e).context(flag.to_string()))
        }
    }
}

/// The context chain on one line, `outer: inner: cause`, each cause once: the library's errors
/// already print their source, so a cause the line ends with is not repeated.
fn chain(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if line.ends_with(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    line
}

impl From<Usage> for Failure {
    fn from(u: Usage) -> Self {
        Failure::Usage(u)
    }
}

/// The library's errors that can only come from what the user gave: usage errors.
macro_rules! usage_errors {
    ($($error:ty),* $(,)?) => {$(
        impl From<$error> for Usage {
            fn from(e: $error) -> Self {
                Usage(e.to_string())
            }
        }
        impl From<$error> for Failure {
            fn from(e: $error) -> Self {
                Failure::Usage(e.into())
            }
        }
    )*};
}

usage_errors!(
    compare::ScenarioError,
    compare::scenario_file::FileError,
    rapier_scenes::SceneError,
    analytic::ModelError,
    analytic::SignalError,
);

impl From<ShardError> for Failure {
    fn from(e: ShardError) -> Self {
        match e {
            ShardError::Write(w) => Failure::write("--out", w),
            // A file or directory that is not there was named wrongly: bad input.
            ShardError::Read { ref source, .. }
                if source.kind() != std::io::ErrorKind::NotFound =>
            {
                Failure::Runtime(e.into())
            }
            _ => Usage(e.to_string()).into(),
        }
    }
}

impl From<BaselineError> for Failure {
    fn from(e: BaselineError) -> Self {
        match e {
            BaselineError::Io { .. } => Failure::Runtime(e.into()),
            _ => Usage(e.to_string()).into(),
        }
    }
}
