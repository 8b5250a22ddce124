//! [`solve`]: one planner run on a context, its plan checked and its stats
//! completed; [`monotone_decision`] for the generator's classification.

use super::{Context, Limits, Outcome, Planner, config_of, monotone};
use crate::instance::Instance;
use crate::plan::{Plan, Stats, Status, check};
use std::time::Instant;

/// Runs `planner` and returns a plan that is `solved` only if it passes [`check`].
///
/// A solved outcome whose actions fail the checker (which would be a defect of
/// this crate) is reported as `exhausted` with the checker's message as reason.
pub fn solve(planner: &dyn Planner, ctx: &Context, limits: &Limits) -> Plan {
    let t0 = Instant::now();
    let mut out = match ctx.infeasible() {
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
    stats.time_s = Some(t0.elapsed().as_secs_f64());
    if stats.regions.is_none() {
        stats.regions = ctx.built_graph().map(|g| g.len());
    }
    stats.config = Some(config_of(&ctx.run_config(planner)));
    stats.version = Some(env!("CARGO_PKG_VERSION").to_string());
    let overhand = ctx.lower_bound().actions;
    stats.lower_bound = Some(overhand);
    // A plan that meets the overhand bound meets every bound: no outer
    // decomposition is needed to say so.
    stats.plane_lower_bound = Some(
        if out.status == Status::Solved && out.actions.len() == overhand {
            overhand
        } else {
            ctx.plane_bound().actions
        },
    );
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
