//! The runs of the loop: their limits, how each chooses, and what is kept
//! of each.

use super::{Anytime, Failure, MIN_RUN_NODES, RECREATE_EARLY_OBJECTS, RUN_SHARE, Round};
use crate::planners::Limits;
use crate::planners::nonmonotone::lazy::reinsert::Moves;
use crate::planners::nonmonotone::lazy::run::{Run, Style, World};
use crate::planners::nonmonotone::lazy::shorten::shorten;

impl Anytime<'_> {
    /// The limits of the next run: what is left of the node budget, and for
    /// runs after the first a share of the first run's nodes, so that one long
    /// search does not take the budget of all the others.
    pub(super) fn run_limits(&self) -> Limits {
        let limits = self.limits.after(self.nodes);
        match self.first_run_nodes {
            Some(first) => limits.capped((RUN_SHARE * first).max(MIN_RUN_NODES)),
            None => limits,
        }
    }

    /// How the next run chooses: the first greedy (a fast first plan), the
    /// second with the lookahead, later ones with noise, with and without it.
    /// On tables with at least [`RECREATE_EARLY_OBJECTS`] objects away from
    /// their goals, never with the lookahead: it makes each option of a step
    /// and takes it back, and on 200-object tables such a run took longer
    /// than the greedy one and ruin and recreate together.
    fn style(&self) -> Style {
        let large = self.moving() >= RECREATE_EARLY_OBJECTS;
        let (noise, lookahead) = match self.runs {
            0 => (0.0, 1),
            1 if large => (0.0, 1),
            1 => (0.0, self.cfg.lookahead),
            k if k % 2 == 0 || large => (self.cfg.noise, 1),
            _ => (self.cfg.noise, self.cfg.lookahead),
        };
        Style {
            noise,
            lookahead,
            seed: self.ctx.seed.wrapping_add(self.runs as u64),
        }
    }

    /// One run from a fresh copy of the graph of the instance's positions: its
    /// shortened plan and the world it was made in, or why there is none.
    fn one_run(&mut self, limits: &Limits) -> Result<(Moves, World), Failure> {
        let mut world = World::on(std::rc::Rc::clone(&self.base));
        let mut run = Run::new(
            &mut world,
            self.cfg,
            self.start.clone(),
            self.goals.clone(),
            self.style(),
            limits,
        );
        run.urgent = self.urgent.clone();
        let result = run.run();
        if result.is_err()
            && let Some(stuck) = &run.stuck_with
        {
            for &o in stuck {
                self.urgent.insert(o);
            }
        }
        let moves = run.decisions();
        let nodes = run.nodes;
        self.nodes += nodes;
        self.first_run_nodes.get_or_insert(nodes);
        self.ctx.progress.set_nodes(self.nodes);
        result.map_err(Failure::Stuck)?;
        let moves = shorten(
            &world.graph,
            &mut world.dict,
            &self.start,
            moves,
            self.limits,
        );
        Ok((moves, world))
    }

    /// The next run, its plan improved (see [`Anytime::improve`]) and kept
    /// when it is the best so far (the first plan as it comes, too, for a
    /// fast first answer).
    pub(super) fn make_run(&mut self, round: &mut Round) {
        let limits = self.run_limits();
        let result = self.one_run(&limits);
        self.runs += 1;
        round.stale += 1;
        let (moves, mut world) = match result {
            Ok(made) => made,
            Err(why) => return self.failures.push(why),
        };
        if self.best.is_none()
            && let Ok(found) = self.realize(&mut world, &moves)
        {
            self.offer(found);
        }
        let moves = self.improve(&mut world, moves);
        if self.limits.expired() && self.best.is_some() {
            // Past the deadline with a plan in hand: exact paths for the
            // improved moves would cost seconds on a table of 500 objects.
            return;
        }
        match self.realize(&mut world, &moves) {
            Ok(found) => {
                self.from_lattice = false;
                let first = self.best_plan.is_none();
                let len = found.actions.len();
                let better = self.offer(found);
                if better || self.best_len() == Some(len) {
                    self.count_parkers(&moves, better || first);
                }
                if better || first {
                    round.stale = 0;
                    round.fresh = true;
                    self.best_plan = Some((moves, world));
                }
            }
            Err(why) => self.failures.push(why),
        }
    }
}
