//! Cancellation: one request to stop, seen by every long loop of busdyn.
//!
//! The command line's signal handler (Ctrl-C, SIGTERM) and Python's signal watch call
//! [`request`]; integrators, metric passes, readers, the assessment and the sweeps call
//! [`check`] every so often (an atomic load: about a nanosecond) and end with
//! [`BusdynError::Interrupted`], so the caller never gets a partial result and no output file is
//! put in place ([`crate::io::write_file`] checks once more before it renames).
//!
//! A caller that can only learn of a signal by asking (Python, whose signal handlers run only
//! when the interpreter is asked on the main thread) runs its work inside [`watched`]: the
//! checks made on that thread then also call its poll, at most every [`POLL_INTERVAL`].

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::error::{BusdynError, Result};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Shortest time between two polls of a [`watched`] caller (20 ms: a signal is seen well
/// within a second, and a poll that takes the Python interpreter's lock stays rare).
pub const POLL_INTERVAL: Duration = Duration::from_millis(20);

/// Loops of cheap steps (a sample of a filter, a line of a file) check every this many steps.
pub const CHECK_EVERY: usize = 1 << 14;

struct Watch {
    poll: Box<dyn FnMut() -> bool>,
    next: Instant,
    fired: bool,
}

thread_local! {
    static WATCH: RefCell<Option<Watch>> = const { RefCell::new(None) };
}

/// The flag [`request`] sets, for code that takes an `&AtomicBool` (sweep controls).
pub fn flag() -> &'static AtomicBool {
    &REQUESTED
}

/// Ask every running busdyn computation to stop at its next check.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Forget an earlier request (before a new command starts, after an interrupted one ended).
pub fn clear() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// Whether a stop was requested (polling the [`watched`] caller of this thread when due).
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed) || poll_watch()
}

#[cold]
fn poll_watch() -> bool {
    WATCH.with(|w| {
        // A poll that itself reaches a check (re-entrance) simply sees no new signal.
        let Ok(mut w) = w.try_borrow_mut() else {
            return false;
        };
        let Some(w) = w.as_mut() else {
            return false;
        };
        let now = Instant::now();
        if now < w.next {
            return false;
        }
        w.next = now + POLL_INTERVAL;
        if (w.poll)() {
            w.fired = true;
            request();
            return true;
        }
        false
    })
}

/// `Err(Interrupted)` naming `what` (e.g. `rk4 integration`) if a stop was requested.
#[inline]
pub fn check(what: &str) -> Result<()> {
    if requested() {
        return Err(interrupted(what));
    }
    Ok(())
}

/// The error of a computation stopped by a request.
#[cold]
pub fn interrupted(what: &str) -> BusdynError {
    BusdynError::Interrupted { what: what.into() }
}

/// Run `work` on this thread with `poll` asked, at checks made on this thread, whether a signal
/// came (`true`: stop). A stop requested through the poll is forgotten when `work` returns, so
/// the next call starts afresh.
pub fn watched<T>(poll: impl FnMut() -> bool + 'static, work: impl FnOnce() -> T) -> T {
    // Restores the caller's watch (if any) also when `work` panics.
    struct Unwatch(Option<Watch>);
    impl Drop for Unwatch {
        fn drop(&mut self) {
            let outer = self.0.take();
            let ours = WATCH.with(|w| std::mem::replace(&mut *w.borrow_mut(), outer));
            if ours.is_some_and(|w| w.fired) {
                clear();
            }
        }
    }
    let outer = WATCH.with(|w| {
        w.borrow_mut().replace(Watch {
            poll: Box::new(poll),
            next: Instant::now() + POLL_INTERVAL,
            fired: false,
        })
    });
    let _restore = Unwatch(outer);
    work()
}

#[cfg(test)]
mod tests {
    use super::*;

    // A poll that fires sets the process-wide flag, which would stop other tests running in
    // this process: that path is tested from separate processes (the CLI and Python tests).
    #[test]
    fn a_watch_is_not_polled_before_its_interval_and_is_gone_after_the_work() {
        let polled = std::rc::Rc::new(std::cell::Cell::new(0));
        let p = polled.clone();
        let r = watched(
            move || {
                p.set(p.get() + 1);
                false
            },
            || check("early"),
        );
        assert!(r.is_ok(), "{r:?}");
        assert_eq!(polled.get(), 0);
        assert!(WATCH.with(|w| w.borrow().is_none()));
    }
}
