//! Native work on a thread pool that survives `fork`.
//!
//! Rayon's global pool does not: a process forked from one whose pool has started (a
//! `multiprocessing` or `concurrent.futures` worker of the "fork" start method) inherits
//! the pool's state without its threads, and its first parallel call waits forever. The
//! calls here run their work in the process that imported the module as they always did,
//! and in a forked child on a pool made in that child (once per process).

use std::sync::{Arc, Mutex, OnceLock};

use pyo3::Python;
use pyo3::marker::Ungil;
use rayon::ThreadPool;

/// The process that imported the module.
static ORIGIN: OnceLock<u32> = OnceLock::new();

/// A forked child's own pool, with the child's process id.
static CHILD_POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// Record the importing process (at module initialisation).
pub fn init() {
    ORIGIN.get_or_init(std::process::id);
}

/// The pool of a forked child; `None` in the importing process (the global pool works
/// there) or where no pool can be made (the work then runs on the calling thread).
fn child_pool() -> Option<Arc<ThreadPool>> {
    let pid = std::process::id();
    if ORIGIN.get().is_none_or(|&origin| origin == pid) {
        return None;
    }
    let mut slot = CHILD_POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((owner, pool)) = slot.as_ref()
        && *owner == pid
    {
        return Some(Arc::clone(pool));
    }
    let pool = Arc::new(rayon::ThreadPoolBuilder::new().build().ok()?);
    *slot = Some((pid, Arc::clone(&pool)));
    Some(pool)
}

/// `f` with the GIL released, on a pool that works in this process.
pub fn detach<T: Ungil + Send>(py: Python<'_>, f: impl Ungil + FnOnce() -> T + Send) -> T {
    py.detach(|| match child_pool() {
        Some(pool) => pool.install(f),
        None => f(),
    })
}
