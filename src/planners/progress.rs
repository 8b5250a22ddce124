//! What a running planner has done so far, for a progress display.

use std::sync::atomic::{AtomicU64, Ordering};

/// What a running planner has done so far, for a progress display: the planner
/// updates it, another thread may read it at any time.
#[derive(Debug)]
pub struct Progress {
    nodes: AtomicU64,
    best: AtomicU64,
}

impl Default for Progress {
    fn default() -> Self {
        Progress {
            nodes: AtomicU64::new(0),
            best: AtomicU64::new(u64::MAX),
        }
    }
}

impl Progress {
    /// Search nodes made so far.
    pub fn nodes(&self) -> u64 {
        self.nodes.load(Ordering::Relaxed)
    }

    /// Actions of the best plan found so far, if any.
    pub fn best_actions(&self) -> Option<u64> {
        Some(self.best.load(Ordering::Relaxed)).filter(|&b| b != u64::MAX)
    }

    pub(crate) fn set_nodes(&self, nodes: u64) {
        self.nodes.store(nodes, Ordering::Relaxed);
    }

    pub(crate) fn offer_plan(&self, actions: usize) {
        self.best.fetch_min(actions as u64, Ordering::Relaxed);
    }
}
