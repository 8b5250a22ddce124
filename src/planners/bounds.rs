//! Lower bounds on the actions of every plan.
//!
//! **Overhand** ([`lower_bound`]): each object away from its goal moves at
//! least once, and the objects of a minimum feedback vertex set of the
//! dependency graph at least twice (Han et al., IJRR 2018, for overhand
//! rearrangement; it holds in the plane too, where every overhand constraint
//! still applies). The dependency graph has an edge `j -> i` when `i`'s goal
//! overlaps `j`'s start (`j` must leave before `i` arrives): on a cycle, some
//! object must be put down somewhere else first.
//!
//! **In the plane** (`plane_bound`, in every plan's stats) the discs also block each other's ways.
//! Two facts are proved on the outer decomposition, whose free space contains
//! the true one (so "no walk there" means no path at all), with every other
//! disc removed:
//!
//! - when every walk of `i` crosses `j`'s start, an `i` moved once goes after
//!   a `j` moved once has left (edge `j -> i`); when it crosses `j`'s goal, it
//!   goes before `j` arrives (edge `i -> j`). The argument of the overhand bound
//!   holds with these edges added: objects moved once follow an order that
//!   respects every edge among them, so the others form a feedback vertex set;
//! - an object whose start is its goal need not move, but when it lies on
//!   every walk of an object that must move, it leaves and comes back (two
//!   actions). And when the objects at their goals that must move so are not
//!   enough, the others still cutting some object's way (all of them present)
//!   send one more away and back.
//!
//! - when those terms leave room for a plan that moves every object once
//!   (the bound equals the objects away from their goals), DFS_DP, complete
//!   for such plans, proves on the outer decomposition that there is none:
//!   some object moves twice, one action more (within a node budget; without
//!   a proof, no term).
//!
//! The feedback vertex set is computed exactly per strongly connected part by
//! iterative deepening within a node budget; past the budget the bound keeps
//! the size proved impossible plus one, which is still a valid (weaker) bound.

use crate::bitset::PosSet;
use crate::geometry::Point;
use crate::instance::{Instance, PositionId, discs_overlap, goal_id};
use crate::regions::RegionGraph;
use petgraph::algo::tarjan_scc;
use petgraph::graph::DiGraph;
use serde::Serialize;

/// Search nodes the exact feedback vertex set may use per part: enough for the
/// parts of random tables at density 0.3 (a few dozen objects), a few
/// milliseconds at most.
const FVS_NODES: u64 = 200_000;

/// A lower bound on the number of actions of any plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct LowerBound {
    /// The bound.
    pub actions: usize,
    /// Objects away from their goals.
    pub moving: usize,
    /// The feedback vertex set part: at least this many objects move twice.
    pub fvs: usize,
    /// Objects at their goals that must leave and come back (two actions
    /// each); 0 for the overhand bound.
    pub blockers: usize,
    /// Edges the walks added to the dependency graph; 0 for the overhand bound.
    pub orderings: usize,
    /// Whether the feedback vertex set is the exact minimum (otherwise a bound).
    pub exact: bool,
    /// Proved that no plan moves each object at most once (DFS_DP, on the
    /// outer decomposition), where the other terms allow one: one action
    /// more. `false` for the overhand bound.
    pub not_monotone: bool,
}

/// The overhand lower bound of `inst`.
///
/// # Examples
/// ```
/// use rearrange::instance::Instance;
/// use rearrange::planners::bounds::lower_bound;
/// // Two discs swapping places: a 2-cycle, one of them must be put aside.
/// let inst = Instance::from_json(r#"{"radius": 1, "workspace": {"width": 10, "height": 4},
///     "starts": [[2, 2], [5, 2]], "goals": [[5, 2], [2, 2]]}"#).unwrap();
/// assert_eq!(lower_bound(&inst).actions, 3);
/// ```
pub fn lower_bound(inst: &Instance) -> LowerBound {
    let moving = moving_objects(inst);
    let g = dependency_graph(
        |i| inst.starts[i],
        |i| inst.goals[i],
        &moving,
        |i| inst.radius_of(i),
    );
    let (fvs, exact) = min_fvs_of_graph(&g);
    LowerBound {
        actions: moving.len() + fvs,
        moving: moving.len(),
        fvs,
        blockers: 0,
        orderings: 0,
        exact,
        not_monotone: false,
    }
}

/// The in-plane lower bound of `inst` (see the module doc), at least the
/// overhand one. `outer` is an outer decomposition of the instance's
/// positions (every position on all walks lies on each of its walks); `cut`
/// says whether it is proved that no path joins two positions avoiding the
/// forbidden ones.
pub(crate) fn plane_bound(
    inst: &Instance,
    outer: &RegionGraph,
    mut cut: impl FnMut(PositionId, PositionId, &PosSet) -> bool,
) -> LowerBound {
    let n = inst.n();
    let moving = moving_objects(inst);
    let mut g = dependency_graph(
        |i| inst.starts[i],
        |i| inst.goals[i],
        &moving,
        |i| inst.radius_of(i),
    );
    let node = |i: usize| {
        moving
            .iter()
            .position(|&m| m == i)
            .map(petgraph::graph::NodeIndex::new)
    };
    let at_goal: Vec<usize> = (0..n)
        .filter(|&j| inst.starts[j] == inst.goals[j])
        .collect();
    let at_goal_set: PosSet = at_goal.iter().map(|&j| goal_id(n, j)).collect();
    let mut blockers: Vec<usize> = Vec::new();
    let mut cut_by_others: Vec<usize> = Vec::new();
    let mut orderings = 0;
    for &i in &moving {
        let (s, t) = (i, goal_id(n, i));
        // Every position on all walks lies on this one.
        let Some(walk) = outer.walk(s, t, &PosSet::new()) else {
            continue;
        };
        for q in walk.interference.iter() {
            let (kind, j) = crate::instance::kind_of(n, q);
            if j == i || kind == crate::instance::PositionKind::Buffer {
                continue;
            }
            if !cut(s, t, &PosSet::single(q)) {
                continue;
            }
            match (node(j), kind) {
                (None, _) => blockers.push(j),
                (Some(nj), crate::instance::PositionKind::Start) => {
                    g.update_edge(nj, node(i).expect("moving"), ());
                    orderings += 1;
                }
                (Some(nj), _) => {
                    g.update_edge(node(i).expect("moving"), nj, ());
                    orderings += 1;
                }
            }
        }
        // With every object at its goal present, some of them must step aside.
        if cut(s, t, &at_goal_set) {
            cut_by_others.push(i);
        }
    }
    blockers.sort_unstable();
    blockers.dedup();
    // One more object at its goal moves when those that must are not enough
    // for some object's way.
    let without: PosSet = at_goal
        .iter()
        .filter(|j| !blockers.contains(j))
        .map(|&j| goal_id(n, j))
        .collect();
    let one_more = cut_by_others
        .iter()
        .any(|&i| cut(i, goal_id(n, i), &without));
    let stepping_aside = blockers.len() + usize::from(one_more);
    let (fvs, exact) = min_fvs_of_graph(&g);
    LowerBound {
        actions: moving.len() + fvs + 2 * stepping_aside,
        moving: moving.len(),
        fvs,
        blockers: stepping_aside,
        orderings,
        exact,
        not_monotone: false,
    }
}

/// Objects away from their goals.
fn moving_objects(inst: &Instance) -> Vec<usize> {
    (0..inst.n())
        .filter(|&i| inst.starts[i] != inst.goals[i])
        .collect()
}

/// The size of a minimum feedback vertex set of `g` (summed over its
/// strongly connected parts), and whether it is exact.
fn min_fvs_of_graph(g: &DiGraph<usize, ()>) -> (usize, bool) {
    let mut fvs = 0;
    let mut exact = true;
    for part in tarjan_scc(g) {
        if part.len() < 2 {
            continue;
        }
        let index: Vec<usize> = part.iter().map(|v| v.index()).collect();
        let local = |v: usize| index.iter().position(|&u| u == v);
        let adj: Vec<Vec<usize>> = index
            .iter()
            .map(|&v| {
                g.neighbors(petgraph::graph::NodeIndex::new(v))
                    .filter_map(|w| local(w.index()))
                    .collect()
            })
            .collect();
        let (k, done) = min_fvs(&adj, FVS_NODES);
        fvs += k;
        exact &= done;
    }
    (fvs, exact)
}

/// The dependency graph of `objects` between two arrangements: node `k`
/// stands for `objects[k]`, and an edge `a -> b` says that the target of
/// `objects[b]` overlaps where `objects[a]` stands now (`objects[a]` must leave
/// before `objects[b]` arrives). `here` and `target` give each object's centre
/// in the two arrangements, `radius` each object's radius.
pub(crate) fn dependency_graph(
    here: impl Fn(usize) -> Point,
    target: impl Fn(usize) -> Point,
    objects: &[usize],
    radius: impl Fn(usize) -> f64,
) -> DiGraph<usize, ()> {
    let mut g: DiGraph<usize, ()> = DiGraph::new();
    let nodes: Vec<_> = objects.iter().map(|&i| g.add_node(i)).collect();
    for (a, &j) in objects.iter().enumerate() {
        for (b, &i) in objects.iter().enumerate() {
            if i != j && discs_overlap(target(i), radius(i), here(j), radius(j)) {
                g.add_edge(nodes[a], nodes[b], ());
            }
        }
    }
    g
}

/// The size of a minimum feedback vertex set of the digraph `adj`, and whether
/// it is exact (otherwise a lower bound: every smaller size was proved
/// impossible before the node budget ran out).
fn min_fvs(adj: &[Vec<usize>], budget: u64) -> (usize, bool) {
    let m = adj.len();
    let mut nodes = 0u64;
    for k in 0..=m {
        let mut removed = vec![false; m];
        match fvs_within(adj, &mut removed, k, &mut nodes, budget) {
            Some(true) => return (k, true),
            Some(false) => {}
            None => return (k, false),
        }
    }
    (m, true)
}

/// Whether removing at most `k` more vertices breaks every cycle; `None` when
/// the node budget runs out.
fn fvs_within(
    adj: &[Vec<usize>],
    removed: &mut [bool],
    k: usize,
    nodes: &mut u64,
    budget: u64,
) -> Option<bool> {
    *nodes += 1;
    if *nodes > budget {
        return None;
    }
    let Some(cycle) = shortest_cycle(adj, removed) else {
        return Some(true);
    };
    if k == 0 {
        return Some(false);
    }
    // One vertex of the cycle is in every feedback vertex set.
    for &v in &cycle {
        removed[v] = true;
        let r = fvs_within(adj, removed, k - 1, nodes, budget);
        removed[v] = false;
        match r {
            Some(false) => {}
            other => return other,
        }
    }
    Some(false)
}

/// A shortest cycle among the vertices not removed (breadth-first from each
/// vertex), as its vertex list.
fn shortest_cycle(adj: &[Vec<usize>], removed: &[bool]) -> Option<Vec<usize>> {
    let m = adj.len();
    let mut best: Option<Vec<usize>> = None;
    let mut parent = vec![usize::MAX; m];
    for s in (0..m).filter(|&v| !removed[v]) {
        parent.iter_mut().for_each(|p| *p = usize::MAX);
        let mut queue = std::collections::VecDeque::from([s]);
        parent[s] = s;
        let mut found = None;
        'bfs: while let Some(v) = queue.pop_front() {
            for &w in &adj[v] {
                if removed[w] {
                    continue;
                }
                if w == s {
                    found = Some(v);
                    break 'bfs;
                }
                if parent[w] == usize::MAX {
                    parent[w] = v;
                    queue.push_back(w);
                }
            }
        }
        if let Some(last) = found {
            let mut cycle = vec![last];
            let mut v = last;
            while v != s {
                v = parent[v];
                cycle.push(v);
            }
            if best.as_ref().is_none_or(|b| cycle.len() < b.len()) {
                let short = cycle.len() == 1;
                best = Some(cycle);
                if short {
                    break;
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feedback_vertex_sets_of_small_graphs() {
        // Two disjoint 2-cycles need two vertices; a triangle with a chord one.
        let two = vec![vec![1], vec![0], vec![3], vec![2]];
        assert_eq!(min_fvs(&two, 1000), (2, true));
        let chorded = vec![vec![1], vec![2, 0], vec![0]];
        assert_eq!(min_fvs(&chorded, 1000), (1, true));
        let acyclic = vec![vec![1], vec![2], vec![]];
        assert_eq!(min_fvs(&acyclic, 1000), (0, true));
        // Out of budget: a valid but weaker bound.
        let (k, exact) = min_fvs(&two, 2);
        assert!(!exact && k <= 2);
    }

    #[test]
    fn a_ring_of_goals_needs_one_buffer() {
        // Each goal on the next object's start: one 5-cycle.
        let pts: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 5.0;
                [10.0 + 3.0 * a.cos(), 10.0 + 3.0 * a.sin()]
            })
            .collect();
        let goals: Vec<[f64; 2]> = (0..5).map(|k| pts[(k + 1) % 5]).collect();
        let text = serde_json::json!({"radius": 1.0, "workspace": {"width": 20.0, "height": 20.0},
            "starts": pts, "goals": goals});
        let inst = Instance::from_json(&text.to_string()).unwrap();
        let lb = lower_bound(&inst);
        assert_eq!((lb.actions, lb.moving, lb.fvs, lb.exact), (6, 5, 1, true));
    }
}
