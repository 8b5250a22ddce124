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
//! **In the plane** ([`plane_bound`], in every plan's stats) the discs also block each other's ways.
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
//! The feedback vertex set is computed exactly where a work budget allows,
//! and otherwise bounded from below (module `fvs`): still a valid, weaker
//! bound, marked not [`LowerBound::exact`]. Every step runs under the
//! caller's [`Limits`]: the overhand bound always returns (a weaker one when
//! the deadline passes), the in-plane one is `None` when it cannot finish.

mod fvs;

use crate::bitset::PosSet;
use crate::geometry::stand::{Stand, overlapping_stands};
use crate::instance::{Instance, PositionId, goal_id};
use crate::planners::monotone::dfs_dp;
use crate::planners::{Context, Limits};
use crate::regions::{Bound, RegionGraph};
use petgraph::graph::DiGraph;
use serde::Serialize;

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
    lower_bound_within(inst, &Limits::default())
}

/// [`lower_bound`] within `limits`: past the deadline, the feedback vertex
/// set part is what was proved by then (a weaker bound, not
/// [`LowerBound::exact`]).
pub(crate) fn lower_bound_within(inst: &Instance, limits: &Limits) -> LowerBound {
    let moving = inst.moving();
    let g = dependency_graph(
        |i| inst.stand(i, inst.start_pose(i)),
        |i| inst.stand(i, inst.goal_pose(i)),
        &moving,
    );
    let (fvs, exact) = min_fvs_of_graph(&g, limits);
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

/// Search nodes DFS_DP may use (per decomposition) to prove the in-plane
/// bound's monotone term: non-monotone tables of a few dozen objects are
/// proved in a few hundred nodes, and a proof that needs far more than this
/// costs more than one action of bound is worth.
const MONOTONE_BOUND_NODES: u64 = 20_000;

/// Refinement levels of the outer decomposition the in-plane bound may use.
const BOUND_LEVELS: usize = 2;

/// The in-plane lower bound of `ctx`'s instance (see the module doc; at least
/// [`lower_bound`]), on the outer decompositions of its positions (built in
/// `ctx`, and kept there); `None` when `limits` stop it first.
///
/// # Examples
/// ```
/// use rearrange::instance::Instance;
/// use rearrange::planners::{bounds, Context, Limits};
/// // In a corridor one disc wide with a pocket above its middle, two discs
/// // that must pass each other (no goal on the other's start): one parks in
/// // the pocket, one action more than the overhand bound's two.
/// let inst = Instance::from_json(r#"{"radius": 1, "workspace": {"polygon":
///     [[0, 0], [14, 0], [14, 2.2], [8.2, 2.2], [8.2, 5], [6, 5], [6, 2.2], [0, 2.2]]},
///     "starts": [[1.1, 1.1], [11, 1.1]], "goals": [[12.9, 1.1], [3.5, 1.1]]}"#).unwrap();
/// assert_eq!(bounds::lower_bound(&inst).actions, 2);
/// let ctx = Context::new(&inst, 0);
/// assert_eq!(bounds::plane_bound(&ctx, &Limits::default()).unwrap().actions, 3);
/// ```
pub fn plane_bound(ctx: &Context, limits: &Limits) -> Option<LowerBound> {
    let settings = ctx.settings;
    let coarse = ctx.graph_at(settings.coarse_proof_segments(), Bound::Outer, limits)?;
    let inner = ctx.graph(limits)?;
    let levels = settings.proof_levels();
    // Proved cut: the coarse outer graph has no walk; or it has one, the
    // conservative graph has none, and a finer outer graph has none either
    // (the proofs' refinement, its first two levels: the finer ones cost more
    // than the bound is worth). `None`: a graph was not built within the
    // limits.
    let cut = |s, t, forbidden: &PosSet| -> Option<bool> {
        if !coarse.connected(s, t, forbidden) {
            return Some(true);
        }
        if inner.connected(s, t, forbidden) {
            return Some(false);
        }
        for &k in levels.iter().take(BOUND_LEVELS) {
            if !ctx
                .graph_at(k, Bound::Outer, limits)?
                .connected(s, t, forbidden)
            {
                return Some(true);
            }
        }
        Some(false)
    };
    let mut bound = plane_bound_on(ctx.instance, &coarse, cut, limits)?;
    if bound.actions == bound.moving
        && bound.moving > 0
        && dfs_dp::proves_not_monotone(ctx, limits, MONOTONE_BOUND_NODES)?
    {
        bound.actions += 1;
        bound.not_monotone = true;
    }
    Some(bound)
}

/// The in-plane lower bound of `inst` (see the module doc) but the monotone
/// term, at least the overhand one. `outer` is an outer decomposition of the instance's
/// positions (every position on all walks lies on each of its walks); `cut`
/// says whether it is proved that no path joins two positions avoiding the
/// forbidden ones (`None`: not decided within the limits). `None` when
/// `limits` stop it before it is done.
fn plane_bound_on(
    inst: &Instance,
    outer: &RegionGraph,
    mut cut: impl FnMut(PositionId, PositionId, &PosSet) -> Option<bool>,
    limits: &Limits,
) -> Option<LowerBound> {
    let n = inst.n();
    let moving = inst.moving();
    let mut g = dependency_graph(
        |i| inst.stand(i, inst.start_pose(i)),
        |i| inst.stand(i, inst.goal_pose(i)),
        &moving,
    );
    let mut node_of = vec![None; n];
    for (k, &i) in moving.iter().enumerate() {
        node_of[i] = Some(petgraph::graph::NodeIndex::new(k));
    }
    let at_goal: Vec<usize> = (0..n).filter(|&j| inst.stays(j)).collect();
    let at_goal_set: PosSet = at_goal.iter().map(|&j| goal_id(n, j)).collect();
    let mut blockers: Vec<usize> = Vec::new();
    let mut cut_by_others: Vec<usize> = Vec::new();
    let mut orderings = 0;
    for &i in &moving {
        if limits.expired() {
            return None;
        }
        let (s, t) = (i, goal_id(n, i));
        let ni = node_of[i].expect("moving");
        // Every position on all walks lies on this one.
        let Some(walk) = outer.walk(s, t, &PosSet::new()) else {
            continue;
        };
        for q in walk.interference.iter() {
            let (kind, j) = crate::instance::kind_of(n, q);
            if j == i || kind == crate::instance::PositionKind::Buffer {
                continue;
            }
            if !cut(s, t, &PosSet::single(q))? {
                continue;
            }
            match (node_of[j], kind) {
                (None, _) => blockers.push(j),
                (Some(nj), crate::instance::PositionKind::Start) => {
                    g.update_edge(nj, ni, ());
                    orderings += 1;
                }
                (Some(nj), _) => {
                    g.update_edge(ni, nj, ());
                    orderings += 1;
                }
            }
        }
        // With every object at its goal present, some of them must step aside.
        if cut(s, t, &at_goal_set)? {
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
    let mut one_more = false;
    for &i in &cut_by_others {
        if cut(i, goal_id(n, i), &without)? {
            one_more = true;
            break;
        }
    }
    let stepping_aside = blockers.len() + usize::from(one_more);
    let (fvs, exact) = min_fvs_of_graph(&g, limits);
    if limits.expired() {
        return None;
    }
    Some(LowerBound {
        actions: moving.len() + fvs + 2 * stepping_aside,
        moving: moving.len(),
        fvs,
        blockers: stepping_aside,
        orderings,
        exact,
        not_monotone: false,
    })
}

/// The size of a minimum feedback vertex set of `g` within the work
/// budget and `limits`, and whether it is exact (see [`fvs`]).
fn min_fvs_of_graph(g: &DiGraph<usize, ()>, limits: &Limits) -> (usize, bool) {
    let adj: Vec<Vec<usize>> = g
        .node_indices()
        .map(|v| g.neighbors(v).map(|w| w.index()).collect())
        .collect();
    let found = fvs::min_fvs(&adj, fvs::FVS_WORK, limits);
    (found.size, found.exact)
}

/// The dependency graph of `objects` between two arrangements: node `k`
/// stands for `objects[k]`, and an edge `a -> b` says that the target of
/// `objects[b]` overlaps where `objects[a]` stands now (`objects[a]` must leave
/// before `objects[b]` arrives). `here` and `target` give each object's centre
/// in the two arrangements, `radius` each object's radius.
pub(crate) fn dependency_graph(
    here: impl Fn(usize) -> Stand,
    target: impl Fn(usize) -> Stand,
    objects: &[usize],
) -> DiGraph<usize, ()> {
    let mut g: DiGraph<usize, ()> = DiGraph::new();
    let nodes: Vec<_> = objects.iter().map(|&i| g.add_node(i)).collect();
    let standing: Vec<Stand> = objects.iter().map(|&j| here(j)).collect();
    let arriving: Vec<Stand> = objects.iter().map(|&i| target(i)).collect();
    for (a, b) in overlapping_stands(&standing, &arriving) {
        if a != b {
            g.add_edge(nodes[a], nodes[b], ());
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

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
