//! `lazy`: non-monotone planning for cluttered tables, with buffer spots chosen
//! from the free space only when a move needs them (in the spirit of TRLB's lazy
//! buffer allocation, Gao et al. 2022, taken to the plane, where an object's
//! way is blocked by every disc lying across it, not only by the one on its
//! goal), and an anytime loop that spends further work on fewer actions.
//!
//! One run builds a plan step by step from the start arrangement:
//!
//! 1. **monotone finish**: when the overlaps of goals and current positions
//!    leave it possible, DFS_DP (pruned, a few states per object) from the
//!    current arrangement; when it solves, the plan ends there;
//! 2. **the cheapest object goes home**: every object not at its goal has a
//!    *way* (`ways`), the walk on the region graph that crosses the fewest
//!    other objects (one at its goal weighs two: it must leave and come back).
//!    The object whose way costs least, plus the ways its goal would then
//!    cross, minus those its current position blocks, is moved to its goal;
//!    when objects stand on its way, each is first *parked* (`parking`)
//!    clear of its exact path: at its own goal when that is clear, else at a
//!    spot of the free space it can reach now. A spot becomes a position of
//!    the region graph when it is chosen ([`RegionGraph::add_position`]);
//! 3. **backtracking** (`run`): when no object of a step can be brought
//!    home, the previous step takes its next option.
//!
//! Each plan is shortened (`shorten`): a move of an object that moves again
//! later is dropped whenever the plan stays valid without it. The anytime loop
//! (`anytime`) makes further runs (with a lookahead, with noise) and, on
//! instances small enough for it, runs the exhaustive search of `optimal` over
//! the same candidate positions for a plan with fewer actions (guided by the
//! plans found, `guide`); on tables where no run reaches the goals, it offers
//! the plan through a lattice of slots (`super::lattice`). Every budget
//! that steers it counts work (arrangements made, search states), never
//! seconds, so that the same instance and seed give the same plan at any
//! machine load; the deadline only ends the solve. Objects whose start is their
//! goal are at their goals from the start, and are parked like any other when
//! they stand in the way.
//!
//! [`RegionGraph::add_position`]: crate::regions::RegionGraph::add_position

mod anytime;
mod guide;
mod parking;
mod reinsert;
mod run;
#[cfg(test)]
mod scenes;
mod shorten;
mod ways;

use super::buffers::BufferSettings;
use super::optimal;
use crate::instance::PositionId;
use crate::planners::{Context, Limits, Outcome, Planner, Specs, planner_settings};
use serde::Serialize;

/// Settings of the `lazy` planner.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Lazy {
    /// Most runs (the first greedy, the others with a lookahead or noise);
    /// fewer when the lower bound, the patience or a limit comes first.
    pub runs: u32,
    /// States DFS_DP may visit in each monotone-finish attempt.
    pub finish_nodes: u64,
    /// Objects tried per clearing step, cheapest first.
    pub clear_tries: usize,
    /// Most actions a run may take, per object away from its goal.
    pub actions_per_object: usize,
    /// Nodes of the capped exhaustive attempt for a better plan, made once the
    /// first plan exists (0: never).
    pub exhaustive_nodes: u64,
    /// Most objects away from their goals for which the capped exhaustive
    /// attempt runs.
    pub exhaustive_objects: usize,
    /// Most extra actions (beyond one per object away from its goal) that the
    /// exhaustive search looks for: its cost grows steeply with them.
    pub exhaustive_extra: u32,
    /// On instances with at most this many objects away from their goals, the
    /// exhaustive search goes on once the runs stop, from what the first
    /// attempt proved, with [`Lazy::final_exhaustive_nodes`] more nodes (and
    /// with all that is left when asked to keep improving): the plan is then
    /// optimal among the candidate positions whenever that search ends within
    /// them.
    pub final_exhaustive_objects: usize,
    /// Nodes of that last exhaustive search, beyond the first attempt's (0:
    /// none). None by default: the first attempt searches the level below the
    /// best plan directly, and on the public 20-object tables more nodes there
    /// found no better plan.
    pub final_exhaustive_nodes: u64,
    /// Steps taken back in all when a run finds no option (a depth-first
    /// search over the options of each step).
    pub backtracks: u32,
    /// Random noise added to the choices of runs after the first (in actions).
    pub noise: f64,
    /// Options each step of the runs after the first makes and judges by
    /// their outcome (the first run takes the cheapest that works, for a fast
    /// first plan).
    pub lookahead: usize,
    /// Runs in a row without a better plan after which the runs stop.
    pub patience: u32,
    /// Most objects taken out and inserted again at once by ruin and recreate
    /// (each try takes between two and this many).
    pub ruin_size: usize,
    /// Tries of ruin and recreate in a row without a better plan after which
    /// the search stops.
    pub recreate_patience: u32,
    /// The candidate positions of the exhaustive search (those of `optimal`).
    pub buffers: BufferSettings,
    /// States each of the lattice's two puzzle searches (the direct plan's
    /// and the one through the lattice) may expand, tried once when no run
    /// and no exhaustive search has reached the goals (0: never).
    pub lattice_nodes: u64,
}

impl Default for Lazy {
    fn default() -> Self {
        Lazy {
            runs: 256,
            finish_nodes: 4_000,
            clear_tries: 6,
            actions_per_object: 6,
            exhaustive_nodes: 200_000,
            exhaustive_objects: 24,
            exhaustive_extra: 6,
            final_exhaustive_objects: 20,
            final_exhaustive_nodes: 0,
            backtracks: 64,
            noise: 1.5,
            lookahead: 3,
            patience: 3,
            ruin_size: 5,
            recreate_patience: 300,
            buffers: BufferSettings::with_free_space(optimal::FREE_SPACE_SPOTS)
                .with_lazy_runs(optimal::LAZY_RUNS),
            lattice_nodes: 400_000,
        }
    }
}

/// Nodes each run of [`parking_spots`] may make.
const SPOT_RUN_NODES: u64 = 20_000;

/// Where the first `runs` runs of `lazy` (greedy, then with the lookahead)
/// park objects on the graph `base` of an instance's positions: the centres
/// of the spots their shortened plans use (to park, or on shapes to turn
/// at), with what is parked there (the disc's radius, or the body and its
/// angle), for the candidates of the exhaustive search (the source of
/// [`BufferSettings::lazy_runs`]).
pub(crate) fn parking_spots(
    base: &crate::regions::RegionGraph,
    runs: u32,
    limits: &Limits,
) -> Vec<(crate::geometry::Point, crate::regions::Kind)> {
    let cfg = Lazy::default();
    let start = super::start_arrangement(base.space());
    let goals: Vec<_> = crate::instance::goal_ids(base.space().n).collect();
    let limits = limits.capped(SPOT_RUN_NODES);
    let mut spots = Vec::new();
    for k in 0..runs {
        let style = run::Style {
            noise: 0.0,
            lookahead: if k == 0 { 1 } else { cfg.lookahead },
            seed: 0,
        };
        let mut world = run::World::new(base);
        let mut run = run::Run::new(
            &mut world,
            &cfg,
            start.clone(),
            goals.clone(),
            style,
            &limits,
        );
        if run.run().is_err() {
            continue;
        }
        let moves = run.decisions();
        let moves = shorten::shorten(&world.graph, &mut world.dict, &start, moves, &limits);
        let space = world.graph.space();
        let mut used: Vec<PositionId> = moves.iter().map(|&(_, p)| p).collect();
        if space.shaped.is_some() {
            // The spots the plan turns at, whose turn nodes came with them.
            used.extend(turn_spots(
                &world.graph,
                base.space().num_positions(),
                &start,
                &moves,
            ));
        }
        for p in used {
            let c = (space.centres[p], space.kind_of(p));
            if p >= base.space().num_positions() && !spots.contains(&c) {
                spots.push(c);
            }
        }
    }
    spots
}

/// The positions from `first` on of `graph` (spots added by a run) at whose
/// anchors the realized plan of `moves` from `start` turns an object.
fn turn_spots(
    graph: &crate::regions::RegionGraph,
    first: PositionId,
    start: &[PositionId],
    moves: &[(usize, PositionId)],
) -> Vec<PositionId> {
    let Ok(actions) = crate::planners::moves::realize_moves(graph, start.to_vec(), moves) else {
        return Vec::new();
    };
    let space = graph.space();
    let mut out = Vec::new();
    for a in &actions {
        for s in 0..a.path.len().saturating_sub(1) {
            let (p, q) = (a.pose(s), a.pose(s + 1));
            if p.at != q.at || p.theta == q.theta {
                continue;
            }
            out.extend((first..space.num_positions()).filter(|&k| space.anchors[k] == p.at));
        }
    }
    out
}

impl Planner for Lazy {
    planner_settings!(name: "lazy", specs: Specs::NON_MONOTONE, buffers);

    fn solve(&self, ctx: &Context, limits: &Limits) -> Outcome {
        match anytime::Anytime::new(self, ctx, limits) {
            Some(mut search) => {
                search.search();
                search.outcome()
            }
            None => Outcome::unsolved(crate::plan::Status::Timeout),
        }
    }
}
