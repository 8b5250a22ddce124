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
//!
//! The same facts say which objects could rescue a dead state with stops
//! elsewhere on their way home ([`detours`]): the orderings among the other
//! objects do not depend on them, so together they meet every cycle, and
//! hold each stuck object or one ordered with it.

use super::schedule::{MoveSet, Schedule};
use crate::bitset::{ObjSet, PosSet};
use crate::instance::PositionId;
use crate::planners::Limits;
use crate::planners::dictionary::PathDictionary;
use crate::regions::RegionGraph;

/// What the analysis of a state concluded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Analysis {
    /// Proved: the state has no completion.
    Dead,
    /// The moves worth trying next (see [`analyse`]).
    Order(Vec<usize>),
    /// The limits stopped the analysis: nothing is proved.
    Stopped,
}

/// Why the orderings of a state were not derived.
enum Halt {
    /// Proved dead (an object with one move left has no walk at all).
    Dead,
    /// The limits stopped the derivation.
    Stopped,
}

/// Which objects could give a dead state a completion by stops elsewhere:
/// see [`detours`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Detour {
    /// None: no stops of at most the objects allowed give the state a
    /// completion.
    Dead,
    /// Nothing is proved: any object may stop (or none needs to).
    Any,
    /// Only these objects may be among those that stop.
    Only(ObjSet),
}

/// A state's necessary orderings and what they were derived from.
struct Orderings {
    /// Where each object stands.
    at: Vec<PositionId>,
    /// Positions surely occupied from now on.
    base: PosSet,
    /// Pending moves per object.
    pending: Vec<u32>,
    /// Each object's next pending move (`usize::MAX`: none).
    next_move: Vec<usize>,
    /// Objects with exactly one pending move.
    single: Vec<usize>,
    /// `before[i]`: the objects whose moves must come before `i`'s.
    before: Vec<ObjSet>,
}

impl Orderings {
    /// The orderings of state `done` of `sched`, closed under transitivity
    /// when `closed`; [`Halt::Dead`] when some object with one move left has
    /// no walk at all avoiding `base`.
    fn of(
        graph: &RegionGraph,
        sched: &Schedule,
        done: &MoveSet,
        dict: &mut PathDictionary,
        limits: &Limits,
        closed: bool,
    ) -> Result<Orderings, Halt> {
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
            if limits.expired() {
                return Err(Halt::Stopped);
            }
            let (from, to) = (at[i], target(i));
            let walk = dict.walk_set(graph, from, to, &base).ok_or(Halt::Dead)?;
            for q in walk.iter() {
                if let Some(&j) = standing.get(&q)
                    && j != i
                    && !dict.reachable(graph, from, to, &base.with(at[j]))
                {
                    before[i].insert(j);
                }
                if let Some(&j) = bound_for.get(&q)
                    && j != i
                    && !dict.reachable(graph, from, to, &base.with(target(j)))
                {
                    before[j].insert(i);
                }
            }
        }
        let mut ord = Orderings {
            at,
            base,
            pending,
            next_move,
            single,
            before,
        };
        if closed {
            ord.close(limits)?;
        }
        Ok(ord)
    }

    /// Closes `before` under transitivity (Warshall on bit sets).
    fn close(&mut self, limits: &Limits) -> Result<(), Halt> {
        for &k in &self.single {
            if limits.expired() {
                return Err(Halt::Stopped);
            }
            let bk = self.before[k].clone();
            for &i in &self.single {
                if self.before[i].contains(k) {
                    self.before[i].union_with(&bk);
                }
            }
        }
        Ok(())
    }

    /// Whether the (closed) orderings put some object before itself.
    fn cyclic(&self) -> bool {
        self.single.iter().any(|&i| self.before[i].contains(i))
    }

    /// Whether `i` cannot move even when its (closed) predecessors sit on
    /// their targets and its successors where they stand now.
    fn stuck(
        &self,
        graph: &RegionGraph,
        sched: &Schedule,
        dict: &mut PathDictionary,
        i: usize,
    ) -> bool {
        let target = |o: usize| sched.moves[self.next_move[o]].to;
        let mut forbidden = self.base.clone();
        for &j in &self.single {
            if self.before[i].contains(j) {
                forbidden.insert(target(j));
            } else if self.before[j].contains(i) {
                forbidden.insert(self.at[j]);
            }
        }
        !dict.reachable(graph, self.at[i], target(i), &forbidden)
    }

    /// Whether the (not closed) orderings among the single objects not in
    /// `skip` have no cycle.
    fn acyclic_without(&self, skip: &[usize]) -> bool {
        // Kahn's algorithm on the objects left.
        let alive: Vec<usize> = (self.single.iter().copied())
            .filter(|o| !skip.contains(o))
            .collect();
        let mut preds: Vec<usize> = alive
            .iter()
            .map(|&i| {
                alive
                    .iter()
                    .filter(|&&j| self.before[i].contains(j))
                    .count()
            })
            .collect();
        let mut ready: Vec<usize> = (0..alive.len()).filter(|&k| preds[k] == 0).collect();
        let mut placed = 0;
        while let Some(k) = ready.pop() {
            placed += 1;
            for (m, &i) in alive.iter().enumerate() {
                if preds[m] > 0 && self.before[i].contains(alive[k]) {
                    preds[m] -= 1;
                    if preds[m] == 0 {
                        ready.push(m);
                    }
                }
            }
        }
        placed == alive.len()
    }
}

/// [`Analysis::Dead`] when the state `done` of `sched` has no completion
/// (proved); otherwise the moves worth trying next, those that others wait for
/// first: single moves with no predecessor among the necessary orderings, and
/// the next move of every object with several moves left.
/// [`Analysis::Stopped`] when `limits` stop it first.
///
/// # Complexity
/// O(m^2) walk tests for `m` objects with one pending move, most answered by the
/// path dictionary.
pub fn analyse(
    graph: &RegionGraph,
    sched: &Schedule,
    done: &MoveSet,
    dict: &mut PathDictionary,
    limits: &Limits,
) -> Analysis {
    let ord = match Orderings::of(graph, sched, done, dict, limits, true) {
        Ok(ord) => ord,
        Err(Halt::Dead) => return Analysis::Dead,
        Err(Halt::Stopped) => return Analysis::Stopped,
    };
    if ord.cyclic() {
        return Analysis::Dead;
    }
    for &i in &ord.single {
        if limits.expired() {
            return Analysis::Stopped;
        }
        if ord.stuck(graph, sched, dict, i) {
            return Analysis::Dead;
        }
    }
    // Objects that others wait for first: they open the most of the search.
    let (single, before) = (&ord.single, &ord.before);
    let waiting = |o: usize| single.iter().filter(|&&i| before[i].contains(o)).count();
    let mut out: Vec<(usize, usize)> = (0..sched.n)
        .filter(|&o| ord.pending[o] > 1 || (ord.pending[o] == 1 && before[o].is_empty()))
        .map(|o| (usize::MAX - waiting(o), ord.next_move[o]))
        .collect();
    out.sort_unstable();
    Analysis::Order(out.into_iter().map(|(_, k)| k).collect())
}

/// For state `done` of `sched`, where every object has at most one move left,
/// which objects could be among at most `k` that make stops elsewhere (moves
/// to other positions, then on to their targets) so that the state has a
/// completion, the objects with no move left staying where they are. The
/// orderings among the other objects hold whatever those do, and only grow
/// for an object none of them is ordered with: the set that stops meets every
/// cycle of the orderings, and holds each stuck object or one of its (closed)
/// predecessors and successors. `Any` when the state passes [`analyse`], or
/// when `limits` stop the derivation (nothing is proved).
///
/// # Complexity
/// That of [`analyse`], plus O(m^(k+2)) for `m` objects with one move left
/// on a state whose orderings have a cycle: meant for small `k`.
pub fn detours(
    graph: &RegionGraph,
    sched: &Schedule,
    done: &MoveSet,
    dict: &mut PathDictionary,
    k: usize,
    limits: &Limits,
) -> Detour {
    let mut ord = match Orderings::of(graph, sched, done, dict, limits, false) {
        Ok(ord) => ord,
        Err(Halt::Dead) => return Detour::Dead,
        Err(Halt::Stopped) => return Detour::Any,
    };
    let direct = ord.before.clone();
    if ord.close(limits).is_err() {
        return Detour::Any;
    }
    let single = ord.single.clone();
    let may: ObjSet = if ord.cyclic() {
        ord.before = direct;
        let breaks = |set: &[usize]| ord.acyclic_without(set);
        (single.iter().copied())
            .filter(|&c| extends(&single, &mut vec![c], k - 1, &breaks))
            .collect()
    } else {
        let mut needs: Vec<ObjSet> = Vec::new();
        for &i in &single {
            if ord.stuck(graph, sched, dict, i) {
                needs.push(
                    (single.iter().copied())
                        .filter(|&j| {
                            j == i || ord.before[i].contains(j) || ord.before[j].contains(i)
                        })
                        .collect(),
                );
            }
        }
        if needs.is_empty() {
            return Detour::Any;
        }
        let hits = |set: &[usize]| needs.iter().all(|r| set.iter().any(|&c| r.contains(c)));
        (single.iter().copied())
            .filter(|&c| extends(&single, &mut vec![c], k - 1, &hits))
            .collect()
    };
    if may.is_empty() {
        Detour::Dead
    } else {
        Detour::Only(may)
    }
}

/// Whether `chosen`, with at most `more` of `from` added, satisfies `valid`
/// (which holds for every superset of a set it holds for).
fn extends(
    from: &[usize],
    chosen: &mut Vec<usize>,
    more: usize,
    valid: &impl Fn(&[usize]) -> bool,
) -> bool {
    if valid(chosen) {
        return true;
    }
    if more == 0 {
        return false;
    }
    for &d in from {
        if chosen.contains(&d) {
            continue;
        }
        chosen.push(d);
        let ok = extends(from, chosen, more - 1, valid);
        chosen.pop();
        if ok {
            return true;
        }
    }
    false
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

    fn root(inst: &Instance, g: &RegionGraph) -> Analysis {
        let n = inst.n();
        let at: Vec<usize> = (0..n).collect();
        let goals: Vec<usize> = crate::instance::goal_ids(n).collect();
        let sched = Schedule::monotone(&at, &goals, &ObjSet::new());
        let none = Limits::default();
        analyse(
            g,
            &sched,
            &MoveSet::new(),
            &mut PathDictionary::default(),
            &none,
        )
    }

    #[test]
    fn an_object_in_the_way_goes_first() {
        // Object 0's path crosses object 1's start; object 1's path crosses
        // object 0's goal: 1 before 0 either way, so only 1's move is offered.
        let (inst, g) = corridor(12.0, 14.5);
        assert_eq!(root(&inst, &g), Analysis::Order(vec![1]));
    }

    #[test]
    fn a_swap_in_a_corridor_is_proved_dead() {
        // Each path crosses the other's start: a cycle of necessary orderings.
        let (inst, g) = corridor(14.0, 1.2);
        assert_eq!(root(&inst, &g), Analysis::Dead);
    }

    fn detour(inst: &Instance, g: &RegionGraph) -> Detour {
        let n = inst.n();
        let at: Vec<usize> = (0..n).collect();
        let goals: Vec<usize> = crate::instance::goal_ids(n).collect();
        let sched = Schedule::monotone(&at, &goals, &ObjSet::new());
        detours(
            g,
            &sched,
            &MoveSet::new(),
            &mut PathDictionary::default(),
            1,
            &Limits::default(),
        )
    }

    #[test]
    fn a_swap_is_rescued_by_either_object_and_two_swaps_by_none() {
        // Ordered, not dead: nothing to rescue.
        let (inst, g) = corridor(12.0, 14.5);
        assert_eq!(detour(&inst, &g), Detour::Any);
        // A swap: a cycle of two, broken by a stop of either.
        let (inst, g) = corridor(14.0, 1.2);
        assert_eq!(
            detour(&inst, &g),
            Detour::Only([0, 1].into_iter().collect())
        );
        // Two swaps in one corridor: two disjoint cycles, no one object breaks both.
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 40, "height": 2.5},
                "starts": [[2, 1.25], [8, 1.25], [22, 1.25], [28, 1.25]],
                "goals": [[14, 1.25], [1.2, 1.25], [34, 1.25], [21.2, 1.25]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        assert_eq!(detour(&inst, &g), Detour::Dead);
    }

    #[test]
    fn an_object_ordered_with_no_other_rescues_nothing() {
        // Object 0 goes right past object 1's goal, object 1 goes left past
        // 0's goal; object 2, in a room of its own, is ordered with neither.
        let inst = Instance::from_json(
            r#"{"radius": 1, "workspace": {"width": 30, "height": 2.5},
                "starts": [[2, 1.25], [12, 1.25], [27, 1.25]],
                "goals": [[9.5, 1.25], [4.5, 1.25], [24, 1.25]],
                "obstacles": [[[19, 0], [20, 0], [20, 2.5], [19, 2.5]]]}"#,
        )
        .unwrap();
        let g = RegionGraph::build(&inst, RegionSettings::default());
        assert_eq!(
            detour(&inst, &g),
            Detour::Only([0, 1].into_iter().collect())
        );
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
        let Analysis::Order(mut offered) = root(&inst, &g) else {
            panic!("the root is alive");
        };
        offered.sort();
        assert_eq!(offered, vec![0, 1]);
    }
}
