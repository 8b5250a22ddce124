//! [`solve`]: one planner run on a context, its plan checked and its stats
//! completed; [`monotone_decision`] for the generator's classification.

use super::{Context, Limits, Outcome, Planner, bounds, config_of, monotone};
use crate::instance::Instance;
use crate::plan::{Plan, Stats, Status, check};
use std::time::Instant;

/// Runs `planner` and returns a plan that is `solved` only if it passes [`check`].
///
/// A solved outcome whose actions fail the checker (which would be a defect of
/// this crate) is reported as `exhausted` with the checker's message as reason.
pub fn solve(planner: &dyn Planner, ctx: &Context, limits: &Limits) -> Plan {
    let t0 = Instant::now();
    let mut out = match ctx.infeasible_within(limits) {
        Some(proof) => {
            let mut out = Outcome::unsolved(Status::Infeasible).reason(proof.reason.clone());
            out.stats.culprits = Some(proof.culprits.clone());
            out
        }
        None => planner.solve(ctx, limits),
    };
    if out.status == Status::Solved {
        let draft = Plan {
            status: Status::Solved,
            planner: planner.name().into(),
            actions: std::mem::take(&mut out.actions),
            stats: Stats::default(),
        };
        match check(ctx.instance, &draft) {
            Ok(()) => out.actions = draft.actions,
            Err(e) => {
                out.status = Status::Exhausted;
                out.stats.reason = Some(format!("the checker rejected the plan: {e}"));
            }
        }
    } else {
        out.actions.clear();
    }
    let mut stats = out.stats;
    let solved_in = (out.status == Status::Solved).then_some(out.actions.len());
    let known = (stats.lower_bound, stats.plane_lower_bound);
    (stats.lower_bound, stats.plane_lower_bound) =
        bounds_within(ctx, limits, stats.nodes, solved_in, known);
    stats.time_s = Some(t0.elapsed().as_secs_f64());
    if stats.regions.is_none() {
        stats.regions = ctx.built_graph().map(|g| g.len());
    }
    stats.config = Some(config_of(&ctx.run_config(planner)));
    stats.version = Some(env!("CARGO_PKG_VERSION").to_string());
    let mut plan = Plan {
        status: out.status,
        planner: planner.name().into(),
        actions: out.actions,
        stats,
    };
    if plan.status == Status::Solved {
        plan.stats.actions = Some(plan.actions.len());
        plan.stats.buffers = Some(plan.buffers_used());
    }
    plan
}

/// The overhand and in-plane bounds of a run that spent `nodes` of `limits`'
/// budget and made a plan of `solved_in` actions, if any: those the planner
/// reported (`known`), and those computed within what is left of the limits.
/// A bound the limits do not leave room for is left out (`None`), never
/// waited for.
fn bounds_within(
    ctx: &Context,
    limits: &Limits,
    nodes: Option<u64>,
    solved_in: Option<usize>,
    known: (Option<usize>, Option<usize>),
) -> (Option<usize>, Option<usize>) {
    let left = limits.after(nodes.unwrap_or(0));
    let spent = limits.max_nodes.is_some_and(|m| nodes.unwrap_or(0) >= m);
    let room = !spent && !left.expired();
    let overhand = known.0.or_else(|| {
        room.then(|| bounds::lower_bound_within(ctx.instance, &left))
            .filter(|_| !left.expired())
            .map(|b| b.actions)
    });
    // A plan that meets the overhand bound meets every bound: no outer
    // decomposition is needed to say so.
    if overhand.is_some() && solved_in == overhand {
        return (overhand, overhand);
    }
    let plane = known.1.or_else(|| {
        room.then(|| bounds::plane_bound(ctx, &left))
            .flatten()
            .map(|b| b.actions)
    });
    (overhand, plane)
}

/// Whether `inst` has a monotone plan, decided by DFS_DP within `limits`
/// (`None` when undecided: limit reached or no exact path realised).
pub fn monotone_decision(inst: &Instance, limits: &Limits) -> Option<bool> {
    let ctx = Context::new(inst, 0);
    match solve(&monotone::dfs_dp::DfsDp::default(), &ctx, limits).status {
        Status::Solved => Some(true),
        Status::NotMonotone => Some(false),
        _ => None,
    }
}
