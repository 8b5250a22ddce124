//! Monotone planners: every object moves at most once, straight to its goal.

pub mod dfs_dp;
pub mod fmrs;
pub mod ip;
pub mod mrs;

use crate::bitset::{ObjSet, PosSet};
use crate::instance::Instance;

/// The monotone view of an instance: which objects must move, and the positions
/// occupied in an arrangement given by the set of objects already at their goals.
#[derive(Clone, Debug)]
pub struct MonotoneProblem {
    /// Number of objects.
    pub n: usize,
    /// Objects whose start differs from their goal.
    pub movable: Vec<usize>,
    /// Positions held by objects that never move (start equals goal): both ids.
    pub fixed: PosSet,
}

impl MonotoneProblem {
    /// The monotone view of `inst`.
    pub fn new(inst: &Instance) -> Self {
        let n = inst.n();
        let mut movable = Vec::new();
        let mut fixed = PosSet::EMPTY;
        for i in 0..n {
            if inst.starts[i] == inst.goals[i] {
                fixed.insert(i);
                fixed.insert(n + i);
            } else {
                movable.push(i);
            }
        }
        MonotoneProblem { n, movable, fixed }
    }

    /// The set of all movable objects: the goal arrangement.
    pub fn all(&self) -> ObjSet {
        self.movable.iter().copied().collect()
    }

    /// Positions occupied when the objects in `at_goal` are at their goals and the
    /// other movable ones at their starts.
    pub fn occupied(&self, at_goal: &ObjSet) -> PosSet {
        let mut occ = self.fixed;
        for &j in &self.movable {
            occ.insert(if at_goal.contains(j) { self.n + j } else { j });
        }
        occ
    }
}
