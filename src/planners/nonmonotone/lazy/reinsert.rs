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
use crate::regions::{Parts, RegionGraph};

/// An object's moves in a plan: (object, target position), in order.
pub(super) type Moves = Vec<(usize, PositionId)>;

const UNREACHED: u32 = u32::MAX;
/// How a position was reached at one time: by waiting from the time before,
/// or from the start.
const WAITED: u32 = u32::MAX - 1;

/// `moves` (a valid plan from `start`) with object `b`'s moves planned again
/// around the others' (see the module doc), when that takes `b` fewer moves
/// than now; `work` grows by the states looked at.
pub(super) fn reinsert(
    graph: &RegionGraph,
    dict: &mut PathDictionary,
    start: &[PositionId],
    goals: &[PositionId],
    moves: &[(usize, PositionId)],
    b: usize,
    work: &mut u64,
) -> Option<Moves> {
    let others: Moves = moves.iter().copied().filter(|m| m.0 != b).collect();
    let now = moves.len() - others.len();
    if now == 0 {
        return None;
    }
    plan_around(graph, dict, start, goals, &others, b, &[], now, work)
}

/// The plan `others` (valid from `start` without object `b`) with the fewest
/// moves of `b` inserted that bring it from its start to its goal without
/// getting in the others' way, when that is fewer than `fewer_than`. The
/// objects of `absent` are left out altogether (they are planned later);
/// every other object stands at its start until its first move. `work` grows
/// by the states looked at.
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
) -> Option<Moves> {
    let times = others.len();
    let positions = graph.space().num_positions();
    // What the others hold before each of their moves (and after the last),
    // and where each mover starts from.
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
    let free = |t: usize, p: PositionId| {
        !held[t].contains(p)
            && graph.position_region[p]
                .is_some_and(|r| !graph.regions[r as usize].interference.intersects(&held[t]))
    };
    // cost[t][p]: fewest moves of `b` to stand at `p` after the others' first
    // `t` moves; how[t][p]: where that last move came from (or WAITED).
    let mut cost = vec![vec![UNREACHED; positions]; times + 1];
    let mut how = vec![vec![UNREACHED; positions]; times + 1];
    // passed[t][p]: the state at `p` could have waited from time `t - 1` and
    // was passed over; its check is made only if the plan comes through it.
    let mut passed = vec![vec![false; positions]; times + 1];
    // Whether `b` standing at `p` keeps out of the way of the others' move
    // number `t`: some walk of the mover avoids `p` and what the others hold.
    let stays = |dict: &mut PathDictionary, t: usize, p: PositionId, moving: &PosSet| {
        let to = others[t].1;
        p != to && !moving.contains(to) && dict.reachable(graph, from[t], to, &moving.with(p))
    };
    let (first, goal) = (start[b], goals[b]);
    if !free(0, first) {
        return None;
    }
    cost[0][first] = 0;
    how[0][first] = WAITED;
    // A state is worth keeping only if it can still end below `fewer_than`:
    // away from the goal, one move more is needed.
    let worth =
        |c: u32, p: PositionId| (c as usize).saturating_add(usize::from(p != goal)) < fewer_than;
    // How many held positions cover each region, kept from one time to the
    // next (one object moves between them): a region is free when none does,
    // without a set intersection per region and time.
    let mut covers: Vec<Vec<u32>> = vec![Vec::new(); positions];
    for (r, region) in graph.regions.iter().enumerate() {
        for q in region.interference.iter() {
            covers[q].push(r as u32);
        }
    }
    let mut covered = vec![0u32; graph.regions.len()];
    let mut parts = Parts::new(graph.regions.len());
    for q in held[0].iter() {
        for &r in &covers[q] {
            covered[r as usize] += 1;
        }
    }
    // The cheapest state found in each part at the current time.
    let mut low: Vec<u32> = Vec::new();
    for t in 0..=times {
        parts.clear();
        low.clear();
        if t > 0 {
            for q in held[t - 1].iter().filter(|&q| !held[t].contains(q)) {
                for &r in &covers[q] {
                    covered[r as usize] -= 1;
                }
            }
            for q in held[t].iter().filter(|&q| !held[t - 1].contains(q)) {
                for &r in &covers[q] {
                    covered[r as usize] += 1;
                }
            }
            // Standing through the others' move number `t - 1`, cheapest
            // states first. A state no cheaper than one more than a state
            // already kept in its part is passed over: the moves below give
            // it that cost anyway (and when the plan comes through it, the
            // walk back checks whether it could have waited, so that the
            // plan is the one a check of every state gives). Where `b` stands
            // off one walk of the mover, that walk serves; elsewhere another
            // is looked for.
            let (mover, to) = (from[t - 1], others[t - 1].1);
            let moving = held[t - 1].without(mover);
            let mut across: Option<Option<PosSet>> = None;
            let mut waiting: Vec<(u32, PositionId)> = cost[t - 1]
                .iter()
                .enumerate()
                .filter(|&(p, &c)| c != UNREACHED && free(t, p))
                .map(|(p, &c)| (c, p))
                .collect();
            waiting.sort_unstable();
            for (c, p) in waiting {
                let Some(part) = graph.position_region[p]
                    .and_then(|r| parts.label(graph, r as usize, |r| covered[r] == 0))
                else {
                    continue;
                };
                let part = part as usize;
                if low.len() <= part {
                    low.resize(part + 1, UNREACHED);
                }
                if low[part] != UNREACHED && low[part] < c {
                    passed[t][p] = true;
                    continue;
                }
                *work += 1;
                let clear = match across
                    .get_or_insert_with(|| dict.whole_walk_set(graph, mover, to, &moving))
                {
                    Some(set) if !set.contains(p) => p != to && !moving.contains(to),
                    _ => stays(dict, t - 1, p, &moving),
                };
                if clear {
                    cost[t][p] = c;
                    how[t][p] = WAITED;
                    low[part] = low[part].min(c);
                }
            }
        }
        // States that may still move: to the goal when one move more stays
        // below `fewer_than`, anywhere when two do. With none alive, `b`
        // cannot reach its goal any more.
        let (mut alive, mut roams) = (false, false);
        for (p, &c) in cost[t].iter().enumerate() {
            if c == UNREACHED {
                continue;
            }
            alive = true;
            if worth(c + 1, goal) {
                if let Some(r) = graph.position_region[p] {
                    parts.label(graph, r as usize, |r| covered[r] == 0);
                }
                roams |= c as usize + 2 < fewer_than;
            }
        }
        if !alive {
            return None;
        }
        // The states move within their parts; when they may only go home,
        // only while the goal is free.
        if roams || free(t, goal) {
            let part_of =
                |p: PositionId| graph.position_region[p].and_then(|r| parts.of(r as usize));
            // The cheapest position of each part, before any move at this time.
            let mut best: Vec<Option<(u32, PositionId)>> = vec![None; parts.count()];
            for (p, &c) in cost[t].iter().enumerate() {
                if c != UNREACHED
                    && worth(c + 1, goal)
                    && let Some(part) = part_of(p)
                {
                    let e = &mut best[part as usize];
                    if e.is_none_or(|(bc, _)| c < bc) {
                        *e = Some((c, p));
                    }
                }
            }
            let targets = if roams { 0..positions } else { goal..goal + 1 };
            for q in targets {
                *work += 1;
                let Some((c, p)) = part_of(q).and_then(|part| best[part as usize]) else {
                    continue;
                };
                if c + 1 < cost[t][q] && worth(c + 1, q) && free(t, q) {
                    cost[t][q] = c + 1;
                    how[t][q] = p as u32;
                }
            }
        }
    }
    if cost[times][goal] == UNREACHED || cost[times][goal] as usize >= fewer_than {
        return None;
    }
    // Walk back from the goal at the end: `b`'s moves, each with the time it
    // is made at.
    let mut mine: Vec<(usize, PositionId)> = Vec::new();
    let (mut t, mut p) = (times, goal);
    loop {
        match how[t][p] {
            WAITED if t == 0 => break,
            WAITED => t -= 1,
            // Waiting is preferred to a move of the same cost at this time.
            _ if passed[t][p]
                && cost[t - 1][p] == cost[t][p]
                && stays(dict, t - 1, p, &held[t - 1].without(from[t - 1])) =>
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
    Some(out)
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
        let better = reinsert(&g, &mut dict, &start, &goals, &plan, 1, &mut work).unwrap();
        assert!(replay_ok(&g, &mut dict, &start, &better), "{better:?}");
        assert_eq!(better.iter().filter(|m| m.0 == 1).count(), 2, "{better:?}");
        assert_eq!(better.iter().filter(|m| m.0 == 0).count(), 1);
        assert!(work > 0);
        // Nothing to gain for object 0, which moves once.
        assert_eq!(
            reinsert(&g, &mut dict, &start, &goals, &better, 0, &mut work),
            None
        );
    }

    /// The fewest moves of `b` around `others`, by the plain sweep: at each
    /// time every reached position moves to every free position it is joined
    /// to, and each waits through the next move when the mover's walk avoids
    /// it; no parts, no pruning.
    fn fewest_plainly(
        graph: &RegionGraph,
        dict: &mut PathDictionary,
        start: &[PositionId],
        goals: &[PositionId],
        others: &[(usize, PositionId)],
        b: usize,
    ) -> Option<u32> {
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
        use super::super::run::{Run, World, tests::generated, tests::greedy};
        let mut compared = 0;
        for seed in 0..6 {
            let (g, start, goals) = generated(7, 0.3, seed);
            let cfg = crate::planners::nonmonotone::lazy::Lazy::default();
            let limits = crate::planners::Limits::default();
            let mut w = World::new(&g);
            let mut run = Run::new(
                &mut w,
                &cfg,
                start.clone(),
                goals.clone(),
                greedy(),
                &limits,
            );
            if run.run().is_err() {
                continue;
            }
            let plan = run.decisions();
            for b in 0..goals.len() {
                let others: Moves = plan.iter().copied().filter(|m| m.0 != b).collect();
                let plain = fewest_plainly(&w.graph, &mut w.dict, &start, &goals, &others, b);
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
            reinsert(&g, &mut dict, &[0, 1], &[2, 3], &plan, 1, &mut work),
            None
        );
    }
}
