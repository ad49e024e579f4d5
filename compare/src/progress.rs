//! Progress of long work: the report, sweeps, fronts, shards and
//! benches call a [`Progress`]; the binary draws a bar with it, a library caller passes `()`.

/// Told of each piece of work a report finishes (the binary draws a progress bar with it).
/// Shared by the threads that run the work, hence `&self` and `Sync`.
pub trait Progress: Sync {
    /// `total` pieces of work are about to run.
    fn begin(&self, _total: usize) {}
    /// One piece of work is finished.
    fn done(&self, _what: &str) {}
}

/// No progress shown.
impl Progress for () {}
