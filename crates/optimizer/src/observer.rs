//! Progress of a long search, reported to whoever listens (the library never prints).

use std::sync::atomic::{AtomicU64, Ordering};

/// Receives the progress of a design search or sweep. Every method has a no-op default;
/// the CLI hangs indicatif bars on it.
pub trait Observer: Sync {
    /// A stage starts with `total` evaluations expected (0: unknown).
    fn stage(&self, _name: &str, _total: u64) {}
    /// `count` more evaluations are done.
    fn advance(&self, _count: u64) {}
    /// The current stage is over.
    fn finish_stage(&self) {}
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// Counts evaluations and forwards progress to an observer.
pub(crate) struct Counter<'o> {
    pub(crate) observer: &'o dyn Observer,
    evaluations: AtomicU64,
}

impl<'o> Counter<'o> {
    pub(crate) fn new(observer: &'o dyn Observer) -> Self {
        Counter {
            observer,
            evaluations: AtomicU64::new(0),
        }
    }

    /// Record `k` evaluations.
    pub(crate) fn add(&self, k: u64) {
        self.evaluations.fetch_add(k, Ordering::Relaxed);
        self.observer.advance(k);
    }

    /// Evaluations so far.
    pub(crate) fn total(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }
}
