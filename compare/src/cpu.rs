//! The calling thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), for per-part costs that a
//! preemption cannot inflate: a thread that is not running accrues none (issue 17). A wall
//! clock charges a preemption to whichever part was running, so the same run's shares flipped
//! between invocations under load (car/rail harness 1.5 % ↔ 33 %).
//!
//! Read through the `cpu-time` crate (`clock_gettime` on Unix, `GetThreadTimes` on Windows), so
//! that this crate needs no `unsafe` of its own.

use std::time::Duration;

/// A reading of the calling thread's CPU clock: only differences of readings taken on the
/// same thread mean anything.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct ThreadTime(Duration);

impl ThreadTime {
    /// The calling thread's CPU time so far.
    pub fn now() -> Self {
        ThreadTime(cpu_time::ThreadTime::now().as_duration())
    }
}

impl ThreadTime {
    /// CPU time the thread spent since `earlier` (zero if `earlier` is later).
    pub fn since(self, earlier: ThreadTime) -> Duration {
        self.0.saturating_sub(earlier.0)
    }

    /// CPU time the thread spent since this reading.
    pub fn elapsed(self) -> Duration {
        ThreadTime::now().since(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_time_counts_work_and_not_sleep() {
        let start = ThreadTime::now();
        std::thread::sleep(Duration::from_millis(30));
        let slept = start.elapsed();
        let start = ThreadTime::now();
        let mut x = 1.0f64;
        let mut busy = Duration::ZERO;
        while busy < Duration::from_millis(30) {
            for _ in 0..10_000 {
                x = std::hint::black_box(x * 1.000_000_1);
            }
            busy = start.elapsed();
        }
        // Sleeping costs the thread (almost) no CPU; the busy loop costs what it ran.
        assert!(slept < Duration::from_millis(15), "slept {slept:?}");
        assert!(busy >= Duration::from_millis(30));
    }
}
