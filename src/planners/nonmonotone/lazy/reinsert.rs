//! Reinsertion: a plan improved as a whole, one object at a time (a
//! large-neighbourhood search).
//!
//! One object's moves are taken out of the plan and planned again around the
//! others' moves, which keep their order: the object may stand at any position
//! of the region graph (the instance's and every spot the run added) that no
//! other object overlaps, must stay out of the way of each of the others'
//! moves while it stands there, and moves whenever a walk joins where it is
//! and where it goes. The fewest moves that bring it from its start to its
//! goal that way are found exactly, by a sweep over the others' moves
//! (time) and the positions: between two of the others' moves, every free
//! position of one connected part of the free space is one move from the
//! cheapest position of that part. Its old moves are one such plan, so the
//! object never needs more moves than before; it often needs fewer, parked once
//! where it was parked twice, or not at all where it waited in vain.

use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::planners::dictionary::PathDictionary;
use crate::regions::{Interrupt, Parts, RegionGraph};

/// An object's moves in a plan: (object, target position), in order.
pub(super) type Moves = Vec<(usize, PositionId)>;

const UNREACHED: u32 = u32::MAX;
/// The others' moves between two questions to [`plan_around`]'s interrupt.
const INTERRUPT_TIMES: usize = 64;
/// How a position was reached at one time: by waiting from the time before,
/// or from the start.
const WAITED: u32 = u32::MAX - 1;

/// `moves` (a valid plan from `start`) with object `b`'s moves planned again
/// around the others' (see the module doc), when that takes `b` fewer moves
/// than now; `work` grows by the states looked at. `None` too when
/// `interrupt` says stop (see [`plan_around`]).
#[allow(clippy::too_many_arguments)]
pub(super) fn reinsert(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    goals: &[PositionId],
    moves: &[(usize, PositionId)],
    b: usize,
    work: &mut u64,
    interrupt: &dyn Interrupt,
) -> Option<Moves> {
    let others: Moves = moves.iter().copied().filter(|m| m.0 != b).collect();
    let now = moves.len() - others.len();
    if now == 0 {
        return None;
    }
    plan_around(
        graph,
        dict,
        start,
        goals,
        &others,
        b,
        &[],
        now,
        work,
        interrupt,
    )
}

/// The plan `others` (valid from `start` without object `b`) with the fewest
/// moves of `b` inserted that bring it from its start to its goal without
/// getting in the others' way, when that is fewer than `fewer_than`. The
/// objects of `absent` are left out altogether (they are planned later);
/// every other object stands at its start until its first move. `work` grows
/// by the states looked at. `None` when `interrupt` says stop, which it is
/// asked every [`INTERRUPT_TIMES`] of the others' moves (one insertion into a
/// plan of two thousand moves among a thousand objects takes about a
/// second).
#[allow(clippy::too_many_arguments)]
pub(super) fn plan_around(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    goals: &[PositionId],
    others: &[(usize, PositionId)],
    b: usize,
    absent: &[usize],
    fewer_than: usize,
    work: &mut u64,
    interrupt: &dyn Interrupt,
) -> Option<Moves> {
    let mut sweep = Sweep::new(graph, start, others, b, absent, goals[b], fewer_than);
    let first = start[b];
    if !sweep.free(0, first) {
        return None;
    }
    sweep.cost[0][first] = 0;
    sweep.how[0][first] = WAITED;
    for t in 0..=others.len() {
        if t % INTERRUPT_TIMES == 0 && interrupt.should_stop() {
            return None;
        }
        if t > 0 {
            sweep.hold(t);
            sweep.wait_through(dict, t, work);
        }
        if !sweep.move_within_parts(t, work) {
            return None;
        }
    }
    let end = sweep.cost[others.len()][sweep.goal];
    if end == UNREACHED || end as usize >= fewer_than {
        return None;
    }
    let mine = sweep.walk_back(dict);
    Some(interleave(others, b, &mine))
}

/// The sweep of one object's states over the others' moves (see the module
/// doc): at each time (before the others' move number `t`, and after the
/// last) the fewest moves of the object to stand at each position.
struct Sweep<'g> {
    graph: &'g RegionGraph,
    others: &'g [(usize, PositionId)],
    /// The object's goal.
    goal: PositionId,
    /// States that cannot end below this many moves are dropped.
    fewer_than: usize,
    /// What the others hold before each of their moves (and after the last).
    held: Vec<PosSet>,
    /// Where each of the others' moves starts from.
    from: Vec<PositionId>,
    /// `cost[t][p]`: fewest moves to stand at `p` at time `t`; `how[t][p]`:
    /// where that last move came from (or [`WAITED`]).
    cost: Vec<Vec<u32>>,
    how: Vec<Vec<u32>>,
    /// `passed[t][p]`: the state at `p` could have waited from time `t - 1`
    /// and was passed over; its check is made only if the plan comes through
    /// it.
    passed: Vec<Vec<bool>>,
    /// The regions each position covers, and how many held positions cover
    /// each region now (kept from one time to the next, as one object moves
    /// between them): a region is free when none does, without a set
    /// intersection per region and time.
    covers: Vec<Vec<u32>>,
    covered: Vec<u32>,
    /// The connected parts of the free regions at the current time.
    parts: Parts,
    /// The cheapest state found in each part at the current time.
    low: Vec<u32>,
}

impl<'g> Sweep<'g> {
    fn new(
        graph: &'g RegionGraph,
        start: &[PositionId],
        others: &'g [(usize, PositionId)],
        b: usize,
        absent: &[usize],
        goal: PositionId,
        fewer_than: usize,
    ) -> Self {
        let times = others.len();
        let positions = graph.space().num_positions();
        let mut at = start.to_vec();
        let present = |at: &[PositionId]| -> PosSet {
            at.iter()
                .enumerate()
                .filter(|&(j, _)| j != b && !absent.contains(&j))
                .map(|(_, &p)| p)
                .collect()
        };
        let mut held: Vec<PosSet> = Vec::with_capacity(times + 1);
        let mut from: Vec<PositionId> = Vec::with_capacity(times);
        for &(o, to) in others {
            held.push(present(&at));
            from.push(at[o]);
            at[o] = to;
        }
        held.push(present(&at));
        let mut covers: Vec<Vec<u32>> = vec![Vec::new(); positions];
        for (r, region) in graph.regions.iter().enumerate() {
            for q in region.interference.iter() {
                covers[q].push(r as u32);
            }
        }
        let mut covered = vec![0u32; graph.regions.len()];
        for q in held[0].iter() {
            for &r in &covers[q] {
                covered[r as usize] += 1;
            }
        }
        Sweep {
            graph,
            others,
            goal,
            fewer_than,
            held,
            from,
            cost: vec![vec![UNREACHED; positions]; times + 1],
            how: vec![vec![UNREACHED; positions]; times + 1],
            passed: vec![vec![false; positions]; times + 1],
            covers,
            covered,
            parts: Parts::new(graph.regions.len()),
            low: Vec::new(),
        }
    }

    /// Whether the object may stand at `p` at time `t`: no other holds or
    /// covers it.
    fn free(&self, t: usize, p: PositionId) -> bool {
        !self.held[t].contains(p)
            && self.graph.position_region[p].is_some_and(|r| {
                !self.graph.regions[r as usize]
                    .interference
                    .intersects(&self.held[t])
            })
    }

    /// Whether a state of `c` moves at `p` can still end below `fewer_than`:
    /// away from the goal, one move more is needed.
    fn worth(&self, c: u32, p: PositionId) -> bool {
        (c as usize).saturating_add(usize::from(p != self.goal)) < self.fewer_than
    }

    /// Whether the object standing at `p` keeps out of the way of the
    /// others' move number `t`: some walk of the mover avoids `p` and what the
    /// others hold (`moving`).
    fn stays(&self, dict: &mut PathDictionary, t: usize, p: PositionId, moving: &PosSet) -> bool {
        let to = self.others[t].1;
        p != to
            && !moving.contains(to)
            && dict.reachable(self.graph, self.from[t], to, &moving.with(p))
    }

    /// Time `t` begins: the region covers follow the others' move `t - 1`,
    /// and the parts are found again.
    fn hold(&mut self, t: usize) {
        let (before, now) = (&self.held[t - 1], &self.held[t]);
        for q in before.iter().filter(|&q| !now.contains(q)) {
            for &r in &self.covers[q] {
                self.covered[r as usize] -= 1;
            }
        }
        for q in now.iter().filter(|&q| !before.contains(q)) {
            for &r in &self.covers[q] {
                self.covered[r as usize] += 1;
            }
        }
    }

    /// The states that stand through the others' move number `t - 1`,
    /// cheapest first. A state no cheaper than one more than a state already
    /// kept in its part is passed over: the moves after give it that cost
    /// anyway (and when the plan comes through it, the walk back checks
    /// whether it could have waited, so that the plan is the one a check of
    /// every state gives). Where the object stands off one walk of the mover,
    /// that walk serves; elsewhere another is looked for.
    fn wait_through(&mut self, dict: &mut PathDictionary, t: usize, work: &mut u64) {
        self.parts.clear();
        self.low.clear();
        let (mover, to) = (self.from[t - 1], self.others[t - 1].1);
        let moving = self.held[t - 1].without(mover);
        let mut across: Option<Option<PosSet>> = None;
        let mut waiting: Vec<(u32, PositionId)> = self.cost[t - 1]
            .iter()
            .enumerate()
            .filter(|&(p, &c)| c != UNREACHED && self.free(t, p))
            .map(|(p, &c)| (c, p))
            .collect();
        waiting.sort_unstable();
        for (c, p) in waiting {
            let covered = &self.covered;
            let Some(part) = self.graph.position_region[p].and_then(|r| {
                self.parts
                    .label(self.graph, r as usize, |r| covered[r] == 0)
            }) else {
                continue;
            };
            let part = part as usize;
            if self.low.len() <= part {
                self.low.resize(part + 1, UNREACHED);
            }
            if self.low[part] != UNREACHED && self.low[part] < c {
                self.passed[t][p] = true;
                continue;
            }
            *work += 1;
            let clear = match across
                .get_or_insert_with(|| dict.whole_walk_set(self.graph, (mover, to), &moving))
            {
                Some(set) if !set.contains(p) => p != to && !moving.contains(to),
                _ => self.stays(dict, t - 1, p, &moving),
            };
            if clear {
                self.cost[t][p] = c;
                self.how[t][p] = WAITED;
                self.low[part] = self.low[part].min(c);
            }
        }
    }

    /// The states of time `t` move within their parts: to the goal when one
    /// move more stays below `fewer_than`, anywhere when two do (and when
    /// they may only go home, only while the goal is free). `false` when no
    /// state is left: the object cannot reach its goal any more.
    fn move_within_parts(&mut self, t: usize, work: &mut u64) -> bool {
        if t == 0 {
            self.parts.clear();
            self.low.clear();
        }
        let goal = self.goal;
        let (mut alive, mut roams) = (false, false);
        for p in 0..self.cost[t].len() {
            let c = self.cost[t][p];
            if c == UNREACHED {
                continue;
            }
            alive = true;
            if self.worth(c + 1, goal) {
                if let Some(r) = self.graph.position_region[p] {
                    let covered = &self.covered;
                    self.parts
                        .label(self.graph, r as usize, |r| covered[r] == 0);
                }
                roams |= c as usize + 2 < self.fewer_than;
            }
        }
        if !alive {
            return false;
        }
        if !roams && !self.free(t, goal) {
            return true;
        }
        let part_of =
            |p: PositionId| self.graph.position_region[p].and_then(|r| self.parts.of(r as usize));
        // The cheapest position of each part, before any move at this time.
        let mut best: Vec<Option<(u32, PositionId)>> = vec![None; self.parts.count()];
        for (p, &c) in self.cost[t].iter().enumerate() {
            if c != UNREACHED
                && self.worth(c + 1, goal)
                && let Some(part) = part_of(p)
            {
                let e = &mut best[part as usize];
                if e.is_none_or(|(bc, _)| c < bc) {
                    *e = Some((c, p));
                }
            }
        }
        let targets = if roams {
            0..self.cost[t].len()
        } else {
            goal..goal + 1
        };
        let mut reached: Vec<(PositionId, u32, PositionId)> = Vec::new();
        for q in targets {
            *work += 1;
            let Some((c, p)) = part_of(q).and_then(|part| best[part as usize]) else {
                continue;
            };
            if c + 1 < self.cost[t][q] && self.worth(c + 1, q) && self.free(t, q) {
                reached.push((q, c + 1, p));
            }
        }
        for (q, c, p) in reached {
            self.cost[t][q] = c;
            self.how[t][q] = p as u32;
        }
        true
    }

    /// The object's moves, each with the time it is made at: walked back
    /// from the goal at the end.
    fn walk_back(&self, dict: &mut PathDictionary) -> Vec<(usize, PositionId)> {
        let mut mine: Vec<(usize, PositionId)> = Vec::new();
        let (mut t, mut p) = (self.others.len(), self.goal);
        loop {
            match self.how[t][p] {
                WAITED if t == 0 => break,
                WAITED => t -= 1,
                // Waiting is preferred to a move of the same cost at this time.
                _ if self.passed[t][p]
                    && self.cost[t - 1][p] == self.cost[t][p]
                    && self.stays(dict, t - 1, p, &self.held[t - 1].without(self.from[t - 1])) =>
                {
                    t -= 1
                }
                q => {
                    mine.push((t, p));
                    p = q as usize;
                }
            }
        }
        mine.reverse();
        mine
    }
}

/// The plan `others` with object `b`'s moves `mine` (each with the number of
/// the others' moves made before it) inserted.
fn interleave(others: &[(usize, PositionId)], b: usize, mine: &[(usize, PositionId)]) -> Moves {
    let mut out = Moves::with_capacity(others.len() + mine.len());
    let mut k = 0;
    for (t, m) in others.iter().enumerate() {
        while k < mine.len() && mine[k].0 == t {
            out.push((b, mine[k].1));
            k += 1;
        }
        out.push(*m);
    }
    out.extend(mine[k..].iter().map(|&(_, q)| (b, q)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::planners::nonmonotone::lazy::shorten::replay_ok;
    use crate::regions::RegionSettings;

    /// Object 0 crosses a room too low to pass another disc in the middle;
    /// object 1 stands in its way, and so does its goal. The plan parks object 1
    /// twice (at two spots by the upper wall) before it goes home: once is
    /// enough.
    #[test]
    fn an_object_parked_twice_is_parked_once() {
        let inst = Instance::from_json(
            &serde_json::json!({
                "radius": 1.0, "workspace": {"width": 14.0, "height": 5.0},
                "starts": [[1.5, 2.5], [5.0, 2.5]], "goals": [[12.5, 2.5], [9.0, 2.5]],
                "buffers": [[7.0, 4.0], [3.0, 4.0]]})
            .to_string(),
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let mut dict = PathDictionary::default();
        let (start, goals): (Vec<PositionId>, Vec<PositionId>) = (vec![0, 1], vec![2, 3]);
        let (buffer_a, buffer_b) = (4, 5);
        let plan = vec![(1, buffer_a), (1, buffer_b), (0, 2), (1, 3)];
        assert!(replay_ok(&g, &mut dict, &start, &plan));
        let mut work = 0;
        let better = reinsert(&g, &mut dict, &start, &goals, &plan, 1, &mut work, &()).unwrap();
        assert!(replay_ok(&g, &mut dict, &start, &better), "{better:?}");
        assert_eq!(better.iter().filter(|m| m.0 == 1).count(), 2, "{better:?}");
        assert_eq!(better.iter().filter(|m| m.0 == 0).count(), 1);
        assert!(work > 0);
        // Nothing to gain for object 0, which moves once.
        assert_eq!(
            reinsert(&g, &mut dict, &start, &goals, &better, 0, &mut work, &()),
            None
        );
    }

    /// The fewest moves of `b` around `others`, by the plain sweep: at each
    /// time every reached position moves to every free position it is joined
    /// to, and each waits through the next move when the mover's walk avoids
    /// it; no parts, no pruning.
    fn fewest_plainly(
        w: &mut super::super::run::World,
        (start, goals): (&[PositionId], &[PositionId]),
        others: &[(usize, PositionId)],
        b: usize,
    ) -> Option<u32> {
        let (graph, dict) = (&w.graph, &mut w.dict);
        let n = graph.space().num_positions();
        let mut at = start.to_vec();
        let held = |at: &[PositionId]| crate::planners::held_by_others(at, b);
        let free = |h: &PosSet, p: PositionId| {
            !h.contains(p)
                && graph.position_region[p]
                    .is_some_and(|r| !graph.regions[r as usize].interference.intersects(h))
        };
        let mut cost = vec![None::<u32>; n];
        if free(&held(&at), start[b]) {
            cost[start[b]] = Some(0);
        }
        for t in 0..=others.len() {
            let h = held(&at);
            let before = cost.clone();
            for p in (0..n).filter(|&p| before[p].is_some()) {
                for q in (0..n).filter(|&q| q != p && free(&h, q)) {
                    if graph.connected(p, q, &h) {
                        let c = before[p].unwrap() + 1;
                        cost[q] = Some(cost[q].map_or(c, |old| old.min(c)));
                    }
                }
            }
            let Some(&(o, to)) = others.get(t) else { break };
            let mut after = at.clone();
            after[o] = to;
            let moving = h.without(at[o]);
            for (p, c) in cost.iter_mut().enumerate() {
                let stays = c.is_some()
                    && p != to
                    && free(&held(&after), p)
                    && dict.reachable(graph, at[o], to, &moving.with(p));
                if !stays {
                    *c = None;
                }
            }
            at = after;
        }
        cost[goals[b]]
    }

    /// On greedy plans of small random tables, the sweep finds for every
    /// object as few moves as the plain one, and its plan is valid.
    #[test]
    fn the_sweep_finds_the_fewest_moves_of_the_plain_sweep() {
        use super::super::run::{World, tests::generated, tests::greedy_run};
        let mut compared = 0;
        for seed in 0..6 {
            let (g, start, goals) = generated(7, 0.3, seed);
            let cfg = crate::planners::nonmonotone::lazy::Lazy::default();
            let limits = crate::planners::Limits::default();
            let mut w = World::new(&g);
            let mut run = greedy_run(&mut w, &cfg, &start, &goals, &limits);
            if run.run().is_err() {
                continue;
            }
            let plan = run.decisions();
            for b in 0..goals.len() {
                let others: Moves = plan.iter().copied().filter(|m| m.0 != b).collect();
                let plain = fewest_plainly(&mut w, (&start, &goals), &others, b);
                let mut work = 0;
                let swept = plan_around(
                    &w.graph,
                    &mut w.dict,
                    &start,
                    &goals,
                    &others,
                    b,
                    &[],
                    10,
                    &mut work,
                    &(),
                );
                let moves = swept
                    .as_ref()
                    .map(|p| p.iter().filter(|m| m.0 == b).count() as u32);
                assert_eq!(moves, plain, "seed {seed}, object {b}");
                if let Some(p) = swept {
                    assert!(replay_ok(&w.graph, &mut w.dict, &start, &p), "{p:?}");
                    compared += 1;
                }
            }
        }
        assert!(compared > 20, "only {compared} objects compared");
    }

    /// In a corridor one disc wide with a pocket, object 1 must wait in the
    /// pocket while object 0 passes: reinsertion keeps its two moves.
    #[test]
    fn a_needed_parking_stays() {
        let (_, g) = super::super::scenes::pocket_corridor();
        let mut dict = PathDictionary::default();
        let plan = vec![(1, 4), (0, 2), (1, 3)];
        let mut work = 0;
        assert_eq!(
            reinsert(&g, &mut dict, &[0, 1], &[2, 3], &plan, 1, &mut work, &()),
            None
        );
    }
}
