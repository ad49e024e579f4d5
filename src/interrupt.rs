//! Ctrl-C during `xval report`. While the report computes, nothing has been written (every
//! file is written at the end), so it stops at once and says which pieces of work had
//! finished; once it writes, it finishes the files first — each written to a temporary name
//! and renamed ([`compare::files::write_atomically`]) — then stops. Either way no
//! half-written file is left, and the exit code is 130 (128 + SIGINT), as a shell expects.

use std::path::PathBuf;
use std::process;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use crate::failure::Failure;
use crate::progress::Bar;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Computing,
    Writing,
    InterruptedWhileWriting,
}

/// Watches for Ctrl-C during a report into `out`, whose work `bar` sees.
pub struct Watch {
    phase: Mutex<Phase>,
    bar: Arc<Bar>,
    out: PathBuf,
}

impl Watch {
    /// Installs the Ctrl-C handler (once per process).
    pub fn install(bar: Arc<Bar>, out: PathBuf) -> Result<Arc<Watch>, Failure> {
        let watch = Arc::new(Watch {
            phase: Mutex::new(Phase::Computing),
            bar,
            out,
        });
        let handler = Arc::clone(&watch);
        ctrlc::set_handler(move || handler.interrupted()).map_err(|e| {
            Failure::Runtime(anyhow::Error::new(e).context("cannot watch for Ctrl-C"))
        })?;
        Ok(watch)
    }

    fn phase(&self) -> MutexGuard<'_, Phase> {
        // The phase is a plain value: a panic elsewhere leaves it meaningful.
        self.phase.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn interrupted(&self) {
        let mut phase = self.phase();
        match *phase {
            Phase::Computing => {
                // Exits holding the lock, so the report cannot begin writing meanwhile.
                self.bar.finish();
                let tally = self.bar.tally();
                eprintln!(
                    "xval report: interrupted after {} of {} pieces of work; nothing was \
                     written to {}",
                    tally.finished.len(),
                    tally.total,
                    self.out.display()
                );
                if !tally.finished.is_empty() {
                    eprintln!("finished: {}", tally.finished.join("; "));
                }
                process::exit(130);
            }
            Phase::Writing => {
                *phase = Phase::InterruptedWhileWriting;
                eprintln!("xval report: interrupted; finishing the files being written first");
            }
            Phase::InterruptedWhileWriting => {}
        }
    }

    /// Runs `write` to its end even if Ctrl-C comes meanwhile, then exits 130 if one did.
    pub fn writing<T>(&self, write: impl FnOnce() -> T) -> T {
        *self.phase() = Phase::Writing;
        let written = write();
        if *self.phase() == Phase::InterruptedWhileWriting {
            eprintln!(
                "xval report: interrupted; every file of {} was finished first",
                self.out.display()
            );
            process::exit(130);
        }
        written
    }
}
