//! Improving plans: reinsertion of each object that moves more than it must,
//! and ruin and recreate on the best plan.

use super::Anytime;
use crate::planners::nonmonotone::lazy::guide::detouring;
use crate::planners::nonmonotone::lazy::reinsert::{Moves, plan_around, reinsert};
use crate::planners::nonmonotone::lazy::run::World;
use crate::planners::nonmonotone::lazy::shorten::{replay_ok, shorten};
use rand::seq::{IndexedRandom, SliceRandom};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mixed into the solve's seed for the choices of ruin and recreate.
const RECREATE_STREAM: u64 = 0x5EED_0F7E_C7EA_7E00;
/// Moves before and after a pivot's move whose objects are taken out with it.
const RUIN_WINDOW: usize = 3;

impl Anytime<'_> {
    /// Improves a run's plan as a whole: every object that moves more than once
    /// (or at all, when it starts at its goal) is reinserted, most moves first
    /// (see [`reinsert`]), and the plan shortened again, until a pass over them
    /// gains nothing or the node budget runs out. Each reinsertion counts one
    /// node per move of the others.
    pub(super) fn improve(&mut self, world: &mut World, mut moves: Moves) -> Moves {
        loop {
            let (count, mut objects) = self.detouring(&moves);
            objects.sort_by_key(|&o| (std::cmp::Reverse(count[o]), o));
            let mut gained = false;
            for b in objects {
                let limits = self.limits.after(self.nodes);
                if limits.expired() || limits.over_budget(moves.len()) {
                    return moves;
                }
                let mut work = 0;
                let better = reinsert(
                    &world.graph,
                    &mut world.dict,
                    &self.start,
                    &self.goals,
                    &moves,
                    b,
                    &mut work,
                    self.limits,
                );
                self.nodes += (moves.len() + 1) as u64;
                self.ctx.progress.set_nodes(self.nodes);
                if let Some(better) = better {
                    moves = shorten(
                        &world.graph,
                        &mut world.dict,
                        &self.start,
                        better,
                        self.limits,
                    );
                    gained = true;
                }
            }
            if !gained {
                return moves;
            }
        }
    }

    /// Ruin and recreate on the best plan: a few objects that interact (one
    /// that moves more than once, and some of those that move just before or
    /// after its moves) are taken out and inserted again one by one, each with
    /// its fewest moves around the rest (see [`plan_around`]); the result is
    /// kept when it has no more actions than the plan (a plan with as many
    /// lets the search move on). Stops after [`Lazy::recreate_patience`] tries
    /// in a row without a better plan, at the bound, or at a limit.
    pub(super) fn recreate(&mut self, bound: usize) {
        let Some((mut moves, mut world)) = self.best_plan.take() else {
            return;
        };
        let mut rng = ChaCha8Rng::seed_from_u64(self.ctx.seed ^ RECREATE_STREAM);
        let mut fails = 0;
        while fails < self.cfg.recreate_patience && moves.len() > bound {
            if self.limit_reached().is_some() {
                break;
            }
            let (count, pivots) = self.detouring(&moves);
            let Some(&pivot) = pivots.choose(&mut rng) else {
                break;
            };
            // Objects that move around the pivot's moves.
            let mut near: Vec<usize> = Vec::new();
            for (k, &(o, _)) in moves.iter().enumerate() {
                if o != pivot {
                    continue;
                }
                let (lo, hi) = (
                    k.saturating_sub(RUIN_WINDOW),
                    (k + RUIN_WINDOW + 1).min(moves.len()),
                );
                near.extend(moves[lo..hi].iter().map(|m| m.0).filter(|&j| j != pivot));
            }
            near.sort_unstable();
            near.dedup();
            near.shuffle(&mut rng);
            let size = rng.random_range(2..=self.cfg.ruin_size.max(2));
            near.truncate(size - 1);
            let mut removed = near;
            removed.push(pivot);
            removed.shuffle(&mut rng);
            let mut plan: Moves = moves
                .iter()
                .copied()
                .filter(|m| !removed.contains(&m.0))
                .collect();
            let mut rebuilt = true;
            for k in 0..removed.len() {
                // Each insertion passes over the whole plan: seconds on a
                // table of 500 objects, so the deadline is looked at before
                // each (and during it).
                if self.limits.expired() {
                    rebuilt = false;
                    break;
                }
                let mut work = 0;
                self.nodes += (plan.len() + 1) as u64;
                match plan_around(
                    &world.graph,
                    &mut world.dict,
                    &self.start,
                    &self.goals,
                    &plan,
                    removed[k],
                    &removed[k + 1..],
                    // At most one move more than before for each: a plan that
                    // needs more is not kept anyway.
                    count[removed[k]] + 2,
                    &mut work,
                    self.limits,
                ) {
                    Some(p) => plan = p,
                    None => {
                        rebuilt = false;
                        break;
                    }
                }
            }
            self.ctx.progress.set_nodes(self.nodes);
            if !rebuilt {
                fails += 1;
                continue;
            }
            if self.limits.expired() {
                break;
            }
            let plan = shorten(
                &world.graph,
                &mut world.dict,
                &self.start,
                plan,
                self.limits,
            );
            if plan.len() > moves.len()
                || !replay_ok(&world.graph, &mut world.dict, &self.start, &plan)
            {
                fails += 1;
                continue;
            }
            if plan.len() == moves.len() {
                fails += 1;
                self.count_parkers(&plan, false);
                moves = plan;
                continue;
            }
            match self.realize(&mut world, &plan) {
                Ok(found) => {
                    self.offer(found);
                    self.count_parkers(&plan, true);
                    moves = plan;
                    fails = 0;
                }
                Err(_) => fails += 1,
            }
        }
        self.best_plan = Some((moves, world));
    }

    /// How many times each object moves in `moves`, and the objects that move
    /// more than they must (see [`detouring`]).
    pub(super) fn detouring(&self, moves: &Moves) -> (Vec<usize>, Vec<usize>) {
        detouring(moves.iter().map(|m| m.0), &self.start, &self.goals)
    }

    /// Counts the objects that park in `moves`, a plan of the best length
    /// (`shorter`: shorter than the plans counted before).
    pub(super) fn count_parkers(&mut self, moves: &Moves, shorter: bool) {
        let (_, objects) = self.detouring(moves);
        self.parkers.count(&objects, self.goals.len(), shorter);
    }
}
