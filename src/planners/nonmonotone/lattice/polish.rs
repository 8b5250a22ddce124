//! Exact shortening of a disc plan: moves dropped by joining an object's move
//! with its next one, each change confirmed by the checker's own tests.
//!
//! The lattice's plans move every disc onto a slot and off again, and a disc
//! often moves twice where once would do: it could have waited where it stood
//! until its next move (*wait*), or made its next move at once (*hurry*). For
//! an object's moves `k` and `j` (its next), from `P` to `Q` and from `Q` to
//! `R`:
//! - *wait*: move `k` is dropped; the moves between must keep clear of the
//!   object at `P`, and move `j` then goes from `P` to `R` among the others as
//!   they stand at `j`;
//! - *hurry*: move `j` is dropped; move `k` goes from `P` to `R` among the
//!   others as they stand at `k`, and the moves between must keep clear of the
//!   object at `R`.
//!
//! The new path is the straight segment, else the two moves' paths one after
//! the other, else one through the grid of the pocket ([`Grid`]); every
//! segment is tested exactly, so the plan stays valid. Discs of one radius.

use super::grid::Grid;
use super::standing_after;
use crate::geometry::Point;
use crate::geometry::clearance::segment_disc_hit;
use crate::instance::Instance;
use crate::plan::Action;
use crate::planners::{Limits, slide_is_clear};

/// Grid work (cells flooded and segments tested, see [`Grid::work`]) the
/// polishing of one plan may spend: a work count, not a time, so that the
/// plan is the same at any machine load.
const POLISH_WORK: u64 = 4_000_000;

/// `actions` (a valid plan of `grid`'s instance) with moves dropped while
/// a wait or a hurry applies, until none does, the work budget is spent or
/// the deadline passes. The plan returned is valid when `actions` is.
pub(super) fn polish(grid: &mut Grid, actions: Vec<Action>, limits: &Limits) -> Vec<Action> {
    let budget = grid.work().saturating_add(POLISH_WORK);
    let mut plan = Polish {
        inst: grid.instance(),
        ring: grid.instance().workspace.ring(),
        actions,
    };
    // Passes over the plan until one changes nothing: a join may let an
    // earlier move join in turn.
    let mut changed = true;
    while changed {
        changed = false;
        let mut k = 0;
        while k < plan.actions.len() {
            if limits.expired() || grid.work() > budget {
                return plan.actions;
            }
            if plan.join(grid, k) {
                changed = true;
            } else {
                k += 1;
            }
        }
    }
    plan.actions
}

struct Polish<'i> {
    inst: &'i Instance,
    ring: Vec<Point>,
    actions: Vec<Action>,
}

impl Polish<'_> {
    /// Whether move `i` keeps clear of object `o` standing at `p`.
    fn clear_of(&self, i: usize, o: usize, p: Point) -> bool {
        let r = self.inst.radius_of(o);
        self.actions[i]
            .path
            .windows(2)
            .all(|s| segment_disc_hit(s[0], s[1], r, std::iter::once((o, p, r))).is_none())
    }

    /// Whether `o` can follow `path` in arrangement `at` (its own entry
    /// ignored).
    fn path_ok(&self, at: &[Point], o: usize, path: &[Point]) -> bool {
        path.windows(2)
            .all(|s| slide_is_clear(self.inst, &self.ring, at, o, s[0], s[1]))
    }

    /// A path of `o` from `at[o]` to `to` in `at`: straight, else `via`,
    /// else through the grid.
    fn way(
        &self,
        grid: &mut Grid,
        at: &[Point],
        o: usize,
        via: &[Point],
        to: Point,
    ) -> Option<Vec<Point>> {
        let straight = [at[o], to];
        if self.path_ok(at, o, &straight) {
            return Some(straight.to_vec());
        }
        if self.path_ok(at, o, via) {
            return Some(via.to_vec());
        }
        grid.first_reached(at, o, [to]).map(|(_, path)| path)
    }

    /// Tries to join move `k` with the same object's next move `j` into one
    /// move made between them: at `j` (a wait), at `k` (a hurry), or at any
    /// move `t` between with the moves before `t` clear of the object at
    /// its first place and those after clear of it at its last; whether the
    /// plan changed (one move fewer, or two when the object comes back where
    /// it was).
    fn join(&mut self, grid: &mut Grid, k: usize) -> bool {
        let o = self.actions[k].object;
        let Some(j) = (k + 1..self.actions.len()).find(|&i| self.actions[i].object == o) else {
            return false;
        };
        let p = self.actions[k].path[0];
        let r = *self.actions[j].path.last().expect("a path");
        // Per move strictly between, whether it keeps clear of `o` at `p`,
        // and at `r`.
        let clear_p: Vec<bool> = (k + 1..j).map(|i| self.clear_of(i, o, p)).collect();
        if p == r {
            if !clear_p.iter().all(|&c| c) {
                return false;
            }
            self.actions.remove(j);
            self.actions.remove(k);
            return true;
        }
        let clear_r: Vec<bool> = (k + 1..j).map(|i| self.clear_of(i, o, r)).collect();
        let mut via = self.actions[k].path.clone();
        via.extend_from_slice(&self.actions[j].path[1..]);
        via.dedup();
        // The joined move goes just before move `t` (`t = j`: the wait, `t =
        // k + 1`: the hurry, tried first), the moves `k + 1 .. t` seeing
        // `o` at `p` and the moves `t .. j` seeing it at `r`.
        let waits = clear_p.iter().take_while(|&&c| c).count();
        let hurries = clear_r.iter().rev().take_while(|&&c| c).count();
        let (first, last) = (j - hurries, k + 1 + waits);
        if first > last {
            return false;
        }
        let mut times = vec![last];
        if first < last {
            times.push(first);
            times.extend((first + 1..last).rev());
        }
        for t in times {
            let mut at = standing_after(self.inst, &self.actions[..t]);
            at[o] = p;
            if let Some(path) = self.way(grid, &at, o, &via, r) {
                let joined = Action::sliding(o, path);
                let mut out = Vec::with_capacity(self.actions.len() - 1);
                out.extend_from_slice(&self.actions[..k]);
                out.extend_from_slice(&self.actions[k + 1..t]);
                out.push(joined);
                out.extend_from_slice(&self.actions[t..j]);
                out.extend_from_slice(&self.actions[j + 1..]);
                self.actions = out;
                return true;
            }
        }
        false
    }
}
