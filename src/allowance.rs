//! How much work may still be done: a deadline on the clock, or a thread's allowance of work
//! units. The catalogue run gives each map one or the other; every stage that can run long
//! (region enumeration, braid walks, cut paths, the alignment search, the mapping) spends from
//! it and stops once [`past`] holds.

use std::cell::Cell;
use std::time::Instant;

/// The deadline has passed (never, without one), or this thread's work allowance (see
/// [`with_work`]) is spent.
pub fn past(deadline: Option<Instant>) -> bool {
    deadline.is_some_and(|d| Instant::now() >= d) || WORK_LEFT.with(|w| w.get() == Some(0))
}

thread_local! {
    /// Work units this thread may still spend (see [`with_work`]); None: no allowance set.
    static WORK_LEFT: Cell<Option<u64>> = const { Cell::new(None) };
}

/// Runs `f` with `units` of work allowed on this thread, after which [`past`] holds: a search
/// candidate tried, a braid state, a cut-path step or a region enumeration step is one unit, so
/// the work stops at the same place on every machine, where a clock stops wherever the machine
/// has got to. The enclosing allowance is restored afterwards (a worker may run another map's
/// task while it waits).
pub fn with_work<T>(units: u64, f: impl FnOnce() -> T) -> T {
    let outer = WORK_LEFT.with(|w| w.replace(Some(units)));
    let out = f();
    WORK_LEFT.with(|w| w.set(outer));
    out
}

/// Spends work units of the allowance, if one is set.
pub fn spend(units: u64) {
    WORK_LEFT.with(|w| {
        if let Some(left) = w.get() {
            w.set(Some(left.saturating_sub(units)));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An allowance holds only on its own thread, and an inner one leaves the outer one as it
    /// was.
    #[test]
    fn an_allowance_is_per_thread_and_nests() {
        with_work(5, || {
            assert!(!past(None));
            assert!(with_work(0, || past(None)));
            assert!(!past(None), "the outer allowance is restored");
            assert!(!std::thread::spawn(|| past(None)).join().unwrap());
            spend(7);
            assert!(past(None));
        });
        assert!(!past(None));
        assert!(past(Some(Instant::now())));
    }
}
