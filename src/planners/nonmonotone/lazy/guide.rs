//! What the plans found so far suggest to the exhaustive search: the objects
//! that park in them, and where.
//!
//! A shorter plan is often a few changes away from the plans of the best
//! length: on the public 20-object tables the optimum parks mostly the objects
//! that `lazy`'s plans park, on positions near theirs. The exhaustive search
//! tries those parking moves first ([`Guide`]); the guide changes only the
//! order of its moves.

use crate::instance::PositionId;
use crate::plan::Action;
use crate::planners::nonmonotone::exhaustive::Guide;
use crate::regions::RegionGraph;

/// How many times each object is moved, and the objects moved more than they
/// must be: more than once, or at all when they start at their goals. `plan`
/// gives the object of each move.
pub(super) fn detouring(
    plan: impl IntoIterator<Item = usize>,
    start: &[PositionId],
    goals: &[PositionId],
) -> (Vec<usize>, Vec<usize>) {
    let mut count = vec![0usize; goals.len()];
    for o in plan {
        count[o] += 1;
    }
    let objects = (0..count.len())
        .filter(|&o| count[o] >= 2 || (count[o] == 1 && start[o] == goals[o]))
        .collect();
    (count, objects)
}

/// How often each object detours in the plans of the best length seen so far
/// (the best plans, and the plans of the same length that ruin and recreate
/// moves on to).
#[derive(Default)]
pub(super) struct Parkers {
    tally: Vec<u32>,
}

impl Parkers {
    /// Counts a plan whose `detouring` objects are given; `shorter` when it is
    /// shorter than every plan counted so far, which are then forgotten.
    pub fn count(&mut self, detouring: &[usize], n: usize, shorter: bool) {
        if shorter || self.tally.len() != n {
            self.tally = vec![0; n];
        }
        for &o in detouring {
            self.tally[o] += 1;
        }
    }

    /// The guide for the exhaustive search on `graph`: objects by how often
    /// they detour, and the positions of `graph` nearest to where `best` parks
    /// its objects (each within one disc radius, and of the object's size).
    pub fn guide(&self, graph: &RegionGraph, best: &[Action]) -> Guide {
        let space = graph.space();
        let mut guide = Guide {
            parks: self.tally.clone(),
            ..Guide::default()
        };
        for (k, a) in best.iter().enumerate() {
            // A move that is not the object's last parks it.
            if !best[k + 1..].iter().any(|b| b.object == a.object) {
                continue;
            }
            let Some(&end) = a.path.last() else { continue };
            let r = space.radii[a.object];
            let nearest = (0..space.centres.len())
                .filter(|&q| space.same_kind(q, a.object) && graph.position_region[q].is_some())
                .map(|q| (q, space.centres[q].minus(end).norm()))
                .filter(|&(_, d)| d <= r)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((q, _)) = nearest {
                guide.spots.insert(q);
            }
        }
        guide
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_that_move_twice_or_leave_their_goal_detour() {
        let start = [0, 1, 2];
        let goals = [3, 4, 2];
        // 0 parks and comes home, 1 goes home, 2 starts at its goal and moves.
        let (count, objects) = detouring([0, 1, 0, 2, 2], &start, &goals);
        assert_eq!(count, [2, 1, 2]);
        assert_eq!(objects, [0, 2]);
        let (_, none) = detouring([0, 1], &start, &goals);
        assert!(none.is_empty());
    }

    #[test]
    fn the_guide_suggests_the_positions_a_plan_parks_on() {
        use crate::geometry::Point;
        // Object 1 waits in the pocket (the buffer, position 4) near where
        // the plan parks it, then goes home; object 0 goes straight home.
        let (_, g) = crate::planners::nonmonotone::lazy::scenes::pocket_corridor();
        let act = |object, to: [f64; 2]| {
            Action::sliding(object, vec![Point::new(0.0, 0.0), Point::from(to)])
        };
        let plan = [act(1, [7.3, 3.7]), act(0, [12.9, 1.1]), act(1, [1.1, 1.1])];
        let mut parkers = Parkers::default();
        parkers.count(&[1], 2, true);
        let guide = parkers.guide(&g, &plan);
        assert_eq!(guide.parks, [0, 1]);
        assert_eq!(guide.spots.iter().collect::<Vec<_>>(), [4]);
        // Parked far from every position: no spot is suggested.
        let far = [act(1, [4.0, 1.1]), plan[1].clone(), plan[2].clone()];
        assert!(parkers.guide(&g, &far).spots.is_empty());
    }

    #[test]
    fn a_shorter_plan_starts_the_tally_again() {
        let mut p = Parkers::default();
        p.count(&[0, 2], 3, true);
        p.count(&[2], 3, false);
        assert_eq!(p.tally, [1, 0, 2]);
        p.count(&[1], 3, true);
        assert_eq!(p.tally, [0, 1, 0]);
    }
}
