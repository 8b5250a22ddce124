//! Monotone planners: every object moves at most once, straight to its goal.

pub mod dfs_dp;
pub mod fmrs;
pub mod ip;
pub mod mrs;
pub(crate) mod proof;

use dfs_dp::schedule::Schedule;

use crate::bitset::{ObjSet, PosSet};
use crate::instance::{Instance, PositionId};

/// Objects whose start equals their goal: obstacles that never move.
pub(crate) fn immobile(inst: &Instance) -> ObjSet {
    (0..inst.n()).filter(|&i| inst.stays(i)).collect()
}

/// The monotone view of a (sub)problem: each movable object goes from its
/// current position straight to its goal; the others never move.
#[derive(Clone, Debug)]
pub(crate) struct MonotoneProblem {
    /// Number of objects.
    pub n: usize,
    /// Objects that must move (current position differs from goal).
    pub movable: Vec<usize>,
    /// Current position of every object.
    pub from: Vec<PositionId>,
    /// Goal position of every object.
    pub to: Vec<PositionId>,
    /// Positions held by objects that do not move.
    pub fixed: PosSet,
}

impl MonotoneProblem {
    /// The monotone view of `inst` from its start arrangement. Objects whose start
    /// equals their goal never move; both their position ids are fixed.
    pub fn new(inst: &Instance) -> Self {
        let n = inst.n();
        Self::from_arrangement(&(0..n).collect::<Vec<_>>(), &immobile(inst))
    }

    /// The monotone view from an arbitrary arrangement (`at[i]`: position id of
    /// object `i`), goals being the ids `n..2n`. `immobile` objects never move:
    /// their current position and their goal id are both fixed.
    pub fn from_arrangement(at: &[PositionId], immobile: &ObjSet) -> Self {
        let n = at.len();
        let to: Vec<PositionId> = crate::instance::goal_ids(n).collect();
        let mut movable = Vec::new();
        let mut fixed = PosSet::new();
        for i in 0..n {
            if immobile.contains(i) {
                fixed.insert(at[i]);
                fixed.insert(to[i]);
            } else if at[i] == to[i] {
                fixed.insert(at[i]);
            } else {
                movable.push(i);
            }
        }
        MonotoneProblem {
            n,
            movable,
            from: at.to_vec(),
            to,
            fixed,
        }
    }

    /// The DFS_DP schedule of this problem: one move per movable object.
    pub fn schedule(&self) -> Schedule {
        let mut immobile = ObjSet::new();
        for i in 0..self.n {
            if !self.movable.contains(&i) {
                immobile.insert(i);
            }
        }
        Schedule::monotone(&self.from, &self.to, &immobile)
    }

    /// The set of all movable objects: the goal arrangement.
    pub fn all(&self) -> ObjSet {
        self.movable.iter().copied().collect()
    }

    /// Positions occupied when the movable objects in `at_goal` are at their goals
    /// and the others at their current positions.
    pub fn occupied(&self, at_goal: &ObjSet) -> PosSet {
        let mut occ = self.fixed.clone();
        for &j in &self.movable {
            occ.insert(if at_goal.contains(j) {
                self.to[j]
            } else {
                self.from[j]
            });
        }
        occ
    }
}
