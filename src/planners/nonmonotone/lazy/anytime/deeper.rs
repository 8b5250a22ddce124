//! The exhaustive search for fewer actions than the best plan, over the
//! candidate positions of [`Lazy::buffers`](super::Lazy::buffers), guided by
//! the plans found.

use super::{Anytime, Found};
use crate::planners::nonmonotone::Problem;
use crate::planners::nonmonotone::buffers::BufferedGraph;
use crate::planners::nonmonotone::exhaustive::{self, Deepening};
use crate::planners::realize_moves;
use std::rc::Rc;

impl Anytime<'_> {
    /// The exhaustive search for a plan with fewer actions than `best` (and at
    /// most [`Lazy::exhaustive_extra`] extra actions) among the candidate
    /// positions of [`Lazy::buffers`], with at most `nodes` nodes; keeps the
    /// plan it finds. Whether the best plan is then known to be optimal among
    /// those candidates (the search ran to completion).
    pub(super) fn exhaustive(&mut self, best: usize, moving: usize, nodes: u64) -> bool {
        // A search that cannot reach one action fewer than the best plan only
        // costs time.
        if best - moving > self.cfg.exhaustive_extra as usize + 1 {
            return false;
        }
        let limits = self.limits.after(self.nodes).capped(nodes);
        let Some(bg) = self.ctx.buffered_with(
            self.cfg.buffers,
            &crate::planners::nonmonotone::lazy::parking_spots,
            &limits,
        ) else {
            return false;
        };
        let mut extra = (best - moving) as u32;
        // What an earlier search proved holds on the same graph only.
        if !self.buffered.as_ref().is_some_and(|g| Rc::ptr_eq(g, &bg)) {
            self.memo = exhaustive::Memo::default();
        }
        self.buffered = Some(bg.clone());
        let mut prob = Problem::new(self.ctx, &bg);
        let mut guide = self.guide(&bg);
        // Plans with fewer extra actions than the in-plane bound's do not exist.
        let bound = self.bound();
        let floor = (bound.actions - bound.moving) as u32;
        let mut used = 0;
        // Descending: each search looks for a plan with fewer extra actions
        // than the best one at that one level (a search with a budget of `k`
        // extra actions finds any plan with at most `k`), then below the plan
        // it found. A failure there proves the best optimal, without the lower
        // levels an ascending deepening proves first, which cost most of its
        // nodes on these tables.
        self.optimal = loop {
            let cap = extra.saturating_sub(1).min(self.cfg.exhaustive_extra);
            if extra <= floor || self.memo.proved() > cap {
                break self.memo.proved() >= extra || extra <= floor;
            }
            let limits = self
                .limits
                .after(self.nodes)
                .capped(nodes.saturating_sub(used));
            let (result, spent) = exhaustive::deepen_resuming(
                &mut prob,
                &mut self.memo,
                cap,
                cap,
                &limits,
                guide.as_ref(),
            );
            used += spent;
            self.nodes += spent;
            self.ctx.progress.set_nodes(self.nodes);
            match result {
                Deepening::Found { moves, .. } => {
                    match realize_moves(&bg.graph, prob.start(), &moves) {
                        Ok(actions) if actions.len() < moving + extra as usize => {
                            extra = (actions.len() - moving) as u32;
                            self.offer(Found { actions });
                            self.count_parkers(&moves, true);
                            guide = self.guide(&bg);
                        }
                        _ => break false,
                    }
                }
                // No plan with at most `cap` extra actions: the best is optimal
                // when that was one fewer than its own.
                Deepening::NoneWithin => break cap + 1 == extra,
                Deepening::Stopped => break false,
            }
        };
        self.optimal
    }

    /// The guide of the exhaustive search on `bg` from the best plan and the
    /// plans of its length (none from the lattice's plan, whose moves are of
    /// another kind).
    pub(super) fn guide(&self, bg: &BufferedGraph) -> Option<exhaustive::Guide> {
        let best = self.best.as_ref().filter(|_| !self.from_lattice)?;
        Some(self.parkers.guide(&bg.graph, &best.actions))
    }
}
