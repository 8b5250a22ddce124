//! The minimum feedback vertex set of a dependency graph, within a work
//! budget: the size (exact, or a proved lower bound) that the bounds need.
//!
//! Three steps, each sound on its own:
//!
//! 1. **Reductions** (Levy and Low, 1988), exact and linear: a vertex with no
//!    in-edge or no out-edge lies on no cycle and goes; a vertex with a
//!    self-loop is in every feedback vertex set (counted, removed); a vertex
//!    with one in-neighbour `u` is merged into `u` (every cycle through it
//!    passes `u`, which breaks at least the same cycles), and likewise with
//!    one out-neighbour. A long chain of dependencies (a ring of objects, each
//!    on the next one's goal) shrinks to a self-loop: one vertex.
//! 2. **Exact search** on each strongly connected part of what remains:
//!    iterative deepening on the size, branching on the vertices of a short
//!    cycle (one of them is in every feedback vertex set).
//! 3. Where the search runs out of work or time, the **size proved impossible
//!    plus one**, or a **packing** of vertex-disjoint cycles (each needs a
//!    vertex of its own), whichever is larger: still a lower bound.
//!
//! Work counts the edges the cycle searches look at, so the same graph gives
//! the same answer at any machine load; the deadline only ends the search
//! sooner (a weaker bound, said to be one).

use crate::planners::Limits;
use crate::search::Bfs;
use rustc_hash::FxHashSet;
use std::collections::VecDeque;

/// Edge visits the exact search may spend over all the parts of one graph:
/// the parts of random tables at density 0.3 (a few dozen objects) are
/// settled in far less, a few milliseconds.
pub(crate) const FVS_WORK: u64 = 20_000_000;

/// Edge visits between two reads of the deadline.
const CLOCK_STRIDE: u64 = 1 << 14;

/// The size of a minimum feedback vertex set, or a lower bound on it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct FvsSize {
    /// The size (exact when [`FvsSize::exact`]).
    pub(crate) size: usize,
    /// Whether `size` is the minimum (otherwise a lower bound).
    pub(crate) exact: bool,
}

/// The minimum feedback vertex set of the digraph `adj` (vertex `v`'s
/// out-neighbours in `adj[v]`) within `work` edge visits and `limits`'
/// deadline; a lower bound, not exact, past either.
///
/// # Complexity
/// The reductions are linear in the edges (up to hashing); the search is
/// capped by `work`.
pub(crate) fn min_fvs(adj: &[Vec<usize>], work: u64, limits: &Limits) -> FvsSize {
    let mut g = Reduced::new(adj);
    let forced = g.reduce();
    let mut meter = Meter::fresh(work, limits);
    let mut pack_meter = Meter::fresh(work, limits);
    let mut size = forced;
    let mut exact = true;
    for part in g.parts() {
        let part_adj = g.local(&part);
        let (k, done) = exact_size(&part_adj, &mut meter);
        let k = if done {
            k
        } else {
            k.max(packing(&part_adj, &mut pack_meter))
        };
        size += k;
        exact &= done;
    }
    FvsSize { size, exact }
}

/// The work spent and what it may spend.
struct Meter<'a> {
    spent: u64,
    budget: u64,
    limits: &'a Limits,
    stopped: bool,
}

impl<'a> Meter<'a> {
    fn fresh(budget: u64, limits: &'a Limits) -> Self {
        Meter {
            spent: 0,
            budget,
            limits,
            stopped: false,
        }
    }

    /// Counts `k` edge visits; `false` once the budget or the deadline is past.
    fn spend(&mut self, k: u64) -> bool {
        if self.stopped {
            return false;
        }
        let before = self.spent;
        self.spent += k;
        if self.spent > self.budget
            || (before / CLOCK_STRIDE != self.spent / CLOCK_STRIDE && self.limits.expired())
        {
            self.stopped = true;
        }
        !self.stopped
    }
}

/// A digraph under reduction: in- and out-neighbour sets of the vertices left.
struct Reduced {
    out: Vec<FxHashSet<usize>>,
    inn: Vec<FxHashSet<usize>>,
    alive: Vec<bool>,
}

impl Reduced {
    fn new(adj: &[Vec<usize>]) -> Self {
        let m = adj.len();
        let mut out = vec![FxHashSet::default(); m];
        let mut inn = vec![FxHashSet::default(); m];
        for (v, list) in adj.iter().enumerate() {
            for &w in list {
                out[v].insert(w);
                inn[w].insert(v);
            }
        }
        Reduced {
            out,
            inn,
            alive: vec![true; m],
        }
    }

    fn remove(&mut self, v: usize, queue: &mut VecDeque<usize>) {
        self.alive[v] = false;
        for w in std::mem::take(&mut self.out[v]) {
            self.inn[w].remove(&v);
            queue.push_back(w);
        }
        for u in std::mem::take(&mut self.inn[v]) {
            self.out[u].remove(&v);
            queue.push_back(u);
        }
    }

    /// Applies the reductions until none applies; returns the vertices they
    /// proved to be in every feedback vertex set.
    fn reduce(&mut self) -> usize {
        let mut forced = 0;
        let mut queue: VecDeque<usize> = (0..self.alive.len()).collect();
        while let Some(v) = queue.pop_front() {
            if !self.alive[v] {
                continue;
            }
            if self.out[v].contains(&v) {
                forced += 1;
                self.remove(v, &mut queue);
            } else if self.inn[v].is_empty() || self.out[v].is_empty() {
                self.remove(v, &mut queue);
            } else if self.inn[v].len() == 1 {
                let u = *self.inn[v].iter().next().expect("one in-neighbour");
                let targets: Vec<usize> = self.out[v].iter().copied().collect();
                self.remove(v, &mut queue);
                for w in targets {
                    self.out[u].insert(w);
                    self.inn[w].insert(u);
                }
                queue.push_back(u);
            } else if self.out[v].len() == 1 {
                let w = *self.out[v].iter().next().expect("one out-neighbour");
                let sources: Vec<usize> = self.inn[v].iter().copied().collect();
                self.remove(v, &mut queue);
                for u in sources {
                    self.out[u].insert(w);
                    self.inn[w].insert(u);
                }
                queue.push_back(w);
            }
        }
        forced
    }

    /// The strongly connected parts of two or more vertices left, each
    /// sorted (Tarjan's algorithm, without recursion).
    fn parts(&self) -> Vec<Vec<usize>> {
        let m = self.alive.len();
        let mut index = vec![usize::MAX; m];
        let mut low = vec![0; m];
        let mut on_stack = vec![false; m];
        let mut stack: Vec<usize> = Vec::new();
        let mut parts = Vec::new();
        let mut next = 0;
        let sorted = |v: usize| {
            let mut o: Vec<usize> = self.out[v].iter().copied().collect();
            o.sort_unstable();
            o
        };
        for root in (0..m).filter(|&v| self.alive[v]) {
            if index[root] != usize::MAX {
                continue;
            }
            let mut frames: Vec<(usize, Vec<usize>, usize)> = vec![(root, sorted(root), 0)];
            index[root] = next;
            low[root] = next;
            next += 1;
            stack.push(root);
            on_stack[root] = true;
            while let Some((v, succ, k)) = frames.last_mut() {
                let v = *v;
                if *k < succ.len() {
                    let w = succ[*k];
                    *k += 1;
                    if index[w] == usize::MAX {
                        index[w] = next;
                        low[w] = next;
                        next += 1;
                        stack.push(w);
                        on_stack[w] = true;
                        frames.push((w, sorted(w), 0));
                    } else if on_stack[w] {
                        low[v] = low[v].min(index[w]);
                    }
                    continue;
                }
                frames.pop();
                if let Some((u, _, _)) = frames.last() {
                    low[*u] = low[*u].min(low[v]);
                }
                if low[v] == index[v] {
                    let mut part = Vec::new();
                    loop {
                        let w = stack.pop().expect("on the stack");
                        on_stack[w] = false;
                        part.push(w);
                        if w == v {
                            break;
                        }
                    }
                    if part.len() > 1 {
                        part.sort_unstable();
                        parts.push(part);
                    }
                }
            }
        }
        parts.sort();
        parts
    }

    /// The part's edges among its own vertices, renumbered `0..part.len()`.
    fn local(&self, part: &[usize]) -> Vec<Vec<usize>> {
        part.iter()
            .map(|&v| {
                let mut o: Vec<usize> = self.out[v]
                    .iter()
                    .filter_map(|w| part.binary_search(w).ok())
                    .collect();
                o.sort_unstable();
                o
            })
            .collect()
    }
}

/// The minimum size by iterative deepening, and whether it is exact
/// (otherwise every smaller size was proved impossible before the meter
/// stopped, and the size returned is that plus one).
fn exact_size(adj: &[Vec<usize>], meter: &mut Meter) -> (usize, bool) {
    let m = adj.len();
    for k in 0..=m {
        let mut removed = vec![false; m];
        match within(adj, &mut removed, k, meter) {
            Some(true) => return (k, true),
            Some(false) => {}
            None => return (k, false),
        }
    }
    (m, true)
}

/// Whether removing at most `k` more vertices breaks every cycle; `None`
/// when the meter stops.
fn within(adj: &[Vec<usize>], removed: &mut [bool], k: usize, meter: &mut Meter) -> Option<bool> {
    let Some(cycle) = short_cycle(adj, removed, meter)? else {
        return Some(true);
    };
    if k == 0 {
        return Some(false);
    }
    // One vertex of the cycle is in every feedback vertex set.
    for &v in &cycle {
        removed[v] = true;
        let r = within(adj, removed, k - 1, meter);
        removed[v] = false;
        match r {
            Some(false) => {}
            other => return other,
        }
    }
    Some(false)
}

/// A shortest cycle among the vertices not removed (breadth-first from each
/// vertex), as its vertex list; `Some(None)` when there is none, `None` when
/// the meter stops.
fn short_cycle(
    adj: &[Vec<usize>],
    removed: &[bool],
    meter: &mut Meter,
) -> Option<Option<Vec<usize>>> {
    let mut scratch = Scratch::new(adj.len());
    let mut best: Option<Vec<usize>> = None;
    for s in (0..adj.len()).filter(|&v| !removed[v]) {
        let bound = best.as_ref().map(Vec::len);
        if let Some(cycle) = cycle_through(adj, removed, s, bound, &mut scratch, meter)? {
            let short = cycle.len() <= 2;
            best = Some(cycle);
            if short {
                break;
            }
        }
    }
    Some(best)
}

/// Breadth-first scratch space, with each node's depth in the last search.
struct Scratch {
    bfs: Bfs,
    depth: Vec<usize>,
}

impl Scratch {
    fn new(m: usize) -> Self {
        Scratch {
            bfs: Bfs::new(m),
            depth: vec![0; m],
        }
    }
}

/// A shortest cycle through `s` among the vertices not removed, if one is
/// shorter than `shorter_than`; `None` when the meter stops.
fn cycle_through(
    adj: &[Vec<usize>],
    removed: &[bool],
    s: usize,
    shorter_than: Option<usize>,
    scratch: &mut Scratch,
    meter: &mut Meter,
) -> Option<Option<Vec<usize>>> {
    let depth = &mut scratch.depth;
    depth[s] = 0;
    let (mut closing, mut stopped) = (None, false);
    scratch.bfs.run([s], |v, frontier| {
        if shorter_than.is_some_and(|l| depth[v] + 1 >= l) {
            return false;
        }
        if !meter.spend(adj[v].len() as u64 + 1) {
            stopped = true;
            return false;
        }
        for &w in &adj[v] {
            if removed[w] {
                continue;
            }
            if w == s {
                closing = Some(v);
                return false;
            }
            if frontier.reach(w) {
                depth[w] = depth[v] + 1;
            }
        }
        true
    });
    if stopped {
        return None;
    }
    Some(closing.map(|v| {
        let mut cycle = scratch.bfs.path_to(v);
        cycle.reverse();
        cycle
    }))
}

/// The size of a packing of vertex-disjoint cycles, found greedily (a short
/// cycle through each vertex in turn, its vertices then taken out) until
/// the meter stops: a lower bound on every feedback vertex set.
fn packing(adj: &[Vec<usize>], meter: &mut Meter) -> usize {
    let m = adj.len();
    let mut removed = vec![false; m];
    let mut scratch = Scratch::new(m);
    let mut count = 0;
    for s in 0..m {
        if removed[s] {
            continue;
        }
        match cycle_through(adj, &removed, s, None, &mut scratch, meter) {
            None => break,
            Some(None) => {}
            Some(Some(cycle)) => {
                count += 1;
                for v in cycle {
                    removed[v] = true;
                }
            }
        }
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    fn size(adj: &[Vec<usize>], work: u64) -> (usize, bool) {
        let s = min_fvs(adj, work, &Limits::default());
        (s.size, s.exact)
    }

    #[test]
    fn feedback_vertex_sets_of_small_graphs() {
        // Two disjoint 2-cycles need two vertices; a triangle with a chord one.
        let two = vec![vec![1], vec![0], vec![3], vec![2]];
        assert_eq!(size(&two, 1000), (2, true));
        let chorded = vec![vec![1], vec![2, 0], vec![0]];
        assert_eq!(size(&chorded, 1000), (1, true));
        let acyclic = vec![vec![1], vec![2], vec![]];
        assert_eq!(size(&acyclic, 1000), (0, true));
    }

    /// Every vertex of a complete digraph but one must go: no reduction
    /// applies, the search decides, and out of work it keeps a valid bound.
    #[test]
    fn the_search_decides_what_the_reductions_leave() {
        let k5: Vec<Vec<usize>> = (0..5)
            .map(|v| (0..5).filter(|&w| w != v).collect())
            .collect();
        assert_eq!(size(&k5, 1_000_000), (4, true));
        let (k, exact) = size(&k5, 10);
        assert!(!exact && (1..=4).contains(&k), "{k}");
    }

    /// A ring of twenty thousand dependencies (each object on the next one's
    /// goal) is one cycle: the reductions settle it with no search.
    #[test]
    fn a_long_ring_reduces_to_one_vertex() {
        let m = 20_000;
        let ring: Vec<Vec<usize>> = (0..m).map(|v| vec![(v + 1) % m]).collect();
        assert_eq!(size(&ring, 0), (1, true));
    }

    /// Out of work, disjoint cycles still count one each.
    #[test]
    fn a_packing_bounds_what_the_search_cannot_finish() {
        // Ten disjoint complete digraphs on four vertices: 30 in all, each
        // part settled alone; a budget too small for most of them leaves the
        // packing, at least one per part.
        let mut adj: Vec<Vec<usize>> = Vec::new();
        for p in 0..10 {
            for v in 0..4 {
                adj.push((0..4).filter(|&w| w != v).map(|w| 4 * p + w).collect());
            }
        }
        assert_eq!(size(&adj, 10_000_000), (30, true));
        // (Each part's search needs a few hundred edge visits; one cycle of
        // each, a dozen.)
        let (k, exact) = size(&adj, 200);
        assert!(!exact && (10..30).contains(&k), "{k}");
    }

    /// Every answer is at most the true minimum, found by brute force on
    /// small random digraphs, and equal to it when exact.
    #[test]
    fn agrees_with_brute_force() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..300 {
            let m = rng.random_range(1..9);
            let adj: Vec<Vec<usize>> = (0..m)
                .map(|_| (0..m).filter(|_| rng.random_bool(0.3)).collect())
                .collect();
            let truth = (0..1usize << m)
                .filter(|&set| acyclic_without(&adj, set))
                .map(|set: usize| set.count_ones() as usize)
                .min()
                .unwrap();
            let (k, exact) = size(&adj, 1_000_000);
            assert!(exact, "{adj:?}");
            assert_eq!(k, truth, "{adj:?}");
            let (k, _) = size(&adj, 3);
            assert!(k <= truth, "{adj:?}");
        }
    }

    fn acyclic_without(adj: &[Vec<usize>], set: usize) -> bool {
        let m = adj.len();
        let keep = |v: usize| set & (1 << v) == 0;
        let mut indeg = vec![0; m];
        for v in (0..m).filter(|&v| keep(v)) {
            for &w in adj[v].iter().filter(|&&w| keep(w)) {
                indeg[w] += 1;
            }
        }
        let mut queue: Vec<usize> = (0..m).filter(|&v| keep(v) && indeg[v] == 0).collect();
        let mut seen = 0;
        while let Some(v) = queue.pop() {
            seen += 1;
            for &w in adj[v].iter().filter(|&&w| keep(w)) {
                indeg[w] -= 1;
                if indeg[w] == 0 {
                    queue.push(w);
                }
            }
        }
        seen == (0..m).filter(|&v| keep(v)).count()
    }
}
