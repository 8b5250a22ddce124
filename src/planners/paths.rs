//! The path dictionary `D_pi` (paper Sec. V): what is known about walks between
//! two positions, reused across transition tests.
//!
//! For each (source, target) pair it keeps the interference sets of walks found
//! so far (only minimal ones) and the forbidden sets known to block every walk
//! (only minimal ones). A transition test is first answered from these with bit
//! operations; the region graph is searched only when neither decides. Sets
//! that answer move towards the front of their list, and each list keeps at
//! most `MAX_SETS` (64) sets.

use crate::bitset::PosSet;
use crate::instance::PositionId;
use crate::regions::RegionGraph;
use rustc_hash::FxHashMap;

/// Most sets kept per pair and kind: past it one of the less used ones is
/// forgotten (a cache, so only speed depends on it).
const MAX_SETS: usize = 64;

#[derive(Default, Clone)]
struct Entry {
    found: Vec<PosSet>,
    failed: Vec<PosSet>,
}

/// Memory of walks and of proofs that no walk exists, per pair of positions.
#[derive(Default, Clone)]
pub struct PathDictionary {
    entries: FxHashMap<(u16, u16), Entry>,
    /// Region-graph searches made.
    pub searches: u64,
    /// Tests answered from memory.
    pub hits: u64,
}

impl PathDictionary {
    /// Whether some walk joins `from` and `to` avoiding every `forbidden` position.
    pub fn reachable(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        forbidden: PosSet,
    ) -> bool {
        self.walk_set(graph, from, to, forbidden).is_some()
    }

    /// The interference set of some walk from `from` to `to` avoiding `forbidden`.
    pub fn walk_set(
        &mut self,
        graph: &RegionGraph,
        from: PositionId,
        to: PositionId,
        forbidden: PosSet,
    ) -> Option<PosSet> {
        let e = self.entries.entry((from as u16, to as u16)).or_default();
        if let Some(i) = e.found.iter().position(|s| !s.intersects(&forbidden)) {
            self.hits += 1;
            // Move towards the front: sets that answer often are tried first.
            e.found.swap(i, i / 2);
            return Some(e.found[i / 2]);
        }
        if let Some(i) = e.failed.iter().position(|f| f.is_subset(&forbidden)) {
            self.hits += 1;
            e.failed.swap(i, i / 2);
            return None;
        }
        self.searches += 1;
        match graph.walk(from, to, forbidden) {
            Some(w) => {
                let s = w.interference;
                e.found.retain(|old| !s.is_subset(old));
                e.found.push(s);
                if e.found.len() > MAX_SETS {
                    e.found.swap_remove(MAX_SETS / 2);
                }
                Some(s)
            }
            None => {
                // A superset of a failing forbidden set fails too; keep only minimal ones.
                e.failed.retain(|old| !forbidden.is_subset(old));
                e.failed.push(forbidden);
                if e.failed.len() > MAX_SETS {
                    e.failed.swap_remove(MAX_SETS / 2);
                }
                None
            }
        }
    }

    /// The walk interference sets found so far for a pair.
    pub fn known_sets(&self, from: PositionId, to: PositionId) -> &[PosSet] {
        self.entries
            .get(&(from as u16, to as u16))
            .map(|e| e.found.as_slice())
            .unwrap_or(&[])
    }
}
