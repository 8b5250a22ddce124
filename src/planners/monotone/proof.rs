//! Proofs that hold exactly: a complete monotone search that fails on the
//! conservative (inner) decomposition proves nothing yet, since a passage
//! narrower than the polygons' overshoot looks closed there. The search runs
//! again on the outer decomposition, whose free space contains the true one:
//! failing there too is a proof. Where the two disagree, both are refined
//! (four times the sides per level) and the question asked again, until the
//! passages they could disagree about are narrower than
//! [`RegionSettings::proof_tolerance`](crate::regions::RegionSettings); past
//! that floor the answer is undecided. Solved instances pay nothing: the outer
//! decomposition is built only when a proof is about to be claimed.

use crate::instance::PositionId;
use crate::plan::Status;
use crate::planners::{Context, Limits, Outcome, realize_moves, straight_plan};
use crate::regions::{Bound, RegionGraph};
use std::rc::Rc;

/// What one monotone search concluded on one decomposition.
pub(crate) enum Verdict {
    /// These moves (object, target) in this order.
    Solved(Vec<(usize, PositionId)>),
    /// No order of the monotone moves works on this decomposition. With the
    /// failed walk queries the search rested on, when it recorded them: the
    /// search depends on nothing but its walk queries, so where every one of
    /// them fails on another decomposition too, the search fails there too.
    NotMonotone(Option<Vec<(PositionId, PositionId, crate::bitset::PosSet)>>),
    /// A limit stopped it, or it gave up (`Exhausted`): no conclusion.
    Stopped(Status),
}

/// The conclusion of [`decide`].
pub(crate) enum Decision {
    /// Solved on the inner decomposition `graph` (the context's own when `None`).
    Solved {
        /// The moves.
        moves: Vec<(usize, PositionId)>,
        /// The refined inner graph they were found on, if not the context's.
        graph: Option<Rc<RegionGraph>>,
        /// Sides of the polygons of that decomposition.
        segments: usize,
    },
    /// Proved: the outer decomposition with this many sides has no solution.
    NotMonotone {
        /// Sides of the polygons of the outer decomposition that proved it.
        segments: usize,
    },
    /// Inner and outer disagree down to the tolerance floor.
    Undecided {
        /// The floor, relative to `2r`.
        tolerance: f64,
    },
    /// No monotone plan on the inner decomposition of objects of any shape,
    /// which have no outer one to prove it on.
    NoOuter,
    /// Stopped without a conclusion.
    Stopped(Status),
}

impl Decision {
    /// The outcome of the decision, moves realised as exact paths from the
    /// arrangement `start` on the decomposition they were found on.
    pub(crate) fn outcome(self, ctx: &Context, start: Vec<PositionId>) -> Outcome {
        match self {
            Decision::Solved {
                moves,
                graph,
                segments,
            } => {
                let realized = match (&graph, ctx.graph(&Limits::default())) {
                    (Some(g), _) => realize_moves(g, start, &moves),
                    (None, Some(g)) => realize_moves(g, start, &moves),
                    (None, None) => unreachable!("the search ran on the context's graph"),
                };
                let out = Outcome::realized(realized);
                if graph.is_some() {
                    out.stat("proof_segments", segments)
                } else {
                    out
                }
            }
            Decision::NotMonotone { segments } => {
                Outcome::unsolved(Status::NotMonotone).stat("proof_segments", segments)
            }
            // The decomposition loses passages exactly one disc wide: straight
            // moves, checked exactly, may still take every object home.
            Decision::Undecided { tolerance } => match straight_plan(ctx.instance) {
                Some(actions) => Outcome::realized(Ok(actions)).stat("straight_moves", true),
                None => Outcome::unsolved(Status::Exhausted).reason(format!(
                    "undecided within {tolerance} of 2r: no monotone plan on the conservative \
                     decomposition, one on the outer (a passage of that width may or may not be open)"
                )),
            },
            Decision::NoOuter => match straight_plan(ctx.instance) {
                Some(actions) => Outcome::realized(Ok(actions)).stat("straight_moves", true),
                None => Outcome::unsolved(Status::Exhausted).reason(
                    "no monotone plan on the conservative decomposition; a proof that none \
                     exists needs the outer decomposition, which objects of other shapes than \
                     discs do not have yet"
                        .to_string(),
                ),
            },
            Decision::Stopped(s) => Outcome::unsolved(s),
        }
    }
}

/// Runs `search` on the context's decomposition and, when it fails, on outer
/// and refined decompositions until it is proved or solved (see the module
/// doc).
pub(crate) fn decide(
    ctx: &Context,
    limits: &Limits,
    search: &mut dyn FnMut(&RegionGraph, &Limits) -> Verdict,
) -> Decision {
    let Some(base) = ctx.graph(limits) else {
        return Decision::Stopped(Status::Timeout);
    };
    let levels = ctx.settings.proof_levels();
    let facts = match search(base, limits) {
        Verdict::Solved(moves) => {
            return Decision::Solved {
                moves,
                graph: None,
                segments: levels[0],
            };
        }
        Verdict::Stopped(s) => return Decision::Stopped(s),
        Verdict::NotMonotone(facts) => facts,
    };
    if ctx.instance.is_shaped() {
        return Decision::NoOuter;
    }
    // A coarse outer decomposition first: cheap to build, and enough for the
    // proofs of almost every instance (a passage must be within a few percent
    // of a disc's width for it to disagree).
    let coarse = ctx.settings.coarse_proof_segments();
    if coarse < levels[0] {
        let Some(outer) = ctx.graph_at(coarse, Bound::Outer, limits) else {
            return Decision::Stopped(Status::Timeout);
        };
        // The inner search's own failed queries, checked on the outer graph,
        // prove it without searching again.
        let confirmed = facts.as_ref().is_some_and(|facts| {
            facts
                .iter()
                .all(|(from, to, forbidden)| !outer.connected(*from, *to, forbidden))
        });
        if confirmed {
            return Decision::NotMonotone { segments: coarse };
        }
        match search(&outer, limits) {
            Verdict::NotMonotone(_) => return Decision::NotMonotone { segments: coarse },
            Verdict::Stopped(s) => return Decision::Stopped(s),
            Verdict::Solved(_) => {}
        }
    }
    for (i, &k) in levels.iter().enumerate() {
        let Some(outer) = ctx.graph_at(k, Bound::Outer, limits) else {
            return Decision::Stopped(Status::Timeout);
        };
        match search(&outer, limits) {
            Verdict::NotMonotone(_) => return Decision::NotMonotone { segments: k },
            Verdict::Stopped(s) => return Decision::Stopped(s),
            Verdict::Solved(_) => {}
        }
        let Some(&finer) = levels.get(i + 1) else {
            break;
        };
        let Some(inner) = ctx.graph_at(finer, Bound::Inner, limits) else {
            return Decision::Stopped(Status::Timeout);
        };
        match search(&inner, limits) {
            Verdict::Solved(moves) => {
                return Decision::Solved {
                    moves,
                    graph: Some(inner),
                    segments: finer,
                };
            }
            Verdict::Stopped(s) => return Decision::Stopped(s),
            Verdict::NotMonotone(_) => {}
        }
    }
    Decision::Undecided {
        tolerance: ctx.settings.proof_tolerance,
    }
}
