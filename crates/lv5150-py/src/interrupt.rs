//! Ctrl-C inside long core calls: the call runs without the GIL, and the core's interrupt hook
//! (`lv5150_kin::interrupt`) takes the GIL back every few milliseconds to run Python's signal
//! handlers; a `KeyboardInterrupt` (or any exception a handler raises) stops the core at its
//! next step and is raised instead of the core's `Interrupted` error.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often the hook looks at Python's signals.
const SIGNAL_PERIOD: Duration = Duration::from_millis(10);

/// Runs `work` without the GIL, interruptible by Python's signals; an error of the core is
/// mapped by `map` unless a signal handler raised (that exception is returned then).
pub(crate) fn detach_interruptible<T, E>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, E> + Send,
    map: impl FnOnce(&E) -> PyErr,
) -> PyResult<T>
where
    T: Send,
    E: Send,
{
    let (result, raised) = py.detach(move || {
        let raised: Rc<RefCell<Option<PyErr>>> = Rc::new(RefCell::new(None));
        let slot = Rc::clone(&raised);
        let last = Cell::new(Instant::now());
        let hook = move || {
            if slot.borrow().is_some() {
                return true;
            }
            if last.get().elapsed() < SIGNAL_PERIOD {
                return false;
            }
            last.set(Instant::now());
            // A closure: the method path is not general over the lifetime `attach` gives.
            #[allow(clippy::redundant_closure_for_method_calls)]
            let checked = Python::attach(|py| py.check_signals());
            match checked {
                Ok(()) => false,
                Err(e) => {
                    *slot.borrow_mut() = Some(e);
                    true
                }
            }
        };
        let result = lv5150_kin::interrupt::with_interrupt(hook, work);
        let raised = raised.borrow_mut().take();
        (result, raised)
    });
    match (result, raised) {
        (_, Some(exception)) => Err(exception),
        (Ok(value), None) => Ok(value),
        (Err(e), None) => Err(map(&e)),
    }
}
