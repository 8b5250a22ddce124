//! The path dictionary `D_pi` (paper Sec. V): what is known about walks between
//! two positions, reused across transition tests.
//!
//! For each (source, target) pair it keeps the interference sets of walks found
//! so far (only minimal ones) and the forbidden sets known to block every walk
//! (only minimal ones). A transition test is first answered from these with bit
//! operations; the region graph is searched only when neither decides.
//!
//! Invariants: a kept interference set is that of a real walk, so a forbidden
//! set disjoint from it is answered "reachable"; a kept forbidden set blocked
//! every walk, so any superset of it is answered "unreachable". Both answers are
//! exact, never approximations. Sets that answer move towards the front of their
//! list, and each list keeps at most [`MAX_SETS`] sets.
//!
//! The graph may gain positions after a set was kept (a planner's buffer spots,
//! see `RegionGraph::add_position`): a walk found before then may cross the new
//! position's disc without its set saying so, so a found set only answers for
//! forbidden sets among the positions that existed when it was found. A failed
//! set stays true: new positions only cut regions, they never join them.

use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::regions::RegionGraph;
use rustc_hash::FxHashMap;

/// Most sets kept per pair and kind. Past it one of the less used ones is
/// forgotten: the dictionary is a cache, so only speed depends on this, and a
/// list this long already answers most tests of a search from its front.
pub const MAX_SETS: usize = 64;

/// An interference set of a found walk, with the number of positions the graph
/// had then: it speaks only of those.
#[derive(Clone, Debug, PartialEq)]
struct Found {
    set: PosSet,
    positions: usize,
}

#[derive(Default, Clone)]
struct Entry {
    found: Vec<Found>,
    failed: Vec<PosSet>,
}

/// Memory of walks and of proofs that no walk exists, per pair of positions.
#[derive(Default, Clone)]
pub struct PathDictionary {
    entries: FxHashMap<(u32, u32), Entry>,
    /// Region-graph searches made.
    pub searches: u64,
    /// Tests answered from memory.
    pub hits: u64,
    /// Every search that found no walk, when asked for (see
    /// [`PathDictionary::recording`]): kept whole, never evicted.
    log: Option<Vec<(u32, u32, PosSet)>>,
}

/// Keeps `set` in `list`, dropping the sets it dominates (`dominates(a, b)`: `a`
/// makes `b` redundant), and forgets one of the less used sets when the list is
/// full.
fn keep_minimal<T>(list: &mut Vec<T>, set: T, dominates: impl Fn(&T, &T) -> bool) {
    list.retain(|old| !dominates(&set, old));
    list.push(set);
    if list.len() > MAX_SETS {
        list.swap_remove(MAX_SETS / 2);
    }
}

impl PathDictionary {
    /// A dictionary that also records every search that found no walk: the
    /// facts a failed search's verdict rests on, since every answer "no walk"
    /// it gave follows from one of them (a superset of a blocking set blocks).
    pub fn recording() -> Self {
        PathDictionary {
            log: Some(Vec::new()),
            ..Default::default()
        }
    }

    /// The recorded facts: `(from, to, forbidden)` with no walk from `from`
    /// to `to` avoiding `forbidden`; per pair only the minimal sets.
    pub fn failures(&self) -> Vec<(PositionId, PositionId, PosSet)> {
        let mut by_pair: FxHashMap<(u32, u32), Vec<PosSet>> = FxHashMap::default();
        for (f, t, set) in self.log.iter().flatten() {
            let list = by_pair.entry((*f, *t)).or_default();
            if !list.iter().any(|old| old.is_subset(set)) {
                list.retain(|old| !set.is_subset(old));
                list.push(set.clone());
            }
        }
        let mut out: Vec<(PositionId, PositionId, PosSet)> = by_pair
            .into_iter()
            .flat_map(|((f, t), sets)| {
                sets.into_iter()
                    .map(move |s| (f as PositionId, t as PositionId, s))
            })
            .collect();
        out.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)).then(a.2.cmp(&b.2)));
        out
    }

    /// Whether object `o` can move now from where it stands in arrangement `at`
    /// to position `to`: no other object holds `to`, and some walk joins them
    /// avoiding every position the others hold.
    pub fn can_move(
        &mut self,
        graph: &RegionGraph,
        at: &[PositionId],
        o: usize,
        to: PositionId,
    ) -> bool {
        self.can_move_avoiding(graph, at[o], to, &crate::planners::held_by_others(at, o))
    }

    /// [`PathDictionary::can_move`] in an arrangement that keeps the set of
    /// positions it holds.
    pub fn can_move_held(
        &mut self,
        graph: &RegionGraph,
        held: &crate::planners::Held,
        o: usize,
        to: PositionId,
    ) -> bool {
        self.can_move_avoiding(graph, held.at()[o], to, &held.by_others(o))
    }

    /// The rule of [`PathDictionary::can_move`] for an object at `from`, the
    /// others holding `others`.
    fn can_move_avoiding(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        others: &PosSet,
    ) -> bool {
        !others.contains(to) && self.reachable(graph, from, to, others)
    }

    /// Whether some walk joins `from` and `to` avoiding every `forbidden` position.
    pub fn reachable(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
    ) -> bool {
        self.walk_set(graph, from, to, forbidden).is_some()
    }

    /// The interference set of some walk from `from` to `to` avoiding `forbidden`.
    /// It speaks of the positions up to the newest one in `forbidden`: a
    /// position added to the graph later may lie across the walk.
    pub fn walk_set(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
    ) -> Option<PosSet> {
        let newest = forbidden.last().map_or(0, |m| m + 1);
        self.walk_set_since(graph, from, to, forbidden, newest)
    }

    /// As [`PathDictionary::walk_set`], but the set speaks of every position
    /// the graph has now: a position outside it lies across no region of the
    /// walk, so the walk also avoids `forbidden` with that position added.
    pub fn whole_walk_set(
        &mut self,
        graph: &RegionGraph,
        (from, to): (PositionId, PositionId),
        forbidden: &PosSet,
    ) -> Option<PosSet> {
        self.walk_set_since(graph, from, to, forbidden, graph.space().num_positions())
    }

    /// A walk set that speaks of the positions below `newest` (at least those
    /// of `forbidden`).
    fn walk_set_since(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        forbidden: &PosSet,
        newest: usize,
    ) -> Option<PosSet> {
        let e = self.entries.entry((from as u32, to as u32)).or_default();
        if let Some(i) = e
            .found
            .iter()
            .position(|f| newest <= f.positions && !f.set.intersects(forbidden))
        {
            self.hits += 1;
            // Move towards the front: sets that answer often are tried first.
            e.found.swap(i, i / 2);
            return Some(e.found[i / 2].set.clone());
        }
        if let Some(i) = e.failed.iter().position(|f| f.is_subset(forbidden)) {
            self.hits += 1;
            e.failed.swap(i, i / 2);
            return None;
        }
        self.searches += 1;
        match graph.walk_or_separation(from, to, forbidden) {
            Ok(w) => {
                let found = Found {
                    set: w.interference,
                    positions: graph.space().num_positions(),
                };
                let s = found.set.clone();
                // A walk whose set contains another's, known for no more
                // positions, is never needed.
                keep_minimal(&mut e.found, found, |new, old| {
                    new.set.is_subset(&old.set) && new.positions >= old.positions
                });
                Some(s)
            }
            Err(apart) => {
                // A recording keeps the set searched as it is: its facts are
                // checked again on another decomposition, where the part that
                // separates here may not separate.
                let failed = match &mut self.log {
                    Some(log) => {
                        log.push((from as u32, to as u32, forbidden.clone()));
                        forbidden.clone()
                    }
                    None => apart,
                };
                // A superset of a failing forbidden set fails too; keep only minimal ones.
                keep_minimal(&mut e.failed, failed, |new, old| new.is_subset(old));
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_minimal_sets_are_kept_and_the_list_is_capped() {
        let mut list = Vec::new();
        let s = |v: &[usize]| v.iter().copied().collect::<PosSet>();
        let sub = |a: &PosSet, b: &PosSet| a.is_subset(b);
        keep_minimal(&mut list, s(&[1, 2, 3]), sub);
        keep_minimal(&mut list, s(&[4]), sub);
        // {1, 2} makes {1, 2, 3} redundant.
        keep_minimal(&mut list, s(&[1, 2]), sub);
        assert_eq!(list, vec![s(&[4]), s(&[1, 2])]);
        for k in 0..2 * MAX_SETS {
            keep_minimal(&mut list, s(&[100 + k]), sub);
            assert!(list.len() <= MAX_SETS);
        }
        // The newest set is always kept; the front of the list (most used) survives.
        assert!(list.contains(&s(&[100 + 2 * MAX_SETS - 1])));
        assert_eq!(list[0], s(&[4]));
    }

    #[test]
    fn answers_from_memory_match_the_graph() {
        use crate::instance::Instance;
        use crate::regions::RegionSettings;
        // A corridor: object 0 (start 0, goal 2) cannot pass object 1 standing at 1.
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 12, "height": 2.5},
                "starts": [[1.5, 1.25], [6, 1.25]], "goals": [[10.5, 1.25], [3, 1.25]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let mut d = PathDictionary::default();
        let blocked = PosSet::single(1);
        assert!(!d.reachable(&g, 0, 2, &blocked));
        assert!(d.reachable(&g, 0, 2, &PosSet::new()));
        let searches = d.searches;
        // Supersets of a failed set and sets disjoint from a found walk: no new search.
        assert!(!d.reachable(&g, 0, 2, &blocked.with(3)));
        assert!(d.reachable(&g, 0, 2, &PosSet::new()));
        assert_eq!(d.searches, searches);
        assert_eq!(d.hits, 2);
        let set = d.walk_set(&g, 0, 2, &PosSet::new()).unwrap();
        assert!(set.contains(1), "every walk crosses position 1: {set:?}");
    }
}
