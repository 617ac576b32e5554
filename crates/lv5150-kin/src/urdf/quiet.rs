//! A panic contained as an error, without the panic hook's message and backtrace on stderr:
//! the hook is silenced on this thread while the closure runs, and only there.

use std::cell::Cell;
use std::panic::UnwindSafe;
use std::sync::Once;

thread_local! {
    /// Whether a panic on this thread is caught and turned into an error by the caller.
    static CAUGHT: Cell<bool> = const { Cell::new(false) };
}

/// [`std::panic::catch_unwind`] that prints nothing for the panic it catches. The process's
/// hook (the default one, or one set before the first call) still reports every other panic,
/// on this thread outside `f` and on every other thread.
pub(crate) fn catch_unwind<R>(f: impl FnOnce() -> R + UnwindSafe) -> std::thread::Result<R> {
    static WRAPPED: Once = Once::new();
    WRAPPED.call_once(wrap_hook);
    let was = CAUGHT.with(|c| c.replace(true));
    let result = std::panic::catch_unwind(f);
    CAUGHT.with(|c| c.set(was));
    result
}

/// Puts the process's panic hook behind the check of [`CAUGHT`].
fn wrap_hook() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !CAUGHT.with(Cell::get) {
            previous(info);
        }
    }));
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicUsize, Ordering};

    static REPORTED: AtomicUsize = AtomicUsize::new(0);

    #[test]
    fn a_caught_panic_is_not_reported_and_others_are() {
        let marker = "lv5150 quiet-test panic";
        std::panic::set_hook(Box::new(move |info| {
            if info.payload().downcast_ref::<&str>() == Some(&marker) {
                REPORTED.fetch_add(1, Ordering::SeqCst);
            }
        }));
        // Wrapped here whether or not an earlier load did it (with the hook of then).
        super::wrap_hook();
        let caught = super::catch_unwind(|| -> () { std::panic::panic_any(marker) });
        assert!(caught.is_err());
        assert_eq!(
            REPORTED.load(Ordering::SeqCst),
            0,
            "the caught panic was reported"
        );
        let plain = std::panic::catch_unwind(|| -> () { std::panic::panic_any(marker) });
        assert!(plain.is_err());
        assert_eq!(
            REPORTED.load(Ordering::SeqCst),
            1,
            "another panic went unreported"
        );
    }
}
