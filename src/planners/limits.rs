//! When a planner must stop: a deadline, a node budget, and a stop flag that
//! another thread may raise (a user's Ctrl-C).
//!
//! The node budget is the one that may steer a search: it counts work, so the
//! same instance and seed give the same answer at any machine load. The
//! deadline only ends a search.

use crate::regions::Interrupt;
use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When a planner must stop.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
    /// Most search nodes (arrangements) a planner may create; `exhausted` past it.
    pub max_nodes: Option<u64>,
    /// Anytime planners (`lazy`) keep improving their plan until the deadline
    /// or the node budget, instead of stopping once further search has stopped
    /// paying. The plan may then depend on the machine's speed.
    pub keep_improving: bool,
}

impl Limits {
    /// Limits with a time budget of `seconds` from now (`None`: no deadline).
    /// A negative or NaN budget counts as zero; a budget the clock cannot hold
    /// (infinite, or past the clock's range: about 10^11 years on Linux) means
    /// no deadline.
    pub fn with_time(seconds: Option<f64>) -> Self {
        Limits {
            deadline: seconds.and_then(|s| {
                let s = if s.is_nan() { 0.0 } else { s.max(0.0) };
                Duration::try_from_secs_f64(s)
                    .ok()
                    .and_then(|d| Instant::now().checked_add(d))
            }),
            max_nodes: None,
            keep_improving: false,
        }
    }

    /// The limits of a solve: a time budget of `seconds` from now (see
    /// [`Limits::with_time`]), at most `max_nodes` search nodes, and whether
    /// an anytime planner keeps improving until the deadline.
    pub fn new(seconds: Option<f64>, max_nodes: Option<u64>, keep_improving: bool) -> Self {
        Limits {
            max_nodes,
            keep_improving,
            ..Limits::with_time(seconds)
        }
    }

    /// Whether the deadline has passed, or this thread was asked to stop (see
    /// [`stop_when`]).
    pub fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d) || stop_requested()
    }

    /// Whether `nodes` search nodes exceed the node budget.
    pub(crate) fn over_budget(&self, nodes: usize) -> bool {
        self.max_nodes.is_some_and(|m| nodes as u64 > m)
    }

    /// These limits once `used` nodes of the budget are spent: what is left of
    /// it for the next search.
    pub(crate) fn after(&self, used: u64) -> Self {
        Limits {
            max_nodes: self.max_nodes.map(|m| m.saturating_sub(used)),
            ..*self
        }
    }

    /// These limits with the node budget lowered to at most `nodes`.
    pub(crate) fn capped(&self, nodes: u64) -> Self {
        Limits {
            max_nodes: Some(self.max_nodes.map_or(nodes, |m| m.min(nodes))),
            ..*self
        }
    }
}

thread_local! {
    /// The stop flag of the planner running on this thread, if any.
    static STOP: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

fn stop_requested() -> bool {
    STOP.with(|s| {
        s.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    })
}

/// Until the guard is dropped, every planner running on this thread stops as
/// at its deadline (status `timeout`) once `flag` is set, e.g. by another
/// thread when the user interrupts: [`Limits::expired`] reads it.
pub fn stop_when(flag: Arc<AtomicBool>) -> StopGuard {
    let previous = STOP.with(|s| s.replace(Some(flag)));
    StopGuard { previous }
}

/// Restores the previous stop flag of the thread when dropped (see [`stop_when`]).
pub struct StopGuard {
    previous: Option<Arc<AtomicBool>>,
}

impl Drop for StopGuard {
    fn drop(&mut self) {
        let previous = self.previous.take();
        STOP.with(|s| *s.borrow_mut() = previous);
    }
}

impl Interrupt for Limits {
    fn should_stop(&self) -> bool {
        self.expired()
    }
}
