//! Buffers (paper Sec. VI-C): candidate spots chosen before the search, the
//! region graph over starts, goals and buffers, and the online ranking of
//! buffers for one object in one arrangement.
//!
//! Two sources of candidates: the paper's, spots sampled where they overlap the
//! fewest starts and goals; and the free space's, a spot inside every region
//! of the start and goal decomposition (pockets, dead ends and corners a
//! sample may miss), the least constrained regions first.

use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::geometry::clearance::discs_overlap;
use crate::geometry::shape::Pose;
use crate::geometry::stand::Stand;
use crate::instance::{Instance, PositionId, first_buffer_id, goal_id, goal_ids};
use crate::planners::dictionary::PathDictionary;
use crate::regions::{Interrupt, Kind, RegionGraph, Space};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Mixed into the planner's seed for buffer sampling, so that the buffers and
/// the planner's own random choices come from different streams of one seed.
const SAMPLING_STREAM: u64 = 0xB0FF_E125;

/// Where the spots of `lazy`'s runs come from ([`BufferSettings::lazy_runs`]):
/// the spots of the first `runs` runs on the graph of the instance's positions,
/// each with the radius of the disc parked there, within the limits.
pub(crate) type RunsSpots<'a> =
    &'a dyn Fn(&RegionGraph, u32, &crate::planners::Limits) -> Vec<(Point, Kind)>;

/// Which candidate buffers a planner works with (on top of the instance's own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct BufferSettings {
    /// Buffers sampled before the search (the paper's).
    pub count: usize,
    /// Random spots drawn per sampled buffer; the one overlapping the fewest
    /// positions wins.
    pub samples: usize,
    /// Spots from the free space: at most this many, one inside each region of
    /// the start and goal decomposition (0: none, as in the paper).
    pub free_space: usize,
    /// The spots where the first this many runs of `lazy` park objects (the
    /// greedy run, then one with the lookahead; 0: none).
    pub lazy_runs: u32,
}

impl BufferSettings {
    /// The paper's: six sampled buffers.
    pub const PAPER: BufferSettings = BufferSettings {
        count: 6,
        samples: 300,
        free_space: 0,
        lazy_runs: 0,
    };

    /// The paper's buffers and up to `spots` spots from the free space.
    pub const fn with_free_space(spots: usize) -> BufferSettings {
        BufferSettings {
            free_space: spots,
            ..Self::PAPER
        }
    }

    /// These settings with the spots of `lazy`'s first `runs` runs added.
    pub const fn with_lazy_runs(self, runs: u32) -> BufferSettings {
        BufferSettings {
            lazy_runs: runs,
            ..self
        }
    }
}

impl Default for BufferSettings {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Free-space spots closer than this (relative to `r`) to a spot already
/// chosen or to a position add little: one of them is kept.
const SPOT_SPACING: f64 = 0.5;
/// Candidate points looked at per region.
const POINTS_PER_REGION: usize = 8;

/// Up to `max` spots of the free space, from points inside every region of
/// `graph`: first those that lie on no object's own way (the shortest path
/// from its start to its goal with no other object in the way) and overlap no
/// goal, then the others by how many ways they cross and goals they overlap;
/// within one such tier, spread out (each the farthest from the spots chosen
/// and the positions), none closer than `SPOT_SPACING` to another.
///
/// The spots are for a disc of the radius of `graph`'s layer `layer`: points
/// inside that layer's regions.
pub(crate) fn free_space_spots_in(graph: &RegionGraph, layer: usize, max: usize) -> Vec<Point> {
    if max == 0 {
        return Vec::new();
    }
    let space = &graph.layers[layer];
    let (n, r) = (space.n, space.radius);
    let ways: Vec<Vec<Point>> = (0..n)
        .filter(|&i| !space.stays(i))
        .filter_map(|i| {
            graph
                .route_points(i, goal_id(n, i), &Default::default())
                .ok()
        })
        .collect();
    // A spot whose polygon reaches a way blocks it.
    let keep = space.blocking_reach();
    let spacing = SPOT_SPACING * r;
    let mut scored: Vec<((usize, usize, usize), Point)> = Vec::new();
    for reg in 0..graph.len() as crate::regions::RegionId {
        if graph.regions[reg as usize].layer != layer {
            continue;
        }
        for x in graph.interior_points(reg, POINTS_PER_REGION, spacing) {
            let crossed = ways
                .iter()
                .filter(|w| crate::geometry::point_polyline_distance(x, w) <= keep)
                .count();
            let standing = space.mover_stand(x);
            let hits = |p: PositionId| space.stand(p).overlaps(&standing);
            let goals = goal_ids(n).filter(|&g| hits(g)).count();
            let starts = (0..n).filter(|&s| hits(s)).count();
            scored.push(((crossed, goals, starts), x));
        }
    }
    scored.sort_by_key(|a| a.0);
    // Tier by tier, the point farthest from every spot chosen and every
    // position first, so that the spots spread over the free space.
    let mut out: Vec<Point> = Vec::new();
    let mut k = 0;
    while k < scored.len() && out.len() < max {
        let tier = scored[k].0;
        let end = scored[k..]
            .iter()
            .position(|s| s.0 != tier)
            .map_or(scored.len(), |e| k + e);
        let mut left: Vec<Point> = scored[k..end].iter().map(|s| s.1).collect();
        let gap = |x: Point, out: &[Point]| {
            out.iter()
                .chain(space.centres.iter())
                .map(|c| c.dist(x))
                .fold(f64::INFINITY, f64::min)
        };
        while out.len() < max {
            let best = left
                .iter()
                .enumerate()
                .map(|(i, &x)| (gap(x, &out), i))
                .max_by(|a, b| a.0.total_cmp(&b.0));
            match best {
                Some((d, i)) if d >= spacing => out.push(left.swap_remove(i)),
                _ => break,
            }
        }
        k = end;
    }
    out
}

/// Samples `settings.count` buffer centres inside the conservative free space of
/// `space` (for a disc of its radius), each where it overlaps the fewest
/// starts, goals, instance buffers and earlier sampled buffers. Deterministic
/// for a given seed.
pub fn sample(inst: &Instance, space: &Space, settings: BufferSettings, seed: u64) -> Vec<Point> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ SAMPLING_STREAM);
    let (lo, hi) = crate::geometry::bbox(&inst.workspace.ring());
    // `space` is a layer of the graph of the instance's positions.
    let mut taken: Vec<Stand> = (0..inst.num_positions()).map(|p| space.stand(p)).collect();
    let mut out = Vec::with_capacity(settings.count);
    let r = space.radius;
    for _ in 0..settings.count {
        let mut best: Option<(usize, Point)> = None;
        let mut drawn = 0;
        let mut tries = 0;
        while drawn < settings.samples && tries < 50 * settings.samples.max(1) {
            tries += 1;
            let p = Point::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
            // A spot on an existing position would add nothing.
            if !space.in_free_space(p) || taken.iter().any(|q| q.centre().dist(p) < 1e-6 * r) {
                continue;
            }
            drawn += 1;
            let standing = space.mover_stand(p);
            let overlaps = taken.iter().filter(|q| standing.overlaps(q)).count();
            if best.is_none_or(|(b, _)| overlaps < b) {
                best = Some((overlaps, p));
            }
            if overlaps == 0 {
                break;
            }
        }
        let Some((_, p)) = best else { break };
        taken.push(space.mover_stand(p));
        out.push(p);
    }
    out
}

/// The tiers of [`BufferedGraph::rank`], best first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Tier {
    /// Buffers that overlap no start or goal, reachable now (the paper's first).
    CleanBuffer,
    /// Starts of objects already at their goals (the paper's second).
    LeftStart,
    /// Goals not occupied (the paper's third).
    FreeGoal,
    /// Every other free position.
    Other,
    /// Starts still held, free once their objects leave.
    LaterStart,
}

/// The region graph over starts, goals, the instance's buffers and sampled
/// buffers, with what the ranking needs to know about each buffer.
pub struct BufferedGraph {
    /// The graph; positions `0..2n` are starts and goals, then buffers.
    pub graph: RegionGraph,
    /// Every buffer position id (the instance's, the sampled ones, then the
    /// free-space spots).
    pub buffers: Vec<PositionId>,
    /// For each position id, whether a disc there overlaps no start or goal.
    pub clean: Vec<bool>,
    /// For each position id, the positions (itself included) whose disc
    /// overlaps the disc there: while an object stands on one of them, no
    /// other object can be put there.
    overlapping: Vec<PosSet>,
}

impl BufferedGraph {
    /// Chooses the candidate buffers and builds the graph over them; `base` is
    /// the graph of the instance's own positions, `extra` more spots (those of
    /// `lazy`'s runs, each with the radius of the disc parked there). With
    /// discs of several sizes, buffers are chosen for each size (in the
    /// layer of that radius), and the instance's own buffers, which hold the
    /// smallest disc, are offered to each larger one where it fits too.
    /// `None` when interrupted.
    pub fn build(
        inst: &Instance,
        base: &RegionGraph,
        buffers: BufferSettings,
        extra: &[(Point, Kind)],
        seed: u64,
        interrupt: &dyn Interrupt,
    ) -> Option<Self> {
        if base.space().shaped.is_some() {
            return Self::build_bodies(inst, base, buffers, extra, seed, interrupt);
        }
        let region = base.space().settings;
        let mut centres = inst.positions();
        let mut radii = crate::regions::position_radii(inst, centres.len());
        let smallest = inst.smallest_radius();
        for (k, layer) in base.layers.iter().enumerate() {
            let mut add = |spots: Vec<Point>| {
                radii.extend(std::iter::repeat_n(layer.radius, spots.len()));
                centres.extend(spots);
            };
            if layer.radius != smallest {
                add(inst
                    .buffers
                    .iter()
                    .copied()
                    .filter(|&b| layer.in_free_space(b))
                    .collect());
            }
            // Each size draws from a stream of its own; the first from the
            // planner's.
            let stream = seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            add(sample(inst, layer, buffers, stream));
            add(free_space_spots_in(base, k, buffers.free_space));
        }
        for &(c, kind) in extra {
            let Kind::Disc(r) = kind else {
                unreachable!("a body among discs")
            };
            centres.push(c);
            radii.push(r);
        }
        let layers =
            crate::regions::layers(inst, &centres, &radii, region, crate::regions::Bound::Inner);
        let graph = RegionGraph::build_layers(layers, interrupt)?;
        let sg = first_buffer_id(inst.n());
        let clean = (0..centres.len())
            .map(|p| {
                !(0..sg).any(|q| {
                    centres[q] != centres[p]
                        && discs_overlap(centres[p], radii[p], centres[q], radii[q])
                })
            })
            .collect();
        let buffers = (sg..centres.len())
            .filter(|&b| graph.position_region[b].is_some())
            .collect();
        let overlapping = (0..centres.len())
            .map(|p| {
                (0..centres.len())
                    .filter(|&q| {
                        q == p || discs_overlap(centres[q], radii[q], centres[p], radii[p])
                    })
                    .collect()
            })
            .collect();
        Some(BufferedGraph {
            graph,
            buffers,
            clean,
            overlapping,
        })
    }

    /// [`BufferedGraph::build`] for objects of any shape: the spots of each
    /// class are for a body of that class (its family, its angle), sampled
    /// and taken from the free space of its layer, the settings' counts
    /// shared among the layers (one each at least), so that a table of many
    /// classes gets as many candidates in all as one of discs.
    fn build_bodies(
        inst: &Instance,
        base: &RegionGraph,
        buffers: BufferSettings,
        extra: &[(Point, Kind)],
        seed: u64,
        interrupt: &dyn Interrupt,
    ) -> Option<Self> {
        let space = base.space();
        let sh = space.shaped.as_ref().expect("a graph of bodies");
        let mut positions = crate::regions::body_positions(inst, &sh.families);
        let layers = base.layers.len();
        let share = |count: usize| {
            if count == 0 {
                0
            } else {
                count.div_ceil(layers).max(1)
            }
        };
        let per_layer = BufferSettings {
            count: share(buffers.count),
            free_space: share(buffers.free_space),
            ..buffers
        };
        for (k, layer) in base.layers.iter().enumerate() {
            let Kind::Body { family, angle } = layer.mover_kind() else {
                unreachable!("a layer of discs among bodies")
            };
            let stream = seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let spots = sample(inst, layer, per_layer, stream)
                .into_iter()
                .chain(free_space_spots_in(base, k, per_layer.free_space));
            positions.extend(spots.map(|x| (family, Pose::new(x, angle))));
        }
        for &(c, kind) in extra {
            if let Kind::Body { family, angle } = kind {
                positions.push((family, Pose::new(c, angle)));
            }
        }
        // Turns where the graph of the instance's positions turns too (its
        // open spots, which the spots added here may cover), so that no walk
        // of that graph is lost.
        let pivots = base.turn_pivots();
        let graph =
            crate::regions::graph_of_bodies(inst, space.settings, &positions, &pivots, interrupt)?;
        let all = positions.len();
        let g = graph.space();
        let sg = first_buffer_id(inst.n());
        let clean = (0..all)
            .map(|p| !(0..sg).any(|q| g.centres[q] != g.centres[p] && g.overlap(p, q)))
            .collect();
        let buffers = (sg..all)
            .filter(|&b| graph.position_region[b].is_some())
            .collect();
        let overlapping = (0..all)
            .map(|p| (0..all).filter(|&q| q == p || g.overlap(q, p)).collect())
            .collect();
        Some(BufferedGraph {
            graph,
            buffers,
            clean,
            overlapping,
        })
    }

    /// Number of objects.
    pub fn n(&self) -> usize {
        self.graph.space().n
    }

    /// Buffer candidates for object `o` in arrangement `at`, best first (paper
    /// Sec. VI-C): buffers overlapping no start or goal that `o` can reach now;
    /// then starts of objects already at their goals; then goals not occupied;
    /// then every other free position (buffers overlapping starts or goals, free
    /// starts). Positions that are occupied or overlap an occupied position are
    /// left out; within a tier, reachable ones first. Last come the starts that
    /// objects still stand on: EDFS_DP parks `o` there only once they are free.
    pub fn rank(
        &self,
        at: &[PositionId],
        goals: &[PositionId],
        o: usize,
        dict: &mut PathDictionary,
    ) -> Vec<PositionId> {
        let n = self.n();
        let space = self.graph.space();
        let blocked = |p: PositionId| !self.free_for(at, o, p);
        let forbidden = crate::planners::held_by_others(at, o);
        let mut ranked: Vec<(Tier, bool, PositionId)> = Vec::new();
        let mut listed = vec![false; space.num_positions()];
        let mut consider = |tier: Tier, p: PositionId, dict: &mut PathDictionary| {
            if listed[p] || p == at[o] || p == goals[o] || blocked(p) {
                return;
            }
            listed[p] = true;
            let reach = dict.reachable(&self.graph, at[o], p, &forbidden);
            // A clean buffer counts only when `o` can reach it now.
            let tier = if tier == Tier::CleanBuffer && !reach {
                Tier::Other
            } else {
                tier
            };
            ranked.push((tier, !reach, p));
        };
        for &b in &self.buffers {
            if self.clean[b] {
                consider(Tier::CleanBuffer, b, dict);
            }
        }
        for j in 0..n {
            if j != o && at[j] == goals[j] {
                consider(Tier::LeftStart, j, dict);
            }
        }
        for &g in goals {
            if !at.contains(&g) {
                consider(Tier::FreeGoal, g, dict);
            }
        }
        for p in self.all_candidates(at, goals, o) {
            consider(Tier::Other, p, dict);
        }
        for j in 0..n {
            if j != o && at[j] == j && space.centres[j] != space.centres[goals[j]] && !listed[j] {
                listed[j] = true;
                ranked.push((Tier::LaterStart, true, j));
            }
        }
        ranked.sort_unstable();
        ranked.into_iter().map(|(_, _, p)| p).collect()
    }

    /// Every position `o` could be parked on in `at`: all buffers, starts and
    /// goals other than its own goal that are neither occupied nor overlapping an
    /// occupied position (for the random baselines and the exhaustive search).
    pub fn all_candidates(
        &self,
        at: &[PositionId],
        goals: &[PositionId],
        o: usize,
    ) -> Vec<PositionId> {
        (0..self.graph.space().num_positions())
            .filter(|&p| p != at[o] && p != goals[o] && self.graph.position_region[p].is_some())
            .filter(|&p| self.free_for(at, o, p))
            .collect()
    }

    /// Whether position `p` holds a disc of `o`'s size and is neither held by
    /// an object other than `o` in `at` nor overlapping one that is.
    fn free_for(&self, at: &[PositionId], o: usize, p: PositionId) -> bool {
        // An object stands only on positions of its own size, so the radius
        // of position `q` is that of the object there.
        let space = self.graph.space();
        let near = &self.overlapping[p];
        space.same_kind(p, o)
            && !at
                .iter()
                .enumerate()
                .any(|(j, &q)| j != o && near.contains(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regions::RegionSettings;

    #[test]
    fn ranking_follows_the_papers_tiers() {
        // Three objects in an open room, one clean buffer of the instance's own
        // (no sampled ones). Arrangement: object 1 already at its goal, so its
        // start is free; object 2 still at its start, its goal free.
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 30, "height": 12},
                "starts": [[3, 3], [9, 3], [15, 3]], "goals": [[3, 9], [9, 9], [21, 9]],
                "buffers": [[27, 3]]}"#,
        )
        .unwrap();
        let none = BufferSettings {
            count: 0,
            samples: 0,
            free_space: 0,
            lazy_runs: 0,
        };
        let base = RegionGraph::build(&inst, RegionSettings::default());
        let bg = BufferedGraph::build(&inst, &base, none, &[], 0, &()).unwrap();
        let (n, buffer) = (3, 6);
        let goals: Vec<PositionId> = goal_ids(n).collect();
        let at = vec![0, goals[1], 2];
        let mut dict = PathDictionary::default();
        let ranked = bg.rank(&at, &goals, 0, &mut dict);
        let place = |p: PositionId| ranked.iter().position(|&q| q == p);
        // Tier 0: the clean buffer; tier 1: the start of object 1 (at its goal);
        // tier 2: the free goal of object 2; object 0's own goal and every
        // occupied position are never offered; tier 4 (later): object 2's start.
        assert_eq!(ranked[0], buffer, "{ranked:?}");
        assert!(place(1).unwrap() < place(goals[2]).unwrap(), "{ranked:?}");
        assert_eq!(place(goals[0]), None);
        assert_eq!(place(goals[1]), None);
        assert_eq!(ranked.last(), Some(&2), "{ranked:?}");
    }
}
