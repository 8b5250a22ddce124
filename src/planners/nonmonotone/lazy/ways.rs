//! Ways: the walk by which an object would go home now, and what bringing it
//! home costs.
//!
//! An object's *way* is the walk on the region graph from where it stands to
//! its goal whose interference set weighs least, each position weighed by what
//! clearing it costs: an object not at its goal must move anyway (one action),
//! one at its goal must leave and come back (two), and a free goal of another
//! object a little, so that ways keep off the places objects will stand on.
//! Ways are kept between steps and found again only when a position on them
//! changes or a new spot covers one of their regions.

use crate::bitset::PosSet;
use crate::instance::{PositionId, goal_object};
use crate::planners::Limits;
use crate::regions::{RegionGraph, RegionId, SparseInterference};
use rustc_hash::FxHashSet;

/// Weight of one action in a way's position weights: a finer unit than the
/// action, so that a free goal can cost less than any object.
const WEIGHT_PER_ACTION: u64 = 4;
/// An object not at its goal on the way: it must move anyway (one action).
const PENDING_WEIGHT: u64 = WEIGHT_PER_ACTION;
/// An object at its goal on the way: it must leave and come back (two actions).
const AT_GOAL_WEIGHT: u64 = 2 * WEIGHT_PER_ACTION;
/// A free goal of another object on the way: a quarter of an action, so that
/// ways keep off the places objects will stand on when they can.
const FREE_GOAL_WEIGHT: u64 = 1;
/// Cost of a step, in actions, per other object whose way crosses the mover's
/// goal (the mover will stand in that way) ...
const CONFLICT_COST: f64 = 1.5;
/// ... and gain per other way crossing where the mover stands now (it frees it).
const FREEING_GAIN: f64 = 0.5;
/// Ways found in one refresh from which their walks read the interference
/// sets as lists made for it ([`SparseInterference`]: the same walks; making
/// the lists costs about what one walk search does).
const SPARSE_FINDS: usize = 4;

/// An object's preferred way to its goal from where it stands, and the
/// objects on it.
#[derive(Clone, Debug)]
pub(super) struct Way {
    /// The walk's regions.
    pub regions: Vec<RegionId>,
    /// The walk's interference set.
    pub interference: PosSet,
    /// The other objects standing on positions of the walk.
    pub blockers: Vec<usize>,
    /// Actions the blockers cost: one per blocker not at its goal, two per
    /// blocker at its goal.
    pub cost: f64,
}

/// Object `o`'s way to its goal in arrangement `at`: the walk that crosses the
/// fewest objects, weighted by what moving each costs, and those objects;
/// `None` when no walk exists even through the other objects.
pub(super) fn find_way(
    graph: &RegionGraph,
    at: &[PositionId],
    goals: &[PositionId],
    o: usize,
) -> Option<Way> {
    find_way_avoiding(graph, at, goals, o, &PosSet::new())
}

/// [`find_way`] among the walks that overlap no `forbidden` position (where
/// objects stand that cannot be moved out of the way).
pub(super) fn find_way_avoiding(
    graph: &RegionGraph,
    at: &[PositionId],
    goals: &[PositionId],
    o: usize,
    forbidden: &PosSet,
) -> Option<Way> {
    Weights::new(graph, at, goals).find(graph, o, forbidden)
}

/// What clearing each position costs each object (see the module doc), for
/// one arrangement.
struct Weights<'a> {
    at: &'a [PositionId],
    goals: &'a [PositionId],
    /// The object standing on each position (`usize::MAX`: none).
    holder: Vec<usize>,
}

impl<'a> Weights<'a> {
    fn new(graph: &RegionGraph, at: &'a [PositionId], goals: &'a [PositionId]) -> Self {
        let mut holder = vec![usize::MAX; graph.space().num_positions()];
        for (j, &p) in at.iter().enumerate() {
            holder[p] = j;
        }
        Weights { at, goals, holder }
    }

    fn held_by(&self, q: PositionId) -> Option<usize> {
        Some(self.holder[q]).filter(|&j| j != usize::MAX)
    }

    /// What position `q` weighs in object `o`'s way.
    fn of(&self, o: usize, q: PositionId) -> u64 {
        let n = self.at.len();
        match self.held_by(q) {
            Some(j) if j == o => 0,
            Some(j) if self.at[j] == self.goals[j] => AT_GOAL_WEIGHT,
            Some(_) => PENDING_WEIGHT,
            None if goal_object(n, q).is_some_and(|j| j != o && self.at[j] != q) => {
                FREE_GOAL_WEIGHT
            }
            None => 0,
        }
    }

    /// Object `o`'s way avoiding `forbidden` (see [`find_way_avoiding`]).
    fn find(&self, graph: &RegionGraph, o: usize, forbidden: &PosSet) -> Option<Way> {
        self.find_with(graph, None, o, forbidden)
    }

    /// [`Weights::find`], the walk reading `sparse` when given (made from
    /// `graph` as it is).
    fn find_with(
        &self,
        graph: &RegionGraph,
        sparse: Option<&SparseInterference>,
        o: usize,
        forbidden: &PosSet,
    ) -> Option<Way> {
        let (from, to) = (self.at[o], self.goals[o]);
        let weight = |q| self.of(o, q);
        let w = match sparse {
            Some(s) => graph.min_weight_walk_sparse(s, from, to, forbidden, &weight),
            None => graph.min_weight_walk(from, to, forbidden, &weight),
        }?;
        Some(self.way(o, w.regions, w.interference))
    }

    /// Object `o`'s way along `regions`, whose interference set is
    /// `interference`: the objects standing on it and what parking them
    /// costs.
    fn way(&self, o: usize, regions: Vec<RegionId>, interference: PosSet) -> Way {
        let blockers: Vec<usize> = interference
            .iter()
            .filter_map(|q| self.held_by(q))
            .filter(|&j| j != o)
            .collect();
        let cost = blockers
            .iter()
            .map(|&j| self.of(o, self.at[j]) as f64 / WEIGHT_PER_ACTION as f64)
            .sum();
        Way {
            regions,
            interference,
            blockers,
            cost,
        }
    }
}

/// Every object's way, kept until a change may have made it wrong.
#[derive(Clone, Debug)]
pub(super) struct Ways {
    ways: Vec<Option<Way>>,
    /// Positions taken since the ways were brought up to date: a way that
    /// crosses one may no longer be the cheapest.
    dirty: PosSet,
    /// Positions left since then: a way through one only got cheaper, by
    /// at least as much as any other walk (the walks that do not cross it
    /// cost what they did), and stays; its blockers and cost are found again.
    freed: PosSet,
    /// Whether left positions go to `freed` (discs) or, as taken ones, to
    /// `dirty` (tables of shapes: there the ways kept led the runs astray,
    /// `thin_sticks` `0_20` had no plan within 400 nodes, 52 actions with
    /// every way found again).
    keep_cheaper: bool,
    /// Regions a new spot covers since the ways were brought up to date.
    covered: Vec<RegionId>,
}

impl Ways {
    /// No way known yet for any of `n` objects; `keep_cheaper`: whether a
    /// way through a position left since stays (see [`Ways::moved`]).
    pub fn new(n: usize, keep_cheaper: bool) -> Self {
        Ways {
            ways: vec![None; n],
            dirty: PosSet::new(),
            freed: PosSet::new(),
            keep_cheaper,
            covered: Vec::new(),
        }
    }

    /// Object `o`'s way as last brought up to date (see [`Ways::refresh`]).
    pub fn get(&self, o: usize) -> Option<&Way> {
        self.ways[o].as_ref()
    }

    /// Notes that `o` moved from `from` to `to`.
    pub fn moved(&mut self, o: usize, from: PositionId, to: PositionId) {
        self.free(from);
        self.dirty.insert(to);
        self.ways[o] = None;
    }

    /// Notes that `o`'s way must be found again (it moved, possibly back).
    pub fn forget(&mut self, o: usize) {
        self.ways[o] = None;
    }

    /// Forgets every way and every change noted (the graph they were found
    /// on was replaced).
    pub fn forget_all(&mut self) {
        *self = Ways::new(self.ways.len(), self.keep_cheaper);
    }

    /// Notes that position `p` changed hands.
    pub fn touch(&mut self, p: PositionId) {
        self.dirty.insert(p);
    }

    /// Notes that position `p` was left.
    pub fn free(&mut self, p: PositionId) {
        if self.keep_cheaper {
            self.freed.insert(p);
        } else {
            self.dirty.insert(p);
        }
    }

    /// Notes that a new position covers these regions.
    pub fn cover(&mut self, regions: impl IntoIterator<Item = RegionId>) {
        self.covered.extend(regions);
    }

    /// Finds again the ways of `pending` objects that a change since the last
    /// call may have made wrong: those crossing a position that was left or
    /// taken, or a region a new spot covers, and those of objects that moved.
    /// Past `limits`' deadline the ways not found yet stay unknown (the run
    /// stops at its next check).
    pub fn refresh(
        &mut self,
        graph: &RegionGraph,
        at: &[PositionId],
        goals: &[PositionId],
        pending: &[usize],
        limits: &Limits,
    ) {
        let covered: FxHashSet<RegionId> = self.covered.drain(..).collect();
        let mut cheaper = Vec::new();
        for (o, way) in self.ways.iter_mut().enumerate() {
            let Some(w) = way else { continue };
            if w.interference.intersects(&self.dirty)
                || w.regions.iter().any(|r| covered.contains(r))
            {
                *way = None;
            } else if w.interference.intersects(&self.freed) {
                cheaper.push(o);
            }
        }
        self.dirty = PosSet::new();
        self.freed = PosSet::new();
        let missing = pending.iter().any(|&o| self.ways[o].is_none());
        if cheaper.is_empty() && !missing {
            return;
        }
        let weights = Weights::new(graph, at, goals);
        for o in cheaper {
            let w = self.ways[o].take().expect("a way kept above");
            self.ways[o] = Some(weights.way(o, w.regions, w.interference));
        }
        let finds = pending.iter().filter(|&&o| self.ways[o].is_none()).count();
        let sparse = (finds >= SPARSE_FINDS).then(|| SparseInterference::of_graph(graph));
        for &o in pending {
            if self.ways[o].is_none() {
                if limits.expired() {
                    return;
                }
                self.ways[o] = weights.find_with(graph, sparse.as_ref(), o, &PosSet::new());
            }
        }
    }

    /// How many of the `pending` objects' ways cross each of the
    /// `positions`: what [`Ways::step_cost`] weighs.
    pub fn crossings(&self, pending: &[usize], positions: usize) -> Vec<u32> {
        let mut count = vec![0u32; positions];
        for way in pending.iter().filter_map(|&j| self.get(j)) {
            for q in way.interference.iter() {
                count[q] += 1;
            }
        }
        count
    }

    /// What bringing `o` home next costs, in actions: clearing its way, plus
    /// the other ways its goal would then cross, minus the other ways leaving
    /// its current position frees (`crossings` from [`Ways::crossings`] over
    /// the pending objects, `o` among them). `None` when `o` has no way.
    pub fn step_cost(
        &self,
        o: usize,
        at: &[PositionId],
        goals: &[PositionId],
        crossings: &[u32],
    ) -> Option<f64> {
        let way = self.get(o)?;
        let (goal, here) = (goals[o], at[o]);
        // The other ways: the counts less `o`'s own.
        let others = |q: PositionId| crossings[q] - u32::from(way.interference.contains(q));
        let (conflicts, frees) = (others(goal), others(here));
        Some(way.cost + CONFLICT_COST * conflicts as f64 - FREEING_GAIN * frees as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::regions::RegionSettings;

    fn graph(json: serde_json::Value) -> RegionGraph {
        let inst = Instance::from_json(&json.to_string()).unwrap();
        RegionGraph::build(&inst, RegionSettings::default())
    }

    /// A corridor one disc wide, object 0 at its left end bound for its right
    /// end, with `middle` standing in between: every way crosses it.
    fn corridor(middle_at_goal: bool) -> (RegionGraph, Vec<PositionId>, Vec<PositionId>) {
        let goal1 = if middle_at_goal {
            [6.0, 1.1]
        } else {
            [3.5, 1.1]
        };
        let g = graph(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 2.2},
            "starts": [[1.1, 1.1], [6.0, 1.1]], "goals": [[10.9, 1.1], goal1]}));
        let at = if middle_at_goal {
            vec![0, 3]
        } else {
            vec![0, 1]
        };
        (g, at, vec![2, 3])
    }

    #[test]
    fn a_blocker_costs_one_action_away_from_its_goal_and_two_at_it() {
        for (at_goal, cost) in [(false, 1.0), (true, 2.0)] {
            let (g, at, goals) = corridor(at_goal);
            let way = find_way(&g, &at, &goals, 0).unwrap();
            assert_eq!(way.blockers, vec![1]);
            assert_eq!(way.cost, cost, "middle at its goal: {at_goal}");
        }
    }

    /// The walks that read the interference sets as lists are the walks
    /// that read the sets: every object's way on generated tables.
    #[test]
    fn ways_read_from_lists_are_the_ways_read_from_sets() {
        use crate::planners::nonmonotone::lazy::run::tests::generated;
        for seed in 0..3 {
            let (g, at, goals) = generated(40, 0.35, seed);
            let weights = Weights::new(&g, &at, &goals);
            let sparse = SparseInterference::of_graph(&g);
            let mut blocked = 0;
            for o in 0..at.len() {
                let sets = weights.find(&g, o, &PosSet::new());
                let lists = weights.find_with(&g, Some(&sparse), o, &PosSet::new());
                let key = |w: &Option<Way>| w.as_ref().map(|w| (w.regions.clone(), w.cost));
                assert_eq!(key(&sets), key(&lists), "seed {seed}, object {o}");
                blocked += sets.is_some_and(|w| !w.blockers.is_empty()) as usize;
            }
            assert!(blocked > 0, "seed {seed}: every way open");
        }
    }

    #[test]
    fn an_open_room_gives_a_way_that_costs_nothing() {
        let g = graph(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
            "starts": [[2.0, 2.0], [6.0, 6.0]], "goals": [[10.0, 10.0], [6.0, 6.0]]}));
        let at = vec![0, 3];
        let way = find_way(&g, &at, &[2, 3], 0).unwrap();
        assert!(way.blockers.is_empty() && way.cost == 0.0, "{way:?}");
    }

    #[test]
    fn a_way_is_found_again_only_when_a_position_on_it_changes() {
        let (g, at, goals) = corridor(false);
        let mut ways = Ways::new(2, true);
        ways.refresh(&g, &at, &goals, &[0, 1], &Limits::default());
        assert!(ways.get(0).is_some());
        // A position no way crosses: both ways stay.
        ways.touch(g.space().num_positions());
        ways.refresh(&g, &at, &goals, &[], &Limits::default());
        assert!(ways.get(0).is_some() && ways.get(1).is_some());
        // Object 1's start lies on object 0's way.
        ways.touch(1);
        ways.refresh(&g, &at, &goals, &[], &Limits::default());
        assert!(ways.get(0).is_none());
    }

    #[test]
    fn a_way_round_positions_that_cannot_be_cleared_avoids_them() {
        // In the corridor every way crosses object 1: none avoids it.
        let (g, at, goals) = corridor(false);
        let fixed: PosSet = [at[1]].into_iter().collect();
        assert!(find_way(&g, &at, &goals, 0).is_some());
        assert!(find_way_avoiding(&g, &at, &goals, 0, &fixed).is_none());
        // In a room, object 1 in the middle of the straight way: the way
        // round it crosses no object.
        let g = graph(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
            "starts": [[2.0, 6.0], [6.0, 6.0]], "goals": [[10.0, 6.0], [6.0, 6.0]]}));
        let (at, goals) = (vec![0, 3], vec![2, 3]);
        let fixed: PosSet = [3].into_iter().collect();
        let way = find_way_avoiding(&g, &at, &goals, 0, &fixed).unwrap();
        assert!(
            !way.interference.contains(3) && way.blockers.is_empty(),
            "{way:?}"
        );
    }

    #[test]
    fn a_way_through_a_position_left_stays_with_its_blockers_found_again() {
        // A corridor: object 1 stands on object 0's way, then goes to its
        // goal past object 0's.
        let g = graph(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 20.0, "height": 2.2},
            "starts": [[1.1, 1.1], [6.0, 1.1]], "goals": [[10.9, 1.1], [18.9, 1.1]]}));
        let goals = vec![2, 3];
        let mut at = vec![0, 1];
        let mut ways = Ways::new(2, true);
        ways.refresh(&g, &at, &goals, &[0, 1], &Limits::default());
        let before = ways.get(0).unwrap().clone();
        assert_eq!((before.blockers.clone(), before.cost), (vec![1], 1.0));
        assert!(
            !before.interference.contains(3),
            "object 1's goal is off the way"
        );
        ways.moved(1, 1, 3);
        at[1] = 3;
        ways.refresh(&g, &at, &goals, &[0], &Limits::default());
        let after = ways.get(0).unwrap();
        assert_eq!(after.regions, before.regions);
        assert!(after.blockers.is_empty() && after.cost == 0.0, "{after:?}");
    }
}
