//! One budget's depth-first search of the exhaustive search, with its cuts.

use super::cuts::disjoint_cycles;
use super::{Guide, Key, Memo, mix};
use crate::bitset::{ObjSet, PosSet};
use crate::instance::PositionId;
use crate::planners::Limits;
use crate::planners::monotone::dfs_dp::precedence::{self, Analysis, Detour};
use crate::planners::monotone::dfs_dp::schedule::{MoveSet, Schedule};
use crate::planners::nonmonotone::Problem;

/// How often (in nodes) the deadline is read: each node may run a precedence
/// analysis, so this is well under a millisecond.
const CLOCK_STRIDE: u64 = 64;

/// Budgets up to which the parking objects are restricted to those that could
/// rescue the necessary orderings ([`precedence::detours`]): its cost grows
/// steeply with the budget, and arrangements with more left are few.
const DETOUR_BUDGET: u32 = 2;

pub(super) enum Step {
    Found,
    Failed,
    Stopped,
}

/// What [`Search::extra_needed`] proves about an arrangement.
struct Needed {
    /// At least this many extra actions.
    extra: u32,
    /// The objects of the disjoint cycles counted: each cycle's extra action
    /// is one of its objects'.
    cycle_members: ObjSet,
    /// Objects at their goals that must leave and come back.
    stepping_aside: ObjSet,
}

impl Needed {
    /// Nothing proved.
    fn none() -> Needed {
        Needed {
            extra: 0,
            cycle_members: ObjSet::new(),
            stepping_aside: ObjSet::new(),
        }
    }

    /// An arrangement from which some object can never get home.
    fn unreachable() -> Needed {
        Needed {
            extra: u32::MAX,
            cycle_members: ObjSet::new(),
            stepping_aside: ObjSet::new(),
        }
    }
}

pub(super) struct Search<'p, 'a> {
    pub(super) prob: &'p mut Problem<'a>,
    pub(super) limits: &'p Limits,
    /// What is proved so far, this search's and earlier ones'.
    pub(super) memo: &'p mut Memo,
    pub(super) path: Vec<(usize, PositionId)>,
    pub(super) nodes: u64,
    /// For each object, the positions whose disc overlaps its goal: while
    /// another object stands on one, it cannot go home.
    pub(super) blocks: Vec<PosSet>,
    /// Whether the bounds and rules that cut the search apply (the plain
    /// deepening, with only the precedence analysis of DFS_DP at no budget,
    /// is what the tests compare the cut search with).
    pub(super) pruned: bool,
    /// The current restart's order of the objects (`None`: by index).
    pub(super) shuffle: Option<u64>,
    /// Nodes after which the current restart gives up.
    pub(super) stop_at: u64,
    /// The order plans found before suggest for parking moves.
    pub(super) guide: Option<&'p Guide>,
}

impl Search<'_, '_> {
    /// `objects` in the current restart's order (as they are in the first).
    fn in_restart_order(&self, mut objects: Vec<usize>) -> Vec<usize> {
        if let Some(seed) = self.shuffle {
            objects.sort_by_key(|&o| mix(seed, o));
        }
        objects
    }

    pub(super) fn run(&mut self, at: &mut Vec<PositionId>, budget: u32) -> Step {
        let key: Key = at.iter().map(|&p| p as u32).collect();
        if self.memo.failed.get(&key).is_some_and(|&b| b >= budget) {
            return Step::Failed;
        }
        self.nodes += 1;
        if self.nodes.is_multiple_of(CLOCK_STRIDE) {
            self.prob.progress.set_nodes(self.nodes);
            if self.limits.expired() {
                return Step::Stopped;
            }
        }
        if self.nodes > self.stop_at || self.limits.max_nodes.is_some_and(|m| self.nodes > m) {
            return Step::Stopped;
        }
        let pending = self.in_restart_order(self.prob.pending(at));
        if pending.is_empty() {
            return Step::Found;
        }
        let needed = if self.pruned {
            self.extra_needed(at, &pending)
        } else {
            Needed::none()
        };
        if needed.extra > budget {
            self.memo.failed.insert(key, budget);
            return Step::Failed;
        }
        // Goal moves (free), then parking moves (one extra each), then taking an
        // object off its goal (two extra). With no budget left, only the moves
        // the precedence analysis leaves first: every other pending object
        // must wait for one of them.
        let homeward = if budget == 0 {
            let sched = Schedule::monotone(at, &self.prob.goals, &ObjSet::new());
            let graph = &self.prob.bg.graph;
            let dict = &mut self.prob.dict;
            match precedence::analyse(graph, &sched, &MoveSet::new(), dict, self.limits) {
                Analysis::Dead => {
                    self.memo.failed.insert(key, budget);
                    return Step::Failed;
                }
                Analysis::Stopped => return Step::Stopped,
                Analysis::Order(_) if !self.pruned => pending.clone(),
                Analysis::Order(first) => {
                    self.in_restart_order(first.iter().map(|&k| sched.moves[k].object).collect())
                }
            }
        } else {
            pending.clone()
        };
        for &o in &homeward {
            let g = self.prob.goals[o];
            if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, g, budget) {
                return s;
            }
        }
        // When the bound is tight, every extra action of a plan is the one of a
        // cycle (by one of its objects) or an object at its goal stepping
        // aside: no other object may move elsewhere than home.
        let tight = self.pruned && needed.extra == budget;
        let mut may_park: Option<ObjSet> = tight.then(|| needed.cycle_members.clone());
        if (1..=DETOUR_BUDGET).contains(&budget) && self.pruned {
            // Parking costs one, taking an object off its goal two: a plan
            // that parks within this budget leaves the objects at their goals
            // where they are, and the necessary orderings of the monotone rest
            // say which objects could make the stops. With one extra action
            // left, nothing else is possible.
            let sched = Schedule::monotone(at, &self.prob.goals, &ObjSet::new());
            let graph = &self.prob.bg.graph;
            let k = budget as usize;
            let dict = &mut self.prob.dict;
            match precedence::detours(graph, &sched, &MoveSet::new(), dict, k, self.limits) {
                Detour::Dead if budget == 1 => {
                    self.memo.failed.insert(key, budget);
                    return Step::Failed;
                }
                Detour::Dead => may_park = Some(ObjSet::new()),
                Detour::Any => {}
                Detour::Only(rescuers) => {
                    may_park = Some(match may_park {
                        Some(m) => m.iter().filter(|&o| rescuers.contains(o)).collect(),
                        None => rescuers,
                    });
                }
            }
        }
        if budget >= 1 {
            let guide = self.guide;
            let mut parkers = pending.clone();
            if let Some(g) = guide {
                parkers.sort_by_key(|&o| std::cmp::Reverse(g.parks(o)));
            }
            for &o in &parkers {
                if may_park.as_ref().is_some_and(|m| !m.contains(o)) {
                    continue;
                }
                let mut spots = self.prob.bg.all_candidates(at, &self.prob.goals, o);
                if let Some(g) = guide {
                    spots.sort_by_key(|&p| !g.spots.contains(p));
                }
                for p in spots {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 1) {
                        return s;
                    }
                }
            }
        }
        if budget >= 2 {
            for o in self.in_restart_order(self.prob.at_goal(at)) {
                if tight && !needed.stepping_aside.contains(o) {
                    continue;
                }
                for p in self.prob.bg.all_candidates(at, &self.prob.goals, o) {
                    if let s @ (Step::Found | Step::Stopped) = self.try_move(at, o, p, budget - 2) {
                        return s;
                    }
                }
            }
        }
        self.memo.failed.insert(key, budget);
        Step::Failed
    }

    /// A lower bound on the extra actions any plan (of the search's moves)
    /// needs from `at`, with the same arguments as the in-plane lower bound,
    /// on the search's own graph: the disjoint cycles of waiting among the
    /// `pending` objects (`i` waits for `j` when `j` stands on a position that
    /// overlaps `i`'s goal or that every walk of `i` home crosses, or when
    /// every walk of `j` home crosses `i`'s goal), and two for each object at
    /// its goal that every walk home of a pending object crosses (it leaves
    /// and comes back). `u32::MAX` when a pending object has no walk home.
    fn extra_needed(&mut self, at: &[PositionId], pending: &[usize]) -> Needed {
        let mut crossed: Vec<&PosSet> = Vec::with_capacity(pending.len());
        for &i in pending {
            self.crossed_sets(at[i], i);
        }
        for &i in pending {
            match &self.memo.crossed[&(at[i] as u32, i as u32)] {
                Some(set) => crossed.push(set),
                None => return Needed::unreachable(),
            }
        }
        let goals = &self.prob.goals;
        let blocks = &self.blocks;
        // `waiting[i]`: the objects `i` waits for.
        let mut waiting = vec![ObjSet::new(); at.len()];
        for (a, &i) in pending.iter().enumerate() {
            for (b, &j) in pending.iter().enumerate() {
                if i != j
                    && (blocks[i].contains(at[j])
                        || crossed[a].contains(at[j])
                        || crossed[b].contains(goals[i]))
                {
                    waiting[i].insert(j);
                }
            }
        }
        let cycles = disjoint_cycles(pending, |i, j| waiting[i].contains(j));
        let stepping_aside: ObjSet = (0..at.len())
            .filter(|&j| at[j] == goals[j] && crossed.iter().any(|c| c.contains(at[j])))
            .collect();
        Needed {
            extra: (cycles.len() + 2 * stepping_aside.len()) as u32,
            cycle_members: cycles.into_iter().flatten().collect(),
            stepping_aside,
        }
    }

    /// Fills `crossed` for object `i` standing on `p`: the positions (other
    /// than `p` and the goal) that no walk of the graph from `p` to `i`'s goal
    /// avoids. Only the positions of one walk can be on all of them.
    fn crossed_sets(&mut self, p: PositionId, i: usize) {
        let key = (p as u32, i as u32);
        if self.memo.crossed.contains_key(&key) {
            return;
        }
        let graph = &self.prob.bg.graph;
        let g = self.prob.goals[i];
        let dict = &mut self.prob.dict;
        let set = dict.walk_set(graph, p, g, &PosSet::new()).map(|walk| {
            walk.iter()
                .filter(|&q| q != p && q != g && !dict.reachable(graph, p, g, &PosSet::single(q)))
                .collect()
        });
        self.memo.crossed.insert(key, set);
    }

    fn try_move(
        &mut self,
        at: &mut Vec<PositionId>,
        o: usize,
        to: PositionId,
        budget: u32,
    ) -> Step {
        if !self.prob.can_move(at, o, to) {
            return Step::Failed;
        }
        let was = at[o];
        at[o] = to;
        self.path.push((o, to));
        let s = self.run(at, budget);
        if !matches!(s, Step::Found) {
            self.path.pop();
        }
        at[o] = was;
        s
    }
}
