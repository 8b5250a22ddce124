//! Turn nodes: where an object of any shape turns in place, joining the
//! layers of two classes of its family in the region graph.
//!
//! A turn node is a region with no shape. It stands for turning about one
//! point `at` from one class's angle to another's (by `delta`, the shorter
//! way when the walls allow it, else the longer), and its interference set
//! holds the positions whose bodies the turning object would meet (exact
//! vertex-edge tests, stricter than the checker's by the planners' safety).
//! It is adjacent to the region holding `at` in each of the two layers, so a
//! walk from a start of one class to a goal of another passes through one.
//!
//! Turns are tried at the anchors of the family's positions (turning where
//! it stands, at its goal or on a parking spot), at a few open spots of
//! each layer (regions that no position covers, largest first) and at the
//! roomiest points of a grid over the workspace: those where the turn meets
//! the fewest positions (a large body rarely turns clear of its neighbours
//! where it stands, and a region's interior point may lie by its edge).

use super::adjacency::RegionIndex;
use super::decompose::{Interrupt, Region};
use super::graph::{RegionGraph, RegionId};
use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::instance::PositionId;
use rustc_hash::FxHashSet;

/// Open spots (points of regions no position covers) tried per layer.
const OPEN_SPOTS: usize = 6;

/// Roomy pivots kept per pair of layers: the grid's points whose turns meet
/// the fewest positions, none meeting a superset of another's.
const ROOMY_PIVOTS: usize = 4;

/// At most this many points of the roomy pivots' grid along the longer side
/// of the workspace (the grid's step is otherwise half the mover's reach).
const ROOMY_GRID: f64 = 16.0;

/// A turn in place.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Turn {
    /// The pivot: the object's reference point while it turns.
    pub(crate) at: Point,
    /// The layers it joins: from the first's class to the second's.
    pub(crate) layers: [usize; 2],
    /// The signed angle turned, going from the first layer to the second.
    pub(crate) delta: f64,
}

impl Turn {
    /// The angle turned when going from layer `from` (one of the two).
    pub(crate) fn delta_from(&self, from: usize) -> f64 {
        if from == self.layers[0] {
            self.delta
        } else {
            -self.delta
        }
    }

    /// The layer reached when going from layer `from`.
    pub(crate) fn other(&self, from: usize) -> usize {
        if from == self.layers[0] {
            self.layers[1]
        } else {
            self.layers[0]
        }
    }
}

impl RegionGraph {
    /// The layers of each family with more than one class: (family, layers).
    fn family_layers(&self) -> Vec<(usize, Vec<usize>)> {
        let mut out: Vec<(usize, Vec<usize>)> = Vec::new();
        for (k, space) in self.layers.iter().enumerate() {
            let Some(sh) = &space.shaped else { continue };
            match out.iter_mut().find(|(f, _)| *f == sh.family) {
                Some((_, v)) => v.push(k),
                None => out.push((sh.family, vec![k])),
            }
        }
        out.retain(|(_, v)| v.len() > 1);
        out
    }

    /// Adds the turn nodes of a graph of bodies (see the module doc), and
    /// turns about the `pivots` given for a family (`(family, point)`);
    /// `None` when interrupted (the graph then lacks turns).
    pub(super) fn add_turns(
        &mut self,
        pivots: &[(usize, Point)],
        interrupt: &dyn Interrupt,
    ) -> Option<()> {
        // The regions holding a pivot, found through an index of the
        // regions with a shape (turn nodes, added below, have none).
        let index = RegionIndex::new(&self.regions);
        for (family, layers) in self.family_layers() {
            let mut spots: Vec<Point> = Vec::new();
            for &k in &layers {
                let space = &self.layers[k];
                spots.extend(
                    (0..space.num_positions())
                        .filter(|&p| space.is_own(p))
                        .map(|p| space.anchors[p]),
                );
            }
            for &k in &layers {
                spots.extend(self.open_spots(k));
            }
            spots.extend(pivots.iter().filter(|(f, _)| *f == family).map(|&(_, q)| q));
            // One turn per place (a start on its own goal, say).
            let mut seen = rustc_hash::FxHashSet::default();
            spots.retain(|q| seen.insert((q.x.to_bits(), q.y.to_bits())));
            for (a, &la) in layers.iter().enumerate() {
                for &lb in &layers[a + 1..] {
                    if interrupt.should_stop() {
                        return None;
                    }
                    let mut known: Vec<Vec<PositionId>> = Vec::new();
                    for &q in &spots {
                        if let Some(t) = self.add_turn_indexed(&index, q, la, lb) {
                            known.push(self.regions[t as usize].interference.iter().collect());
                        }
                    }
                    for q in self.roomy_pivots(la, lb, &index, &known) {
                        self.add_turn_indexed(&index, q, la, lb);
                    }
                }
            }
        }
        Some(())
    }

    /// The region of layer `l` (not a turn node) holding `q`, through
    /// `index`.
    fn holder(&self, index: &RegionIndex, l: usize, q: Point) -> Option<RegionId> {
        let ip = self.space().grid.to_int(q);
        index.candidates(ip).find(|&i| self.region_holds(i, l, ip))
    }

    /// Up to [`ROOMY_PIVOTS`] points of a grid over the workspace about which
    /// the object turns from layer `la`'s class to `lb`'s meeting the fewest
    /// positions (fewest first, then in the grid's order); a point whose turn
    /// meets a superset of what a kept one's or one of `known` (sorted sets,
    /// the turns the pair has already) meets is left out: where the objects
    /// turn clear of the others where they stand, none is added, and every
    /// turn node costs each later spot's cut a test.
    fn roomy_pivots(
        &self,
        la: usize,
        lb: usize,
        index: &RegionIndex,
        known: &[Vec<PositionId>],
    ) -> Vec<Point> {
        let space = &self.layers[la];
        let Some(sh) = space.shaped.as_ref() else {
            return Vec::new();
        };
        let Some(to) = self.layers[lb].shaped.as_ref().map(|s| s.angle) else {
            return Vec::new();
        };
        let Some(ring) = space.walls.rings.first() else {
            return Vec::new();
        };
        let (lo, hi) = crate::geometry::bbox(ring);
        let extent = (hi.x - lo.x).max(hi.y - lo.y);
        let step = (0.5 * sh.reach).max(extent / ROOMY_GRID);
        if step.is_nan() || step <= 0.0 {
            return Vec::new();
        }
        let [short, long] = sh.families.shapes[sh.family]
            .turn_targets(sh.angle, to)
            .map(|t| t - sh.angle);
        let reach = sh.reach + space.disc_radius;
        let mut found: Vec<(Vec<PositionId>, Point)> = Vec::new();
        let columns = ((hi.x - lo.x) / step).floor() as usize;
        let rows = ((hi.y - lo.y) / step).floor() as usize;
        for j in 0..rows {
            for i in 0..columns {
                let q = Point::new(
                    lo.x + (i as f64 + 0.5) * step,
                    lo.y + (j as f64 + 0.5) * step,
                );
                if self.holder(index, la, q).is_none() || self.holder(index, lb, q).is_none() {
                    continue;
                }
                let near =
                    (0..space.num_positions()).filter(|&p| space.centres[p].dist(q) <= reach);
                let near: Vec<PositionId> = near.collect();
                let meets = [short, long]
                    .into_iter()
                    .find_map(|d| sh.turn_meets(q, (sh.angle, sh.angle + d), near.iter().copied()));
                if let Some(mut meets) = meets {
                    meets.sort_unstable();
                    found.push((meets, q));
                }
            }
        }
        // Stable: fewest first, ties in the grid's order.
        found.sort_by_key(|(m, _)| m.len());
        let mut kept: Vec<(Vec<PositionId>, Point)> = Vec::new();
        for (m, q) in found {
            if kept.len() == ROOMY_PIVOTS {
                break;
            }
            let covers = |k: &[PositionId]| k.iter().all(|p| m.binary_search(p).is_ok());
            if !kept.iter().any(|(k, _)| covers(k)) && !known.iter().any(|k| covers(k)) {
                kept.push((m, q));
            }
        }
        kept.into_iter().map(|(_, q)| q).collect()
    }

    /// Up to [`OPEN_SPOTS`] points of layer `k`'s largest regions that no
    /// position covers.
    fn open_spots(&self, k: usize) -> Vec<Point> {
        let mut open: Vec<(f64, RegionId)> = self
            .regions
            .iter()
            .enumerate()
            .filter(|(_, r)| {
                r.layer == k && r.turn.is_none() && r.interference.is_empty() && r.area > 0.0
            })
            .map(|(i, r)| (r.area, i as RegionId))
            .collect();
        open.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        open.into_iter()
            .take(OPEN_SPOTS)
            .filter_map(|(_, r)| self.interior_point(r))
            .collect()
    }

    /// Adds the node of a turn about `q` from layer `la`'s class to `lb`'s,
    /// when `q` lies in both layers' free space and the walls let the object
    /// turn one way or the other; returns it.
    pub(crate) fn add_turn(&mut self, q: Point, la: usize, lb: usize) -> Option<RegionId> {
        let ra = self.locate_in(la, q)?;
        let rb = self.locate_in(lb, q)?;
        self.add_turn_between(q, (la, ra), (lb, rb))
    }

    /// [`RegionGraph::add_turn`] for each `(q, la, lb)` of `turns`, the
    /// regions holding the pivots found through an index; returns the turn
    /// nodes added, `None` when `interrupt` says stop (each turn's exact
    /// test of outlines of many pieces may take milliseconds).
    pub(super) fn add_turns_about(
        &mut self,
        turns: &[(Point, usize, usize)],
        interrupt: &dyn Interrupt,
    ) -> Option<Vec<RegionId>> {
        let index = RegionIndex::new(&self.regions);
        let mut out = Vec::new();
        for &(q, la, lb) in turns {
            if interrupt.should_stop() {
                return None;
            }
            out.extend(self.add_turn_indexed(&index, q, la, lb));
        }
        Some(out)
    }

    /// [`RegionGraph::add_turn`], the regions holding `q` found through
    /// `index`.
    fn add_turn_indexed(
        &mut self,
        index: &RegionIndex,
        q: Point,
        la: usize,
        lb: usize,
    ) -> Option<RegionId> {
        let ra = self.holder(index, la, q)?;
        let rb = self.holder(index, lb, q)?;
        self.add_turn_between(q, (la, ra), (lb, rb))
    }

    /// [`RegionGraph::add_turn`] with the regions `ra` of layer `la` and `rb`
    /// of layer `lb` that hold `q`.
    fn add_turn_between(
        &mut self,
        q: Point,
        (la, ra): (usize, RegionId),
        (lb, rb): (usize, RegionId),
    ) -> Option<RegionId> {
        let space = &self.layers[la];
        let sh = space.shaped.as_ref()?;
        let to = self.layers[lb].shaped.as_ref()?.angle;
        let f = sh.family;
        let [short, long] = sh.families.shapes[f]
            .turn_targets(sh.angle, to)
            .map(|t| t - sh.angle);
        let reach = sh.reach + space.disc_radius;
        let near = |p: PositionId| space.centres[p].dist(q) <= reach;
        let candidates: Vec<PositionId> = (0..space.num_positions()).filter(|&p| near(p)).collect();
        let (delta, meets) = [short, long].into_iter().find_map(|d| {
            sh.turn_meets(q, (sh.angle, sh.angle + d), candidates.iter().copied())
                .map(|m| (d, m))
        })?;
        let ip = space.grid.to_int(q);
        let id = self.regions.len() as RegionId;
        self.regions.push(Region {
            shape: Vec::new(),
            interference: meets.into_iter().collect::<PosSet>(),
            lo: ip,
            hi: ip,
            area: 0.0,
            layer: la,
            turn: Some(Turn {
                at: q,
                layers: [la, lb],
                delta,
            }),
        });
        self.adjacency.push(vec![ra, rb]);
        self.adjacency[id as usize].sort_unstable();
        for r in [ra, rb] {
            let v = &mut self.adjacency[r as usize];
            v.push(id);
            v.sort_unstable();
        }
        Some(id)
    }

    /// The pivots of the graph's turn nodes, with their families (for
    /// [`super::graph_of_bodies`] to turn where this graph turns).
    pub(crate) fn turn_pivots(&self) -> Vec<(usize, Point)> {
        self.regions
            .iter()
            .filter_map(|r| {
                let turn = r.turn.as_ref()?;
                let family = self.layers[turn.layers[0]].shaped.as_ref()?.family;
                Some((family, turn.at))
            })
            .collect()
    }

    /// After position `p` was cut into the layers `mask` names, in a graph
    /// of bodies: the turns of those layers that its body would meet list
    /// it, the turns whose regions were cut (`split`) are joined to the
    /// pieces (`changed`), and (on its `first` cut) turns are added at
    /// `p`'s anchor. Returns the turn nodes that now list `p`.
    pub(super) fn update_turns(
        &mut self,
        p: PositionId,
        split: &FxHashSet<RegionId>,
        changed: &[RegionId],
        mask: &[bool],
        first: bool,
    ) -> Vec<RegionId> {
        let mut covered = Vec::new();
        let turns: Vec<RegionId> = (0..self.regions.len() as RegionId)
            .filter(|&t| self.regions[t as usize].turn.is_some())
            .collect();
        for &t in &turns {
            let turn = self.regions[t as usize].turn.clone().expect("a turn node");
            let [la, lb] = turn.layers;
            let space = &self.layers[la];
            let sh = space.shaped.as_ref().expect("a layer of bodies");
            // A turn joins two layers of one family, cut together.
            if mask[la]
                && space.centres[p].dist(turn.at) <= sh.reach + space.disc_radius
                && sh
                    .turn_meets(turn.at, (sh.angle, sh.angle + turn.delta), [p])
                    .is_none_or(|m| !m.is_empty())
            {
                self.regions[t as usize].interference.insert(p);
                covered.push(t);
            }
            // Joined to a region that was cut: to the piece holding the pivot.
            let ends = self.adjacency[t as usize].clone();
            if ends.iter().any(|r| split.contains(r)) {
                for r in ends {
                    self.adjacency[r as usize].retain(|&x| x != t);
                }
                let mut joined = Vec::new();
                for l in [la, lb] {
                    let holder = self
                        .locate_among(turn.at, l, changed)
                        .or_else(|| self.locate_in(l, turn.at));
                    joined.extend(holder);
                }
                for &r in &joined {
                    let v = &mut self.adjacency[r as usize];
                    v.push(t);
                    v.sort_unstable();
                }
                joined.sort_unstable();
                self.adjacency[t as usize] = joined;
            }
        }
        // Turns at the new position, for a body of a family with classes
        // in more than one layer.
        if let Some(k) = self.own_layer(p).filter(|_| first) {
            let family = self.layers[k].mover_family();
            let others: Vec<usize> = (0..self.layers.len())
                .filter(|&l| l != k && self.layers[l].mover_family() == family)
                .collect();
            let q = self.layers[k].anchors[p];
            for l in others {
                self.add_turn(q, k, l);
            }
        }
        covered
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{GenerateSpec, generate};
    use crate::geometry::shape::Shape;
    use crate::regions::{Bound, RegionSettings, shaped};
    use std::cell::Cell;

    /// Counts the questions; says stop from the `stop_at`-th on.
    struct Countdown {
        asked: Cell<u64>,
        stop_at: u64,
    }

    impl Interrupt for Countdown {
        fn should_stop(&self) -> bool {
            self.asked.set(self.asked.get() + 1);
            self.asked.get() >= self.stop_at
        }
    }

    #[test]
    fn a_stop_while_the_turns_are_added_ends_the_build() {
        let inst = generate(&GenerateSpec {
            objects: 6,
            density: 0.2,
            seed: 3,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: vec![
                (Shape::Rectangle([2.0, 0.8]), 1.0),
                (Shape::Ellipse([1.2, 0.6]), 1.0),
            ],
        })
        .unwrap();
        let settings = RegionSettings::default();
        // The questions the layers alone ask.
        let never = Countdown {
            asked: Cell::new(0),
            stop_at: u64::MAX,
        };
        let layers = shaped::body_layers(&inst, settings, &never).expect("not stopped");
        let mut g = RegionGraph::build_layers(layers, &never).expect("not stopped");
        let for_layers = never.asked.get();
        assert!(g.add_turns(&[], &never).is_some());
        assert!(never.asked.get() > for_layers, "adding turns asks too");
        let turns = g.regions.iter().filter(|r| r.turn.is_some()).count();
        assert!(turns > 0);
        // A stop raised once the layers are done ends the build there.
        let late = Countdown {
            asked: Cell::new(0),
            stop_at: for_layers + 1,
        };
        assert!(RegionGraph::of_instance(&inst, settings, Bound::Inner, &late).is_none());
        let built = RegionGraph::of_instance(&inst, settings, Bound::Inner, &()).unwrap();
        assert_eq!(
            built.regions.iter().filter(|r| r.turn.is_some()).count(),
            turns
        );
    }

    /// What the turn about `q` from layer `la`'s class to `lb`'s meets (the
    /// shorter way when the walls allow it), `None` when the walls do not
    /// let it turn.
    fn meets(g: &RegionGraph, q: Point, la: usize, lb: usize) -> Option<Vec<usize>> {
        let sh = g.layers[la].shaped.as_ref().unwrap();
        let to = g.layers[lb].shaped.as_ref().unwrap().angle;
        let everyone = 0..g.layers[la].num_positions();
        sh.families.shapes[sh.family]
            .turn_targets(sh.angle, to)
            .into_iter()
            .find_map(|t| sh.turn_meets(q, (sh.angle, t), everyone.clone()))
    }

    #[test]
    fn roomy_pivots_lie_in_both_layers_turn_there_and_none_meets_more_than_another() {
        // Sticks packed at density 0.35: most places where one turns meet
        // its neighbours.
        for seed in [1, 2, 3] {
            let inst = generate(&GenerateSpec {
                objects: 10,
                density: 0.35,
                seed,
                workspace_width: None,
                sizes: Vec::new(),
                shapes: vec![(Shape::Rectangle([3.0, 0.6]), 1.0)],
            })
            .unwrap();
            let g = RegionGraph::build(&inst, RegionSettings::default());
            let index = RegionIndex::new(&g.regions);
            let mut pairs = 0;
            for (_, layers) in g.family_layers() {
                for (a, &la) in layers.iter().enumerate() {
                    for &lb in &layers[a + 1..] {
                        let pivots = g.roomy_pivots(la, lb, &index, &[]);
                        assert!(pivots.len() <= ROOMY_PIVOTS);
                        let sets: Vec<Vec<usize>> = pivots
                            .iter()
                            .map(|&q| {
                                assert!(
                                    g.locate_in(la, q).is_some() && g.locate_in(lb, q).is_some()
                                );
                                meets(&g, q, la, lb).expect("the walls let it turn")
                            })
                            .collect();
                        // Fewest first; none a superset of one before it.
                        for (i, later) in sets.iter().enumerate() {
                            for earlier in &sets[..i] {
                                assert!(earlier.len() <= later.len());
                                assert!(!earlier.iter().all(|p| later.contains(p)), "seed {seed}");
                            }
                        }
                        // Each is a turn node of the graph, unless the pair
                        // turned elsewhere meeting no more than it would.
                        for (&q, set) in pivots.iter().zip(&sets) {
                            let pair: Vec<&Region> = g
                                .regions
                                .iter()
                                .filter(|r| r.turn.as_ref().is_some_and(|t| t.layers == [la, lb]))
                                .collect();
                            let here = pair.iter().any(|r| r.turn.as_ref().unwrap().at == q);
                            let as_good = pair
                                .iter()
                                .any(|r| r.interference.iter().all(|p| set.contains(&p)));
                            assert!(here || as_good, "seed {seed}: pivot {q:?}");
                        }
                        pairs += usize::from(!pivots.is_empty());
                    }
                }
            }
            assert!(pairs > 0, "seed {seed}: some pair has roomy pivots");
        }
    }

    #[test]
    fn every_tetromino_of_a_public_table_turns_somewhere_meeting_at_most_two_positions() {
        // The first eight-tetromino table of HeteTORO: turning where a
        // tetromino stands, at its goal or at an open region's point met
        // three or four others for two of them; among the roomy pivots each
        // finds a place that meets at most two.
        let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../shared/datasets/hetetoro-objects");
        let file = dir.join("Tetris0/Density=0.00/numObjs=8/0_8_0.00.json");
        if !file.is_file() {
            assert!(
                std::env::var_os("REARRANGE_REQUIRE_HETETORO").is_none(),
                "REARRANGE_REQUIRE_HETETORO is set but there are no HeteTORO tables at {}",
                dir.display()
            );
            eprintln!("SKIPPED: no HeteTORO tables at {}", dir.display());
            return;
        }
        let inst = crate::instance::Instance::load_hetetoro(&file, None).unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let n = inst.n();
        for o in 0..n {
            let (ls, lt) = (g.layer_index(o), g.layer_index(n + o));
            let fewest = g
                .regions
                .iter()
                .filter(|r| {
                    r.turn
                        .as_ref()
                        .is_some_and(|t| t.layers == [ls, lt] || t.layers == [lt, ls])
                })
                .map(|r| {
                    r.interference
                        .iter()
                        .filter(|&p| p != o && p != n + o)
                        .count()
                })
                .min();
            assert!(fewest.is_some_and(|k| k <= 2), "object {o}: {fewest:?}");
        }
    }
}
