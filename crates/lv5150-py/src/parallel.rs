//! The thread pool of the batch functions, safe across `fork`.
//!
//! A forked child (multiprocessing's default start method on Linux) inherits the parent's
//! memory but not its threads, so a pool created before the fork would wait forever for
//! workers that do not exist. The pool is therefore keyed by the process id: a child builds
//! its own on first use, and the parent's (whose threads are gone) is leaked, not dropped,
//! since dropping it would signal threads that are not there.

use std::sync::{Arc, Mutex, PoisonError};

use pyo3::PyResult;
use pyo3::exceptions::PyRuntimeError;
use rayon::ThreadPool;

/// Poses per parallel task: the core's batch chunk (a batch of one chunk runs on the calling
/// thread, without the pool).
pub(crate) const CHUNK: usize = lv5150_kin::batch::BATCH_CHUNK;

/// Rows solved between two checks for Python signals (a multiple of [`CHUNK`]): about 30 ms
/// of IK on two cores, so a `KeyboardInterrupt` stops a long batch promptly.
pub(crate) const SLICE: usize = 128 * CHUNK;

static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// The process's pool, one thread per core (`RAYON_NUM_THREADS` overrides).
pub(crate) fn pool() -> PyResult<Arc<ThreadPool>> {
    let pid = std::process::id();
    let mut guard = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some((owner, pool)) = guard.as_ref()
        && *owner == pid
    {
        return Ok(Arc::clone(pool));
    }
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .thread_name(|i| format!("lv5150-{i}"))
            .build()
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start worker threads: {e}")))?,
    );
    if let Some(inherited) = guard.replace((pid, Arc::clone(&pool))) {
        std::mem::forget(inherited);
    }
    Ok(pool)
}
