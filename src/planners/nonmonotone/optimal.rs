//! The exhaustive optimum (paper Sec. VII-B): the plan with the fewest actions
//! whose objects park only on candidate positions (the sampled and given
//! buffers, the spots of the free space and of `lazy`'s first runs, and every
//! start and goal), by the search of [`super::exhaustive`]; `exhausted` once
//! that search passes [`Optimal::max_extra`] extra actions.

use super::buffers::{BufferSettings, BufferedGraph};
use super::exhaustive::{Deepening, deepen};
use super::{Problem, lazy};
use crate::geometry::Point;
use crate::plan::Status;
use crate::planners::bounds;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings, straight_plan};
use crate::regions::Kind;
use serde::Serialize;
use std::rc::Rc;

/// Settings of the exhaustive search.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Optimal {
    /// Largest number of extra actions tried before answering `exhausted`.
    pub max_extra: u32,
    /// The candidate positions objects may be parked on (besides starts and
    /// goals): the paper's sampled buffers and spots from the free space.
    pub buffers: BufferSettings,
}

/// Free-space spots the exhaustive search considers: enough for a spot in the
/// pockets and beside the gaps of the paper's instances, few enough that the
/// search stays fast on them.
pub(crate) const FREE_SPACE_SPOTS: usize = 24;

/// Runs of `lazy` whose parking spots the exhaustive search considers too: the
/// spots `lazy` finds as moves need them (a pocket the free-space spots miss),
/// so that its plans are among the exhaustive search's.
pub(crate) const LAZY_RUNS: u32 = 2;

impl Default for Optimal {
    fn default() -> Self {
        Optimal {
            max_extra: 4,
            buffers: BufferSettings::with_free_space(FREE_SPACE_SPOTS).with_lazy_runs(LAZY_RUNS),
        }
    }
}

impl Optimal {
    /// The graph of the candidate positions, `lazy`'s spots among them;
    /// `None` when the limits stop its construction.
    pub(crate) fn buffered(&self, ctx: &Context, limits: &Limits) -> Option<Rc<BufferedGraph>> {
        ctx.buffered_with(self.buffers, &lazy::parking_spots, limits)
    }
}

/// Nodes of the DFS_DP search [`Optimal`] tries first.
const MONOTONE_NODES: u64 = 20_000;

/// Nodes of the `lazy` run whose parking spots [`Optimal`] adds to its
/// candidates.
const LAZY_PLAN_NODES: u64 = 20_000;

impl Optimal {
    /// The graph of the candidate positions with the spots where `lazy`'s
    /// plan (a run of at most [`LAZY_PLAN_NODES`] nodes) parks discs added,
    /// when some is not a candidate yet, so that no plan of `lazy`'s has
    /// fewer actions than the optimum; `None` when there is nothing to add
    /// (or on objects of other shapes, whose spots carry an orientation).
    fn with_lazy_plan(
        &self,
        ctx: &Context,
        bg: &BufferedGraph,
        limits: &Limits,
    ) -> Option<Rc<BufferedGraph>> {
        let inst = ctx.instance;
        if inst.is_shaped() {
            return None;
        }
        let plan = lazy::Lazy::default().solve(ctx, &limits.capped(LAZY_PLAN_NODES));
        if plan.status != Status::Solved {
            return None;
        }
        let space = bg.graph.space();
        let known = |at: Point, r: f64| {
            (0..space.num_positions())
                .any(|p| space.radii[p] == r && inst.same_place(space.centres[p], at))
        };
        let mut spots: Vec<(Point, Kind)> = Vec::new();
        for a in &plan.actions {
            let (o, end) = (a.object, *a.path.last()?);
            let r = inst.radius_of(o);
            if inst.same_place(end, inst.goals[o]) || known(end, r) {
                continue;
            }
            if !spots.contains(&(end, Kind::Disc(r))) {
                spots.push((end, Kind::Disc(r)));
            }
        }
        if spots.is_empty() {
            return None;
        }
        let base = ctx.graph(limits)?;
        let mut extra = lazy::parking_spots(base, self.buffers.lazy_runs, limits);
        extra.extend(spots);
        BufferedGraph::build(inst, base, self.buffers, &extra, ctx.seed, limits).map(Rc::new)
    }
}

impl Planner for Optimal {
    planner_settings!(name: "optimal", specs: Specs::EXHAUSTIVE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        // A monotone plan moves each object once, which no plan beats: DFS_DP
        // on the graph of the instance's own positions finds one where the
        // graph with the candidates, cut finer, may not.
        let monotone = crate::planners::monotone::dfs_dp::DfsDp::default()
            .solve(ctx, &limits.capped(MONOTONE_NODES));
        if monotone.status == Status::Solved {
            return monotone.stat("extra_actions", 0);
        }
        let Some(bg) = self.buffered(ctx, limits) else {
            return Outcome::unsolved(Status::Timeout);
        };
        let bg = self.with_lazy_plan(ctx, &bg, limits).unwrap_or(bg);
        let mut prob = Problem::new(ctx, &bg);
        // No plan has fewer extra actions than the in-plane bound proves.
        let bound = bounds::plane_bound(ctx, limits)
            .unwrap_or_else(|| bounds::lower_bound_within(ctx.instance, limits));
        let from = (bound.actions - bound.moving) as u32;
        let (result, nodes) = deepen(&mut prob, from, self.max_extra, limits);
        // A passage exactly one disc wide, which the decomposition loses:
        // straight moves meet the lower bound, so they are optimal.
        let straight = match result {
            Deepening::Found { .. } => None,
            _ => straight_plan(ctx.instance),
        };
        let out = match (result, straight) {
            (Deepening::Found { extra, moves }, _) => {
                prob.finish(&moves).stat("extra_actions", extra)
            }
            (_, Some(actions)) => Outcome::realized(Ok(actions)).stat("extra_actions", 0),
            (Deepening::Stopped, None) if limits.expired() => Outcome::unsolved(Status::Timeout),
            (Deepening::Stopped, None) => {
                Outcome::unsolved(Status::Exhausted).reason("node budget")
            }
            (Deepening::NoneWithin, None) => Outcome::unsolved(Status::Exhausted).reason(format!(
                "no plan with at most {} extra actions among the candidate spots",
                self.max_extra
            )),
        };
        out.on_graph(&bg)
            .stat("graph_searches", prob.dict.searches)
            .stat("dictionary_hits", prob.dict.hits)
            .nodes(nodes)
    }
}
