//! The search engine shared by DFS_DP and EDFS_DP (paper Sec. V): depth-first
//! search over the sets of moves already made, each set visited once.
//!
//! A [`Schedule`] lists the moves every object must make, in order per object:
//! DFS_DP has one move per object that is not at its goal (current position to
//! goal); EDFS_DP splits one object's move in two through a buffer (a
//! *perturbation* `P(o, b)`: current -> b, then b -> goal, in that order), and the
//! same engine takes any number of such splits. Moves of different objects may
//! interleave in any order; the search finds one order in which every move has a
//! walk on the region graph avoiding the positions occupied at that time.
//!
//! Complete (Proposition 1 of the paper, extended to split moves): it answers
//! `Solved` with an order, or `NotMonotone` once every accessible set of moves has
//! been expanded, meaning no order of *these* moves works.

use crate::bitset::{BitSet, ObjSet, PosSet};
use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::Limits;
use crate::planners::paths::PathDictionary;
use crate::regions::RegionGraph;
use rustc_hash::FxHashSet;

/// A set of move indices (at most [`MAX_MOVES`]).
pub type MoveSet = BitSet<4>;

/// Most moves one schedule may hold.
pub const MAX_MOVES: usize = 256;

/// One transfer of one object between two positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Move {
    /// The object.
    pub object: usize,
    /// Where it stands before the move.
    pub from: PositionId,
    /// Where it is put.
    pub to: PositionId,
}

/// The moves to order, with the objects that stay where they are.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// Number of objects.
    pub n: usize,
    /// The arrangement at the root: position id of every object.
    pub initial: Vec<PositionId>,
    /// The moves; the moves of one object appear in the order they must happen.
    pub moves: Vec<Move>,
    /// For each move, the move of the same object that must come just before it.
    pub prev: Vec<Option<usize>>,
    /// For each move, whether it is its object's last.
    pub last: Vec<bool>,
    /// Positions held by objects that make no move.
    pub fixed: PosSet,
}

impl Schedule {
    /// The monotone schedule from arrangement `at` to `goals`: every object not at
    /// its goal moves once, straight there; `immobile` objects never move.
    pub fn monotone(at: &[PositionId], goals: &[PositionId], immobile: &ObjSet) -> Self {
        Self::with_visits(at, goals, immobile, &[])
    }

    /// The schedule where, in addition, object `o` visits the buffers `bs` (in
    /// order) on its way from `at[o]` to its goal, for each `(o, bs)` in `visits`.
    /// An object at its goal that is given visits leaves it and comes back.
    ///
    /// # Panics
    /// If the schedule would exceed [`MAX_MOVES`] moves (callers bound the object
    /// count by `MAX_OBJECTS`, which leaves room for 56 visits).
    pub fn with_visits(
        at: &[PositionId],
        goals: &[PositionId],
        immobile: &ObjSet,
        visits: &[(usize, Vec<PositionId>)],
    ) -> Self {
        let n = at.len();
        let mut s = Schedule {
            n,
            initial: at.to_vec(),
            moves: Vec::new(),
            prev: Vec::new(),
            last: Vec::new(),
            fixed: PosSet::EMPTY,
        };
        for o in 0..n {
            let stops: Vec<PositionId> = visits
                .iter()
                .filter(|(v, _)| *v == o)
                .flat_map(|(_, bs)| bs.iter().copied())
                .collect();
            if immobile.contains(o) || (at[o] == goals[o] && stops.is_empty()) {
                s.fixed.insert(at[o]);
                continue;
            }
            let mut here = at[o];
            let mut prev = None;
            for &to in stops.iter().chain(std::iter::once(&goals[o])) {
                let k = s.moves.len();
                s.moves.push(Move {
                    object: o,
                    from: here,
                    to,
                });
                s.prev.push(prev);
                s.last.push(false);
                prev = Some(k);
                here = to;
            }
            *s.last.last_mut().unwrap() = true;
        }
        assert!(
            s.moves.len() <= MAX_MOVES,
            "schedule exceeds {MAX_MOVES} moves"
        );
        s
    }

    /// Every move: the state where the schedule is complete.
    pub fn all(&self) -> MoveSet {
        MoveSet::first_n(self.moves.len())
    }

    /// Position of every object once the moves in `done` are made.
    pub fn arrangement(&self, done: &MoveSet) -> Vec<PositionId> {
        let mut at = self.initial.clone();
        for k in done.iter() {
            // Later moves of an object overwrite earlier ones: ids are in order.
            at[self.moves[k].object] = self.moves[k].to;
        }
        at
    }

    /// Positions occupied once the moves in `done` are made.
    pub fn occupied(&self, done: &MoveSet) -> PosSet {
        self.arrangement(done).into_iter().collect()
    }

    /// Whether move `k` may be made next: not made, its predecessor made.
    pub fn ready(&self, done: &MoveSet, k: usize) -> bool {
        !done.contains(k) && self.prev[k].is_none_or(|p| done.contains(p))
    }
}

/// What one search found.
#[derive(Clone, Debug)]
pub struct SearchResult {
    /// `Solved`, `NotMonotone`, `Timeout` or `Exhausted` (node budget).
    pub status: Status,
    /// Move indices in the order they are made, when solved.
    pub order: Vec<usize>,
    /// Every accessible state found, in discovery order, with the index (in this
    /// list) of the state it was reached from and the move that reached it. The
    /// first entry is the root, its own parent.
    pub tree: Vec<(MoveSet, u32, u16)>,
    /// States proved dead by the precedence analysis.
    pub pruned: u64,
}

/// Necessary orderings among pending moves in a state.
///
/// Only objects with exactly one pending move take part (the others are left out
/// of the analysis, which only removes obstacles and so keeps every conclusion
/// sound). With `base` the positions surely occupied from now on (objects with no
/// pending move), object `i` must wait for `j` when no walk of `i` avoids `base`
/// and `j`'s current position, and must go before `j` when no walk of `i` avoids
/// `base` and `j`'s target. These orders hold in every completion: a cycle among
/// them, or an object that cannot move even with its predecessors gone and its
/// successors not yet placed, proves the state dead.
pub struct Precedence;

impl Precedence {
    /// `None` when the state `done` has no completion (proved); otherwise the moves
    /// worth trying next: single moves with no predecessor, and the next move of
    /// every object with several moves left.
    pub fn analyse(
        graph: &RegionGraph,
        sched: &Schedule,
        done: &MoveSet,
        dict: &mut PathDictionary,
    ) -> Option<Vec<usize>> {
        let n = sched.n;
        let mut pending = vec![0u8; n];
        let mut next_move = vec![usize::MAX; n];
        for (k, m) in sched.moves.iter().enumerate() {
            if !done.contains(k) {
                pending[m.object] = pending[m.object].saturating_add(1);
                if next_move[m.object] == usize::MAX {
                    next_move[m.object] = k;
                }
            }
        }
        let at = sched.arrangement(done);
        let mut base = sched.fixed;
        for o in 0..n {
            if pending[o] == 0 {
                base.insert(at[o]);
            }
        }
        let single: Vec<usize> = (0..n).filter(|&o| pending[o] == 1).collect();
        let target = |o: usize| sched.moves[next_move[o]].to;
        let mut reach =
            |i: usize, forbidden: PosSet| dict.reachable(graph, at[i], target(i), forbidden);
        let mut before = vec![ObjSet::EMPTY; n];
        for &i in &single {
            if !reach(i, base) {
                return None;
            }
        }
        for &i in &single {
            for &j in &single {
                if i == j {
                    continue;
                }
                if !reach(i, base.with(at[j])) {
                    before[i].insert(j);
                }
                if !reach(i, base.with(target(j))) {
                    before[j].insert(i);
                }
            }
        }
        // Transitive closure (Warshall on bit sets) and cycle check.
        for &k in &single {
            let bk = before[k];
            for &i in &single {
                if before[i].contains(k) {
                    before[i] = before[i].union(&bk);
                }
            }
        }
        if single.iter().any(|&i| before[i].contains(i)) {
            return None;
        }
        // Strong test: when i moves, its predecessors sit on their targets and its
        // successors where they are now.
        for &i in &single {
            let mut forbidden = base;
            for &j in &single {
                if before[i].contains(j) {
                    forbidden.insert(target(j));
                } else if before[j].contains(i) {
                    forbidden.insert(at[j]);
                }
            }
            if !reach(i, forbidden) {
                return None;
            }
        }
        // Objects that others wait for first: they open the most of the search.
        let waiting = |o: usize| single.iter().filter(|&&i| before[i].contains(o)).count();
        let mut out: Vec<(usize, usize)> = (0..n)
            .filter(|&o| pending[o] > 1 || (pending[o] == 1 && before[o].is_empty()))
            .map(|o| (usize::MAX - waiting(o), next_move[o]))
            .collect();
        out.sort_unstable();
        Some(out.into_iter().map(|(_, k)| k).collect())
    }
}

struct Frame {
    state: MoveSet,
    index: u32,
    occupied: PosSet,
    candidates: Vec<usize>,
    next: usize,
}

/// Depth-first search from the state `start` (moves already made) to the state
/// where every move of the schedule is made. `prune` enables [`Precedence`].
pub fn search(
    graph: &RegionGraph,
    sched: &Schedule,
    start: MoveSet,
    dict: &mut PathDictionary,
    limits: &Limits,
    prune: bool,
) -> SearchResult {
    let all = sched.all();
    let mut seen: FxHashSet<MoveSet> = Default::default();
    seen.insert(start);
    let mut res = SearchResult {
        status: Status::NotMonotone,
        order: Vec::new(),
        tree: vec![(start, 0, u16::MAX)],
        pruned: 0,
    };
    if start == all {
        res.status = Status::Solved;
        return res;
    }
    let mut pruned = 0u64;
    let mut candidates = |state: &MoveSet, dict: &mut PathDictionary| -> Vec<usize> {
        if prune {
            Precedence::analyse(graph, sched, state, dict).unwrap_or_else(|| {
                pruned += 1;
                Vec::new()
            })
        } else {
            (0..sched.moves.len())
                .filter(|&k| sched.ready(state, k))
                .collect()
        }
    };
    let first = candidates(&start, dict);
    let mut stack = vec![Frame {
        state: start,
        index: 0,
        occupied: sched.occupied(&start),
        candidates: first,
        next: 0,
    }];
    let mut steps: u64 = 0;
    while let Some(top) = stack.last_mut() {
        steps += 1;
        if steps.is_multiple_of(16) && limits.expired() {
            res.status = Status::Timeout;
            break;
        }
        if limits.max_nodes.is_some_and(|m| seen.len() as u64 > m) {
            res.status = Status::Exhausted;
            break;
        }
        if top.next >= top.candidates.len() {
            stack.pop();
            continue;
        }
        let k = top.candidates[top.next];
        top.next += 1;
        let new = top.state.with(k);
        if seen.contains(&new) {
            continue;
        }
        let m = sched.moves[k];
        let forbidden = top.occupied.without(m.from);
        if forbidden.contains(m.to) || !dict.reachable(graph, m.from, m.to, forbidden) {
            continue;
        }
        seen.insert(new);
        let index = res.tree.len() as u32;
        res.tree.push((new, top.index, k as u16));
        let occupied = forbidden.with(m.to);
        if new == all {
            res.order = stack
                .iter()
                .skip(1)
                .map(|f| res.tree[f.index as usize].2 as usize)
                .collect();
            res.order.push(k);
            res.status = Status::Solved;
            break;
        }
        let next = candidates(&new, dict);
        stack.push(Frame {
            state: new,
            index,
            occupied,
            candidates: next,
            next: 0,
        });
    }
    res.pruned = pruned;
    res
}
