//! Windows of a disc plan solved again, shorter, on the graph of its own
//! points: ruin and recreate for the lattice's plans.
//!
//! The puzzle searches that make the lattice's plans prefer a plan found soon
//! to a short one, and waste moves. Here the graph's points are the places the
//! plan puts discs (the starts and every move's end) and the roomiest lattice's
//! slots; for a window of consecutive moves, the arrangements before and after
//! it are two states of that graph, and a best-first search between them
//! whose estimate counts the discs not yet where the window leaves them
//! ([`Estimate::Moves`]) finds a shorter way when one exists within its
//! budget. A shorter way replaces the window; the windows slide over the
//! plan until none gets shorter.
//!
//! Every move found is a chain of slides between points, each blocked by the
//! discs standing within a diameter of it, as the checker tests it; the plan is
//! checked again by the caller.

use super::{EMPTY, Estimate, Lattice, distinct, merged, standing_after};
use crate::geometry::Point;
use crate::instance::Instance;
use crate::plan::Action;
use crate::planners::Limits;

/// Moves in a window: on the public density-0.5 tables, 16 shortens the
/// lattice's plans by a tenth where 6 and 10 shorten them by a few moves, and
/// 24 costs seconds more for little more.
const WINDOW: usize = 16;
/// States one window's search may expand.
const WINDOW_NODES: u64 = 20_000;
/// Weight of the windows' estimate (one would find the fewest moves on the
/// graph, but within the budget it finds fewer windows to shorten than two).
const WINDOW_WEIGHT: u32 = 2;

/// `actions` (a valid plan of `inst`, discs of one radius) with windows
/// solved again while they get shorter, within `nodes` states in all and the
/// deadline; the states expanded. Neighbours of the graph are points at most
/// `reach` apart.
pub(super) fn shortened(
    inst: &Instance,
    slots: &[Point],
    reach: f64,
    actions: Vec<Action>,
    nodes: u64,
    limits: &Limits,
) -> (Vec<Action>, u64) {
    let points = distinct(
        inst.starts
            .iter()
            .chain(actions.iter().map(|a| a.path.last().expect("a path")))
            .chain(slots)
            .copied(),
    );
    if points.len() >= EMPTY as usize {
        return (actions, 0);
    }
    let index = |p: Point| points.iter().position(|&q| q == p);
    let Some(mut graph) = Lattice::with_reach(inst, points.clone(), reach, limits) else {
        return (actions, 0);
    };
    graph.estimate = Estimate::Moves;
    graph.weight = WINDOW_WEIGHT;
    let mut plan = actions;
    let mut spent = 0;
    let mut a = 0;
    while a < plan.len() {
        if limits.expired() || spent >= nodes {
            break;
        }
        let b = (a + WINDOW).min(plan.len());
        let before = standing_after(inst, &plan[..a]);
        let mut after = before.clone();
        for m in &plan[a..b] {
            after[m.object] = *m.path.last().expect("a path");
        }
        let (Some(from), Some(to)) = (
            before
                .iter()
                .map(|&p| index(p))
                .collect::<Option<Vec<usize>>>(),
            after
                .iter()
                .map(|&p| index(p))
                .collect::<Option<Vec<usize>>>(),
        ) else {
            a += 1;
            continue;
        };
        let (found, used) = graph.puzzle(&from, &to, WINDOW_NODES.min(nodes - spent), limits);
        spent += used;
        match found.map(merged) {
            Some(moves) if moves.len() < b - a => {
                plan.splice(a..b, moves);
                plan = merged(plan);
            }
            _ => a += WINDOW / 2,
        }
    }
    (plan, spent)
}
