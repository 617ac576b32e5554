//! The temporary files of the [`AtomicFile`](super::AtomicFile)s still open, so that Ctrl-C
//! (or `SIGTERM`, `SIGHUP`) removes them before the program ends: without a handler the
//! signal ends the process at once, no destructor runs, and the hidden `.NAME.PID.N.tmp`
//! stays beside the target (the target itself is only ever replaced by a rename, so it is
//! whole either way).
//!
//! Creating, renaming and removing a temporary file happen under the same lock as the
//! handler's removal, and the handler keeps the lock until the process ends: the handler
//! sees every temporary file that exists, and no new one appears after it.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The exit status after an interrupt: 128 + `SIGINT`, as a shell reports it.
pub const INTERRUPTED_STATUS: i32 = 130;

static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The list, locked (a panic elsewhere while it was held leaves it usable).
pub(super) fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Forgets `path` (renamed over its target or removed), under `list`'s lock.
pub(super) fn forget(list: &mut Vec<PathBuf>, path: &Path) {
    list.retain(|p| p != path);
}

/// Removes every temporary file still listed; gives how many were removed.
pub(super) fn remove_all(list: &mut Vec<PathBuf>) -> usize {
    list.drain(..)
        .filter(|p| std::fs::remove_file(p).is_ok())
        .count()
}

/// Installs the handler of Ctrl-C, `SIGTERM` and `SIGHUP` for the `lv5150` program: it
/// removes the temporary files of the outputs still being written and ends the process
/// with status [`INTERRUPTED_STATUS`] (the targets are left as they were). Call it once, at
/// the start of `main`.
///
/// # Errors
/// A message when the handler cannot be installed (a second call, or the system refused it).
pub fn remove_temporaries_on_interrupt() -> Result<(), String> {
    ctrlc::set_handler(|| {
        let mut list = lock();
        remove_all(&mut list);
        // Exits holding the lock: no temporary file is created after this.
        std::process::exit(INTERRUPTED_STATUS);
    })
    .map_err(|e| format!("cannot handle Ctrl-C: {e}"))
}
