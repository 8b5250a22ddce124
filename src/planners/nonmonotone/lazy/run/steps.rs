//! The steps of a run: a monotone finish when it may exist, the options of a
//! step (the objects worth bringing home next), and clearing an object's way.

use super::{
    EXHAUSTED_FINISH_BACKOFF, FINISH_BACKOFF, FINISH_MAX_PENDING, FINISH_STATES_PER_OBJECT,
    ROUNDS_PER_BLOCKER, Run, SPARE_ROUNDS, Stuck, UNREACHABLE_COST,
};
use crate::bitset::ObjSet;
use crate::bitset::PosSet;
use crate::geometry::stand::{Stand, overlapping_stands};
use crate::plan::Status;
use crate::planners::bounds::dependency_graph;
use crate::planners::held_by_others;
use crate::planners::monotone::dfs_dp::{self, schedule::MoveSet, schedule::Schedule};
use crate::planners::nonmonotone::lazy::ways::find_way_avoiding;
use crate::regions::{realize_bodies, realize_in, route_sweep};

impl Run<'_> {
    /// Whether no monotone completion can exist from here, by the overhand
    /// argument alone: a pending object's goal overlaps an object that will not
    /// move again, or the goals and current positions of pending objects
    /// overlap in a cycle (each must wait for the next to leave). (A
    /// topological sort finds the cycle without recursion: chains of
    /// thousands of dependencies occur.)
    fn surely_not_monotone(&self) -> bool {
        let pending = self.pending();
        let space = self.w.graph.space();
        let at_rest: Vec<Stand> = (0..self.n())
            .filter(|&j| self.at[j] == self.goals[j])
            .map(|j| space.stand(self.at[j]))
            .collect();
        let arriving: Vec<Stand> = pending
            .iter()
            .map(|&i| space.stand(self.goals[i]))
            .collect();
        let blocked_by_one_at_rest = !overlapping_stands(&at_rest, &arriving).is_empty();
        blocked_by_one_at_rest
            || petgraph::algo::toposort(
                &dependency_graph(
                    |i| space.stand(self.at[i]),
                    |i| space.stand(self.goals[i]),
                    &pending,
                ),
                None,
            )
            .is_err()
    }

    /// DFS_DP from here; `true` when it solved (its moves applied). Unless
    /// `forced`, tried at the start of the run and then only once the objects
    /// away from their goals have dropped enough since the last attempt
    /// failed, and to [`FINISH_MAX_PENDING`].
    pub(super) fn finish_monotone(&mut self, forced: bool) -> Result<bool, Stuck> {
        let pending = self.pending().len();
        let due = forced
            || (pending <= self.finish_at
                && (pending <= FINISH_MAX_PENDING || self.moves.is_empty()));
        if !due || self.surely_not_monotone() {
            return Ok(false);
        }
        self.finish_at = (pending as f64 * FINISH_BACKOFF) as usize;
        let sched = Schedule::monotone(&self.at, &self.goals, &ObjSet::new());
        let states = self
            .cfg
            .finish_nodes
            .min(FINISH_STATES_PER_OBJECT * sched.moves.len() as u64)
            .max(FINISH_STATES_PER_OBJECT);
        let limits = self.limits.after(self.nodes).capped(states);
        let res = dfs_dp::search(
            &self.w.graph,
            &sched,
            MoveSet::new(),
            &mut self.w.dict,
            &limits,
            true,
        );
        self.nodes += res.tree.len() as u64;
        match res.status {
            Status::Solved => {
                for &k in &res.order {
                    let m = sched.moves[k];
                    self.apply(m.object, m.to);
                }
                Ok(true)
            }
            Status::Timeout => Err(Stuck::Limit),
            Status::Exhausted => {
                // Its states ran out, which costs a precedence analysis over
                // every pending object per state: the next waits longer.
                self.finish_at = (pending as f64 * EXHAUSTED_FINISH_BACKOFF) as usize;
                Ok(false)
            }
            _ => Ok(false),
        }
    }

    /// The objects worth moving to their goals next, cheapest first (at most
    /// [`Lazy::clear_tries`]; see [`Ways::step_cost`]), the
    /// [urgent](Run::urgent) ones before the others. With a lookahead of
    /// `k`, the `k` cheapest that succeed are each made, judged by the actions
    /// they took plus the cost of every way left, taken back, and put first in
    /// the order of that judgement.
    pub(super) fn options(&mut self) -> Result<Vec<usize>, Stuck> {
        self.refresh_ways();
        let pending = self.pending();
        let crossings = self
            .ways
            .crossings(&pending, self.w.graph.space().num_positions());
        let mut scored: Vec<(f64, usize)> = Vec::new();
        for &o in &pending {
            let Some(cost) = self.ways.step_cost(o, &self.at, &self.goals, &crossings) else {
                continue;
            };
            let cost = cost + self.jitter();
            scored.push((cost, o));
        }
        let later = |o: usize| !self.urgent.contains(o);
        scored.sort_by(|a, b| {
            (later(a.1).cmp(&later(b.1)))
                .then(a.0.total_cmp(&b.0))
                .then(a.1.cmp(&b.1))
        });
        let mut order: Vec<usize> = scored
            .into_iter()
            .take(self.cfg.clear_tries)
            .map(|(_, o)| o)
            .collect();
        if self.lookahead <= 1 {
            return Ok(order);
        }
        let mut judged: Vec<(f64, usize)> = Vec::new();
        for &o in &order {
            if judged.len() == self.lookahead {
                break;
            }
            if self.limits.expired() {
                return Err(Stuck::Limit);
            }
            let mark = self.moves.len();
            if self.try_option(o) {
                let taken = (self.moves.len() - mark) as f64;
                self.refresh_ways();
                let left: f64 = self
                    .pending()
                    .iter()
                    .map(|&j| self.ways.get(j).map_or(UNREACHABLE_COST, |w| w.cost))
                    .sum();
                judged.push((taken + left, o));
            }
            self.undo_to(mark);
        }
        judged.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let first: Vec<usize> = judged.iter().map(|&(_, o)| o).collect();
        order.retain(|o| !first.contains(o));
        Ok(first.into_iter().chain(order).collect())
    }

    /// Moves `o` to its goal, clearing its current way first; `false` (the
    /// arrangement possibly half changed: undo it) when it cannot.
    pub fn try_option(&mut self, o: usize) -> bool {
        self.refresh_ways();
        let blockers = self
            .ways
            .get(o)
            .map(|w| w.blockers.clone())
            .unwrap_or_default();
        self.clear_and_place(o, blockers)
    }

    /// Parks the objects on `o`'s way, then moves `o` to its goal; `false`
    /// (with the arrangement half changed) when it cannot. Objects are parked
    /// clear of `o`'s exact path; when one cannot be, it is parked where `o`
    /// still finds another way, and the way is found again.
    fn clear_and_place(&mut self, o: usize, mut blockers: Vec<usize>) -> bool {
        let goal = self.goals[o];
        let mut rounds = ROUNDS_PER_BLOCKER * blockers.len() + SPARE_ROUNDS;
        // Where objects stand that could neither be parked nor leave the way.
        let mut fixed = PosSet::new();
        while !blockers.is_empty() {
            if rounds == 0 || self.limits.expired() {
                return false;
            }
            rounds -= 1;
            let mut occupied = held_by_others(&self.at, o);
            for &b in &blockers {
                occupied.remove(self.at[b]);
            }
            // The shortest path in the free space, which hugs the discs that
            // stay: what lies in it must move (a detour round polygons runs
            // through more of the free space and leaves fewer spots clear of
            // it). The straight segment when it keeps clear of them, which
            // needs no overlay of the whole free space.
            let space = self.w.graph.layer_of(self.at[o]);
            let mut sweep = Vec::new();
            let path = if space.shaped.is_some() {
                // A body's route, turns and all: what it sweeps is what the
                // parked objects must keep out of.
                match realize_bodies(&self.w.graph, self.at[o], goal, &occupied, None) {
                    Ok(route) => {
                        let layer = self.w.graph.layer_index(self.at[o]);
                        sweep = route_sweep(&self.w.graph, layer, &route);
                        route.points
                    }
                    Err(_) => return false,
                }
            } else {
                let others: Vec<_> = occupied.iter().map(|q| space.disc_at(q)).collect();
                let (from, to) = (space.centres[self.at[o]], space.centres[goal]);
                if space.segment_clear(from, to, others.iter().copied()) {
                    vec![from, to]
                } else {
                    match realize_in(space, self.at[o], goal, &occupied, &others) {
                        Ok(path) => path,
                        Err(_) => return false,
                    }
                }
            };
            let mut left = blockers.clone();
            loop {
                let before = left.len();
                left.retain(|&b| !self.park(b, o, &path, &sweep));
                if left.is_empty() || left.len() == before {
                    break;
                }
            }
            if left.is_empty() {
                break;
            }
            // Some object cannot leave the path: park one where `o` may go around.
            if !left.iter().any(|&b| self.park_off_way(b, o)) {
                // None of them can leave: a way round them all (on discs;
                // on tables of shapes that sent the runs on thin sticks
                // after spots for ever: none solved `thin_sticks` `0_20`).
                if self.w.graph.space().shaped.is_some() {
                    return false;
                }
                for &b in &left {
                    fixed.insert(self.at[b]);
                }
            }
            match find_way_avoiding(&self.w.graph, &self.at, &self.goals, o, &fixed) {
                Some(w) => blockers = w.blockers,
                None => return false,
            }
        }
        if !self.can_move(o, goal) {
            return false;
        }
        self.apply(o, goal);
        true
    }
}
