//! Stopping a long computation from outside: a hook that the long loops of the core (the
//! collision model's pair search, the planners' sampling) ask between steps.
//!
//! A Rust program with a cancel button, or a binding that must honour Ctrl-C, runs the work
//! inside [`with_interrupt`]; when the hook answers `true`, the work stops at its next step
//! with [`PlanError::Interrupted`](crate::PlanError::Interrupted) or
//! [`ModelError::Interrupted`](crate::ModelError::Interrupted), and nothing is half-changed
//! (the computations build new values; they modify nothing in place).
//!
//! The hook belongs to the calling thread, for the duration of the call only: work handed to
//! other threads is not interrupted by it, and a nested call restores the outer hook when it
//! returns (or unwinds).
//!
//! ```
//! use std::sync::Arc;
//! use std::sync::atomic::{AtomicBool, Ordering};
//! use lv5150_kin::{Arm, CartesianOptions, PlanError, interrupt};
//!
//! let arm = Arm::lab_volt_5150();
//! let goal = arm.fk(&(arm.home() + nalgebra::Vector5::repeat(0.2)));
//! let cancel = Arc::new(AtomicBool::new(true)); // a cancel button, pressed already
//! let flag = Arc::clone(&cancel);
//! let result = interrupt::with_interrupt(
//!     move || flag.load(Ordering::Relaxed),
//!     || arm.plan_line(&arm.home(), &goal, &CartesianOptions::default()),
//! );
//! assert!(matches!(result, Err(PlanError::Interrupted)));
//! ```

use std::cell::RefCell;

type Hook = Box<dyn Fn() -> bool>;

thread_local! {
    static HOOK: RefCell<Option<Hook>> = const { RefCell::new(None) };
}

/// Runs `work` with `hook` asked between the steps of the core's long loops on this thread;
/// returns what `work` returns. The hook should be cheap (it may be asked every few
/// microseconds; throttle an expensive check by time inside it).
pub fn with_interrupt<R>(hook: impl Fn() -> bool + 'static, work: impl FnOnce() -> R) -> R {
    /// Puts the outer hook back, also when `work` unwinds.
    struct Restore(Option<Hook>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let outer = self.0.take();
            HOOK.with(|h| *h.borrow_mut() = outer);
        }
    }
    let outer = HOOK.with(|h| h.borrow_mut().replace(Box::new(hook)));
    let _restore = Restore(outer);
    work()
}

/// Whether the hook of this thread asks to stop (`false` when there is none).
pub(crate) fn interrupted() -> bool {
    HOOK.with(|h| {
        // A hook that itself runs core work (and so asks) finds the cell borrowed: no stop.
        h.try_borrow()
            .is_ok_and(|hook| hook.as_ref().is_some_and(|f| f()))
    })
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;
    use std::rc::Rc;

    use super::{interrupted, with_interrupt};

    #[test]
    fn the_hook_is_asked_only_inside_and_nesting_restores_it() {
        assert!(!interrupted());
        let asked = Rc::new(Cell::new(0));
        let count = Rc::clone(&asked);
        let inner = with_interrupt(
            move || {
                count.set(count.get() + 1);
                true
            },
            || {
                let first = interrupted();
                let nested = with_interrupt(|| false, interrupted);
                (first, nested, interrupted())
            },
        );
        assert_eq!(inner, (true, false, true));
        assert_eq!(asked.get(), 2);
        assert!(!interrupted());
    }

    #[test]
    fn an_unwinding_work_restores_the_outer_hook() {
        let r = std::panic::catch_unwind(|| with_interrupt(|| true, || panic!("boom")));
        assert!(r.is_err());
        assert!(!interrupted());
    }
}
