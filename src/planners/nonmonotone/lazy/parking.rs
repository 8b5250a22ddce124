//! Parking: where an object standing on another's way goes.
//!
//! An object in the way is parked at its own goal when that is clear of the
//! mover's exact path and reachable, and otherwise at a spot of the free space
//! that it can reach now: a point inside one of the regions it can reach,
//! scored by the remaining goals its disc would cover (that goal then waits),
//! the other objects' ways that pass near it (it would stand in them), and how
//! far it lies. A chosen spot becomes a position of the region graph
//! ([`RegionGraph::add_position_touching`]), and the ways through the regions
//! it covers are found again. When no spot clear of the path exists, an object
//! may be parked on the path where the mover can still go around it.
//!
//! On a table of shapes a spot is tried first in the layers of the two
//! objects concerned (the parked one and the one it clears the way for) and
//! cut into the others only once it is kept: most spots tried off a way are
//! given up at once, and those never cost the other layers anything
//! ([`RegionGraph::add_kind_in`]).

use super::run::Run;
use crate::geometry::stand::{Stand, StandGrid};
use crate::geometry::{Point, point_polyline_distance};
use crate::instance::PositionId;
use crate::planners::held_by_others;
use crate::regions::{RegionGraph, RegionId};
use rustc_hash::FxHashMap;

/// Score of a spot per remaining goal it overlaps (that goal waits while the
/// spot is held): several times any other consideration.
const GOAL_PENALTY: f64 = 10.0;
/// Score of a spot per other object whose way passes near it.
const WAY_PENALTY: f64 = 3.0;
/// Score of a spot per radius of travel from where the object stands.
const TRAVEL_PENALTY: f64 = 0.05;
/// Score of a spot from which the straight way back to the parked object's
/// goal crosses the goal of the object it is cleared for: that object stands
/// there when the parked one comes back, and would have to leave its goal.
/// Two such objects can otherwise take turns at parking for each other.
const RETURN_PENALTY: f64 = 10.0;
/// Spots tried when an object can only be parked on another's path.
const RELAXED_TRIES: usize = 3;
/// Times an object may leave its goal in one run for the same other object:
/// two objects whose ways cross each other's goals can otherwise take turns at
/// putting each other aside, each time on a new spot, until the run's action
/// cap (seen on 200-object tables, hundreds of times in one run).
const GOAL_LEAVES_FOR_ONE: usize = 2;
/// Times an object may leave its goal in one run in all, for whichever
/// objects. A cap of four in all ended runs on 200-object tables one object
/// short of the goals: the last object's way crossed the goal of one that had
/// left it four times for others.
const GOAL_LEAVES: usize = 12;

/// Candidate spots per region on a table of shapes, at least the mover's
/// radius apart (centroids of the region's largest triangles). Spots tried
/// and given up there cut only two families' layers, which leaves the
/// others' regions large: with one point each, the spots offered later to
/// the other objects were too few (`various_sticks` 0.25, n = 40: 64.7
/// actions a table against 60.3 with three).
const BODY_SPOTS_PER_REGION: usize = 3;

/// Interior points of each region, by region id and area (a region that a
/// new spot cuts changes its area, and its points are found again).
#[derive(Default)]
pub(super) struct SpotCache(FxHashMap<(RegionId, u64), Vec<Point>>);

impl SpotCache {
    /// Points strictly inside region `r` of `graph` (none when it has no
    /// area): one on discs, up to [`BODY_SPOTS_PER_REGION`] on a table of
    /// shapes.
    fn points(&mut self, graph: &RegionGraph, r: RegionId) -> &[Point] {
        let key = (r, graph.regions[r as usize].area.to_bits());
        self.0.entry(key).or_insert_with(|| {
            let space = &graph.layers[graph.regions[r as usize].layer];
            if space.shaped.is_some() {
                graph.interior_points(r, BODY_SPOTS_PER_REGION, space.radius)
            } else {
                graph.interior_point(r).into_iter().collect()
            }
        })
    }
}

impl Run<'_> {
    /// Whether `b` may be moved now out of `o`'s way: not when it stands at
    /// its goal and has left it [`GOAL_LEAVES_FOR_ONE`] times for `o`, or
    /// [`GOAL_LEAVES`] times in all, in this run already.
    fn may_leave(&self, b: usize, o: usize) -> bool {
        let goal = self.goals[b];
        if self.at[b] != goal {
            return true;
        }
        let (mut all, mut for_o) = (0, 0);
        for m in self
            .moves
            .iter()
            .filter(|m| m.object == b && m.from == goal)
        {
            all += 1;
            for_o += usize::from(m.clears == o);
        }
        all < GOAL_LEAVES && for_o < GOAL_LEAVES_FOR_ONE
    }

    /// Adds a position at `spot` to the graph, holding `b` as it stands in
    /// the spot's layer, to be tried for `b` and `o`: on a table of shapes it
    /// cuts only the layers of their families until it is kept
    /// ([`Run::keep_spot`]) or given up ([`Run::drop_spot`]), since most
    /// spots tried are given up at once and each layer cut costs a boolean
    /// operation per region it meets. The ways through the regions its body
    /// covers are found again.
    fn add_spot(&mut self, spot: Spot, b: usize, o: usize) -> PositionId {
        let kind = self.w.graph.layers[spot.layer].mover_kind();
        let movers = [
            self.w.graph.layer_index(self.at[b]),
            self.w.graph.layer_index(self.at[o]),
        ];
        let (p, covered) = self.w.graph.add_kind_in(spot.at, kind, &movers);
        self.ways.cover(covered);
        p
    }

    /// Keeps the spot `p` just added: every layer knows it.
    fn keep_spot(&mut self, p: PositionId) {
        let covered = self.w.graph.complete(p);
        self.ways.cover(covered);
    }

    /// Gives up the spot `p` just added (no object stands there).
    fn drop_spot(&mut self, p: PositionId) {
        self.w.graph.retire(p);
    }

    /// Moves `b` out of the way of `path` (the path `o` will take): to its goal
    /// when that is clear of the path, else to the best spot reachable now;
    /// `false` (nothing changed) when neither works, or when `b` may not leave
    /// its goal again.
    ///
    /// `sweep` is what a body `o` sweeps along `path` (empty for discs, whose
    /// clearance is a distance from the path): a spot must not overlap it.
    pub(super) fn park(&mut self, b: usize, o: usize, path: &[Point], sweep: &[Stand]) -> bool {
        if !self.may_leave(b, o) {
            return false;
        }
        // `o`'s path must stay out of the polygon `b`'s disc has in `o`'s layer.
        let space = self.w.graph.layer_of(self.at[o]);
        let keep = space.blocking_reach_of(space.radii[b]);
        let gb = self.goals[b];
        let clear = if sweep.is_empty() {
            point_polyline_distance(space.centres[gb], path) > keep
        } else {
            let home = self.w.graph.layer_of(gb).stand(gb);
            !sweep.iter().any(|s| s.overlaps(&home))
        };
        if gb != self.at[b] && clear && self.can_move(b, gb) {
            self.apply_clearing(b, gb, o);
            return true;
        }
        let Some(spot) = self.ranked_spots(b, o, path, keep, sweep, 1).pop() else {
            return false;
        };
        if self.limits.expired() {
            return false;
        }
        let p = self.add_spot(spot, b, o);
        if !self.can_move(b, p) {
            self.drop_spot(p);
            return false;
        }
        self.keep_spot(p);
        self.apply_clearing(b, p, o);
        true
    }

    /// Parks `b` at a reachable spot, possibly on `o`'s current path, such that
    /// `o`'s way no longer crosses `b`; `false` (nothing changed) when no spot
    /// among the best few does.
    pub(super) fn park_off_way(&mut self, b: usize, o: usize) -> bool {
        if !self.may_leave(b, o) {
            return false;
        }
        for spot in self.ranked_spots(b, o, &[], 0.0, &[], RELAXED_TRIES) {
            // Each spot cuts every layer: past the deadline, none more.
            if self.limits.expired() {
                return false;
            }
            let p = self.add_spot(spot, b, o);
            if !self.can_move(b, p) {
                self.drop_spot(p);
                continue;
            }
            let mark = self.moves.len();
            self.apply_clearing(b, p, o);
            let through = super::ways::find_way(&self.w.graph, &self.at, &self.goals, o)
                .is_some_and(|w| w.blockers.contains(&b));
            if !through {
                self.keep_spot(p);
                return true;
            }
            self.undo_to(mark);
            self.drop_spot(p);
        }
        false
    }

    /// The `count` best free-space spots for `b`, reachable now and farther than
    /// `keep` from `path` (for a body: clear of `sweep`, when not empty), best
    /// first (`o` is the object being cleared for).
    pub(super) fn ranked_spots(
        &mut self,
        b: usize,
        o: usize,
        path: &[Point],
        keep: f64,
        sweep: &[Stand],
        count: usize,
    ) -> Vec<Spot> {
        let others = held_by_others(&self.at, b);
        let regions = self.w.graph.reachable_regions(self.at[b], &others);
        let layer = self.w.graph.layer_of(self.at[b]);
        let r = layer.radius;
        let here = layer.centres[self.at[b]];
        let occupied: Vec<Stand> = others.iter().map(|q| layer.stand(q)).collect();
        let occupied = StandGrid::new(&occupied);
        let pending = self.pending();
        let remaining: Vec<Stand> = pending
            .iter()
            .filter(|&&j| j != b && j != o)
            .map(|&j| layer.stand(self.goals[j]))
            .collect();
        let remaining = StandGrid::new(&remaining);
        // Which other objects' ways pass through each region.
        let mut through: FxHashMap<RegionId, Vec<u32>> = FxHashMap::default();
        for &j in &pending {
            if j == b || j == o {
                continue;
            }
            if let Some(w) = self.ways.get(j) {
                for &reg in &w.regions {
                    through.entry(reg).or_default().push(j as u32);
                }
            }
        }
        // The goal of the object cleared for, which it holds when `b` comes
        // back to its own.
        let (home, cleared) = (
            layer.centres[self.goals[b]],
            (o != b).then(|| layer.stand(self.goals[o])),
        );
        let mut scored: Vec<(f64, Spot)> = Vec::new();
        let mut candidates: Vec<(RegionId, Point)> = Vec::new();
        for reg in regions {
            let points = self.w.spots.points(&self.w.graph, reg);
            candidates.extend(points.iter().map(|&x| (reg, x)));
        }
        for (reg, x) in candidates {
            // The spot's layer: `b`'s own, or another class of its outline
            // that a turn on the way reaches.
            let spot_layer = self.w.graph.regions[reg as usize].layer;
            let standing = self.w.graph.layers[spot_layer].mover_stand(x);
            let on_path = if sweep.is_empty() {
                point_polyline_distance(x, path) <= keep
            } else {
                sweep.iter().any(|s| s.overlaps(&standing))
            };
            if on_path
                || occupied.any_overlaps(&standing)
                || !self.w.graph.layers[spot_layer].in_free_space(x)
            {
                continue;
            }
            let goals_hit = remaining.count_overlaps(&standing);
            // Ways through the spot's region or the regions around it (a disc
            // reaches about two regions away in a cluttered decomposition).
            let adj = &self.w.graph.adjacency;
            let mut ring: Vec<RegionId> = vec![reg];
            ring.extend(adj[reg as usize].iter().copied());
            for &a in &adj[reg as usize] {
                ring.extend(adj[a as usize].iter().copied());
            }
            let mut near: Vec<u32> = ring
                .iter()
                .filter_map(|q| through.get(q))
                .flatten()
                .copied()
                .collect();
            near.sort_unstable();
            near.dedup();
            let back_blocked = cleared.as_ref().is_some_and(|g| {
                g.centre() != home
                    && point_polyline_distance(g.centre(), &[x, home])
                        < standing.reach() + g.reach()
            });
            let score = GOAL_PENALTY * goals_hit as f64
                + RETURN_PENALTY * f64::from(u8::from(back_blocked))
                + WAY_PENALTY * near.len() as f64
                + TRAVEL_PENALTY * here.dist(x) / r
                + self.jitter();
            scored.push((
                score,
                Spot {
                    at: x,
                    layer: spot_layer,
                },
            ));
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        scored.truncate(count);
        scored.into_iter().map(|(_, x)| x).collect()
    }
}

/// A parking spot: a point of a region of the graph and the region's layer
/// (for a body, the class of its outline it parks in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Spot {
    pub(super) at: Point,
    pub(super) layer: usize,
}

#[cfg(test)]
mod tests {
    use super::super::Lazy;
    use super::super::run::Run;
    use super::super::run::tests::{greedy, world};
    use crate::geometry::clearance::discs_overlap;
    use crate::geometry::{Point, point_polyline_distance};
    use crate::planners::Limits;

    /// Some of `spots` are `late`, some are not, and every late one comes
    /// after every other.
    fn assert_late_ones_last(spots: &[Point], late: impl Fn(Point) -> bool) {
        let first = spots.iter().position(|&x| late(x));
        assert!(first.is_some_and(|k| k > 0), "{spots:?}");
        assert!(
            spots[first.unwrap()..].iter().all(|&x| late(x)),
            "{spots:?}"
        );
    }

    #[test]
    fn a_spot_that_covers_no_goal_comes_before_one_that_does() {
        // Object 1 stands in the middle of a room, object 0 is the mover;
        // spots in the lower left corner cover object 2's goal.
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 5.0},
            "starts": [[1.5, 2.5], [6.0, 2.5], [10.5, 1.2]],
            "goals": [[10.5, 3.8], [3.5, 3.8], [1.2, 1.2]]}));
        let (cfg, limits) = (Lazy::default(), Limits::default());
        let goals = inst.goal_ids().collect();
        let mut run = Run::new(&mut w, &cfg, vec![0, 1, 2], goals, greedy(), &limits);
        run.refresh_ways();
        // Spots from which object 1's way back crosses object 0's goal are
        // put back for another reason (see the test below): left out here.
        let behind = |x| point_polyline_distance(inst.goals[0], &[x, inst.goals[1]]) < 2.0;
        let spots: Vec<_> = run
            .ranked_spots(1, 0, &[], 0.0, &[], 50)
            .into_iter()
            .map(|s| s.at)
            .filter(|&x| !behind(x))
            .collect();
        assert!(!spots.is_empty());
        let covers_goal = |x| discs_overlap(x, 1.0, inst.goals[2], 1.0);
        // Some spots cover object 2's goal, some do not, and every one that
        // does not comes first.
        assert_late_ones_last(&spots, covers_goal);
    }

    #[test]
    fn a_spot_with_a_clear_way_back_comes_before_one_behind_the_cleared_goal() {
        // Object 1 stands at its goal on object 0's way, and object 0's goal
        // lies next to it. Spots to the right of that goal are the nearest
        // that no other object's way passes near: object 2 crosses the room
        // from bottom to top just left of object 1.
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 20.0, "height": 10.0},
            "starts": [[2.0, 5.0], [8.0, 5.0], [5.5, 1.2]],
            "goals": [[10.2, 5.0], [8.0, 5.0], [5.5, 8.8]]}));
        let (cfg, limits) = (Lazy::default(), Limits::default());
        let goals: Vec<_> = inst.goal_ids().collect();
        let mut run = Run::new(&mut w, &cfg, vec![0, goals[1], 2], goals, greedy(), &limits);
        run.refresh_ways();
        let path = [inst.starts[0], inst.goals[0]];
        let spots: Vec<_> = run
            .ranked_spots(1, 0, &path, 2.0, &[], 100)
            .into_iter()
            .map(|s| s.at)
            .collect();
        let (home, cleared) = (inst.goals[1], inst.goals[0]);
        let behind = |x| point_polyline_distance(cleared, &[x, home]) < 2.0;
        // Some spots lie behind object 0's goal, and every one that does comes
        // after every one that does not.
        assert_late_ones_last(&spots, behind);
    }

    #[test]
    fn an_object_leaves_its_goal_a_bounded_number_of_times_in_a_run() {
        // Object 1's goal lies on object 0's way across the room; objects 2
        // to 7 stand at their goals along the lower walls.
        let others = [
            [1.2, 1.2],
            [3.4, 1.2],
            [5.6, 1.2],
            [7.8, 1.2],
            [10.0, 1.2],
            [10.8, 3.4],
        ];
        let mut starts = vec![[2.0, 6.0], [6.0, 10.5]];
        let mut ends = vec![[10.0, 6.0], [6.0, 6.0]];
        starts.extend(others);
        ends.extend(others);
        let (inst, mut w) = world(serde_json::json!({
            "radius": 1.0, "workspace": {"width": 12.0, "height": 12.0},
            "starts": starts, "goals": ends}));
        let (cfg, limits) = (Lazy::default(), Limits::default());
        let goals: Vec<_> = inst.goal_ids().collect();
        let mut start: Vec<_> = goals.clone();
        start[0] = 0;
        let mut run = Run::new(&mut w, &cfg, start, goals.clone(), greedy(), &limits);
        let path = [inst.starts[0], inst.goals[0]];
        // Object 1 leaves its goal, for objects 0, 2, 3, ... in turn, as many
        // times for each as it may.
        let mut last = 0;
        let clearing: Vec<usize> = [0, 2, 3, 4, 5, 6, 7]
            .into_iter()
            .flat_map(|o| std::iter::repeat_n(o, super::GOAL_LEAVES_FOR_ONE))
            .collect();
        for (k, &o) in clearing.iter().enumerate() {
            let before = run.moves.len();
            if k == super::GOAL_LEAVES {
                // One leave too many in all: refused, nothing changed.
                assert!(!run.park(1, o, &path, &[]));
                assert!(!run.park_off_way(1, o));
                assert_eq!((run.moves.len(), run.at[1]), (before, goals[1]));
                break;
            }
            if k == super::GOAL_LEAVES_FOR_ONE {
                // One leave too many for object 0: refused.
                assert!(!run.park(1, 0, &path, &[]));
                assert!(!run.park_off_way(1, 0));
                assert_eq!((run.moves.len(), run.at[1]), (before, goals[1]));
            }
            last = run.moves.len();
            assert!(run.park(1, o, &path, &[]), "leave {k}, for {o}");
            assert_ne!(run.at[1], goals[1]);
            run.apply(1, goals[1]);
        }
        assert!(clearing.len() > super::GOAL_LEAVES);
        // Taking the last leave back allows it again.
        run.undo_to(last);
        assert_eq!(run.at[1], goals[1]);
        assert!(run.park(1, clearing[super::GOAL_LEAVES - 1], &path, &[]));
    }
}
