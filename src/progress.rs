//! Progress bars on a terminal; nothing when stderr is not one, or with `--quiet`. Either way
//! the bar keeps the tally of finished work, for the message of an interrupted report.

use std::io::IsTerminal;
use std::sync::{Mutex, PoisonError};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar on stderr that draws only on a terminal.
pub struct Bar {
    bar: Option<ProgressBar>,
    name: &'static str,
    tally: Mutex<Tally>,
}

/// How much of the work is finished, and which pieces.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    pub total: usize,
    pub finished: Vec<String>,
}

impl Bar {
    /// A bar labelled `name`; hidden when `quiet` or when stderr is not a terminal.
    pub fn new(name: &'static str, quiet: bool) -> Self {
        let shown = !quiet && std::io::stderr().is_terminal();
        Bar {
            bar: shown
                .then(|| ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr())),
            name,
            tally: Mutex::new(Tally::default()),
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }

    /// The work announced and the pieces finished so far.
    pub fn tally(&self) -> Tally {
        self.lock().clone()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Tally> {
        // A thread that panicked while holding it left a tally that is still a tally.
        self.tally.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl compare::progress::Progress for Bar {
    fn begin(&self, total: usize) {
        self.lock().total = total;
        if let Some(bar) = &self.bar {
            bar.set_length(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:40}] {pos}/{len} {elapsed} {wide_msg}",
                )
                .expect("a valid template")
                .progress_chars("=> "),
            );
            bar.set_prefix(self.name);
        }
    }

    fn done(&self, what: &str) {
        self.lock().finished.push(what.to_string());
        if let Some(bar) = &self.bar {
            bar.set_message(what.to_string());
            bar.inc(1);
        }
    }
}
