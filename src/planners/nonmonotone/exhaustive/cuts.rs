//! What the exhaustive search's cuts count: the positions that keep each
//! object off its goal, and disjoint cycles of waiting.

use crate::bitset::PosSet;
use crate::planners::nonmonotone::Problem;

/// The positions of `prob`'s graph whose disc overlaps each object's goal
/// (the goal itself left out).
pub(super) fn goal_blockers(prob: &Problem) -> Vec<PosSet> {
    let space = prob.bg.graph.space();
    prob.goals
        .iter()
        .map(|&g| {
            (0..space.centres.len())
                .filter(|&q| q != g && space.overlap(g, q))
                .collect()
        })
        .collect()
}

/// The number of vertex-disjoint cycles (found greedily, pairs first) among
/// the `pending` objects, where `waits(i, j)` says that `i` cannot go home
/// as its first move while `j` has not moved (or that `j`'s first move then
/// cannot be home). On such a cycle the first object to move, or the one it
/// waits for, moves elsewhere: an extra action per cycle, and disjoint cycles
/// need different objects.
pub(super) fn disjoint_cycles(
    pending: &[usize],
    waits: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<usize>> {
    let mut alive: Vec<usize> = pending.to_vec();
    let mut cycles = Vec::new();
    // Pairs first: they use the fewest objects.
    let mut k = 0;
    while k < alive.len() {
        let i = alive[k];
        if let Some(m) = (k + 1..alive.len()).find(|&m| waits(i, alive[m]) && waits(alive[m], i)) {
            cycles.push(vec![i, alive[m]]);
            alive.remove(m);
            alive.remove(k);
        } else {
            k += 1;
        }
    }
    // Then any cycle, by depth-first search over what is left.
    while let Some(cycle) = find_cycle(&alive, &waits) {
        alive.retain(|v| !cycle.contains(v));
        cycles.push(cycle);
    }
    cycles
}

/// A cycle of `waits` among `alive`, if there is one.
fn find_cycle(alive: &[usize], waits: &impl Fn(usize, usize) -> bool) -> Option<Vec<usize>> {
    // 0: unseen, 1: on the current path, 2: done.
    let mut state = vec![0u8; alive.len()];
    let mut path: Vec<(usize, usize)> = Vec::new();
    for root in 0..alive.len() {
        if state[root] != 0 {
            continue;
        }
        state[root] = 1;
        path.push((root, 0));
        while let Some(&mut (v, ref mut next)) = path.last_mut() {
            if let Some(w) =
                (*next..alive.len()).find(|&w| waits(alive[v], alive[w]) && state[w] != 2)
            {
                *next = w + 1;
                if state[w] == 1 {
                    let from = path.iter().position(|&(u, _)| u == w).expect("on the path");
                    return Some(path[from..].iter().map(|&(u, _)| alive[u]).collect());
                }
                state[w] = 1;
                path.push((w, 0));
            } else {
                state[v] = 2;
                path.pop();
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::PositionId;

    /// Objects 0..n on positions 0..n (`at[o] = o`), `i` waiting for `j`
    /// for each pair given.
    fn waiting(n: usize, pairs: &[(usize, usize)]) -> Vec<PosSet> {
        (0..n)
            .map(|i| {
                pairs
                    .iter()
                    .filter(|&&(a, _)| a == i)
                    .map(|&(_, b)| b)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn disjoint_cycles_count_what_must_step_aside() {
        let at: Vec<PositionId> = (0..6).collect();
        let all: Vec<usize> = (0..6).collect();
        let count = |pairs: &[(usize, usize)], pending: &[usize]| {
            let blocks = waiting(6, pairs);
            disjoint_cycles(pending, |i, j| i != j && blocks[i].contains(at[j])).len()
        };
        // Two swaps: two objects step aside.
        assert_eq!(count(&[(0, 1), (1, 0), (2, 3), (3, 2)], &all), 2);
        // A 3-cycle and a chain: one.
        assert_eq!(count(&[(0, 1), (1, 2), (2, 0), (3, 4), (4, 5)], &all), 1);
        // A chain alone: none, whatever order it is found in.
        assert_eq!(count(&[(5, 4), (4, 3), (3, 2), (2, 1), (1, 0)], &all), 0);
        // Two 3-cycles sharing an object: one object breaks both.
        assert_eq!(
            count(&[(0, 1), (1, 2), (2, 0), (2, 3), (3, 4), (4, 2)], &all),
            1
        );
        // An object at its goal (not pending) waits for nobody.
        assert_eq!(count(&[(0, 1), (1, 0)], &[1, 2, 3]), 0);
    }
}
