//! Necessary orderings among pending moves: the pruning of DFS_DP (beyond the
//! paper's Alg. 2, which enumerates every accessible arrangement).
//!
//! Only objects with exactly one pending move take part (the others are left out
//! of the analysis, which only removes obstacles and so keeps every conclusion
//! sound). With `base` the positions surely occupied from now on (objects with no
//! pending move), object `i` must wait for `j` when no walk of `i` avoids `base`
//! and `j`'s current position, and must go before `j` when no walk of `i` avoids
//! `base` and `j`'s target. These orders hold in every completion: a cycle among
//! them, or an object that cannot move even with its predecessors gone and its
//! successors not yet placed, proves the state dead.

use super::schedule::{MoveSet, Schedule};
use crate::bitset::{ObjSet, PosSet};
use crate::planners::dictionary::PathDictionary;
use crate::regions::RegionGraph;

/// `None` when the state `done` of `sched` has no completion (proved); otherwise
/// the moves worth trying next, those that others wait for first: single moves
/// with no predecessor among the necessary orderings, and the next move of every
/// object with several moves left.
///
/// # Complexity
/// O(m^2) walk tests for `m` objects with one pending move, most answered by the
/// path dictionary.
pub fn analyse(
    graph: &RegionGraph,
    sched: &Schedule,
    done: &MoveSet,
    dict: &mut PathDictionary,
) -> Option<Vec<usize>> {
    let n = sched.n;
    let mut pending = vec![0u32; n];
    let mut next_move = vec![usize::MAX; n];
    for (k, m) in sched.moves.iter().enumerate() {
        if !done.contains(k) {
            pending[m.object] += 1;
            if next_move[m.object] == usize::MAX {
                next_move[m.object] = k;
            }
        }
    }
    let at = sched.arrangement(done);
    let mut base = sched.fixed.clone();
    for o in 0..n {
        if pending[o] == 0 {
            base.insert(at[o]);
        }
    }
    let single: Vec<usize> = (0..n).filter(|&o| pending[o] == 1).collect();
    let target = |o: usize| sched.moves[next_move[o]].to;
    let reach = |dict: &mut PathDictionary, i: usize, forbidden: &PosSet| {
        dict.reachable(graph, at[i], target(i), forbidden)
    };
    let mut before = vec![ObjSet::new(); n];
    // Only a position on some walk of `i` can be on all of them: the others
    // are not tested (one walk of each `i` avoiding `base` names the few that
    // can).
    let mut standing = rustc_hash::FxHashMap::default();
    let mut bound_for = rustc_hash::FxHashMap::default();
    for &j in &single {
        standing.insert(at[j], j);
        bound_for.insert(target(j), j);
    }
    for &i in &single {
        let walk = dict.walk_set(graph, at[i], target(i), &base)?;
        for q in walk.iter() {
            if let Some(&j) = standing.get(&q)
                && j != i
                && !reach(dict, i, &base.with(at[j]))
            {
                before[i].insert(j);
            }
            if let Some(&j) = bound_for.get(&q)
                && j != i
                && !reach(dict, i, &base.with(target(j)))
            {
                before[j].insert(i);
            }
        }
    }
    // Transitive closure (Warshall on bit sets) and cycle check.
    for &k in &single {
        let bk = before[k].clone();
        for &i in &single {
            if before[i].contains(k) {
                before[i].union_with(&bk);
            }
        }
    }
    if single.iter().any(|&i| before[i].contains(i)) {
        return None;
    }
    // Strong test: when i moves, its predecessors sit on their targets and its
    // successors where they are now.
    for &i in &single {
        let mut forbidden = base.clone();
        for &j in &single {
            if before[i].contains(j) {
                forbidden.insert(target(j));
            } else if before[j].contains(i) {
                forbidden.insert(at[j]);
            }
        }
        if !reach(dict, i, &forbidden) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::regions::RegionSettings;

    /// A corridor one disc wide: object 0 from x = 2 to `goal0`, object 1 from
    /// x = 8 to `goal1` (position ids: starts 0, 1; goals 2, 3).
    fn corridor(goal0: f64, goal1: f64) -> (Instance, RegionGraph) {
        let inst = Instance::from_json(&format!(
            r#"{{"radius": 1, "workspace": {{"width": 16, "height": 2.5}},
                "starts": [[2, 1.25], [8, 1.25]], "goals": [[{goal0}, 1.25], [{goal1}, 1.25]]}}"#
        ))
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        (inst, g)
    }

    fn root(inst: &Instance, g: &RegionGraph) -> Option<Vec<usize>> {
        let n = inst.n();
        let at: Vec<usize> = (0..n).collect();
        let goals: Vec<usize> = crate::instance::goal_ids(n).collect();
        let sched = Schedule::monotone(&at, &goals, &ObjSet::new());
        analyse(g, &sched, &MoveSet::new(), &mut PathDictionary::default())
    }

    #[test]
    fn an_object_in_the_way_goes_first() {
        // Object 0's path crosses object 1's start; object 1's path crosses
        // object 0's goal: 1 before 0 either way, so only 1's move is offered.
        let (inst, g) = corridor(12.0, 14.5);
        assert_eq!(root(&inst, &g), Some(vec![1]));
    }

    #[test]
    fn a_swap_in_a_corridor_is_proved_dead() {
        // Each path crosses the other's start: a cycle of necessary orderings.
        let (inst, g) = corridor(14.0, 1.2);
        assert_eq!(root(&inst, &g), None);
    }

    #[test]
    fn independent_objects_are_all_offered() {
        // Room enough to pass: no ordering, both moves offered.
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 16, "height": 10},
                "starts": [[2, 2], [8, 2]], "goals": [[14, 8], [2, 8]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        let mut offered = root(&inst, &g).unwrap();
        offered.sort();
        assert_eq!(offered, vec![0, 1]);
    }
}
