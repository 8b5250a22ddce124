//! The two graph searches every part of the crate uses: best-first (Dijkstra
//! and A*, over costs that may be floats) and breadth-first, each over nodes
//! numbered `0..n`.
//!
//! Both break ties the same way on every run: the best-first search by a
//! tie-break key the caller gives each node, the breadth-first one by the
//! order in which nodes are offered.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A float with a total order (`f64::total_cmp`), for priority queues of
/// lengths and costs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OrdF64(pub(crate) f64);

impl Eq for OrdF64 {}

impl PartialOrd for OrdF64 {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for OrdF64 {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// A cost of a best-first search: addition, a total order, and a cost above
/// every other.
pub(crate) trait Cost: Copy + Ord + std::ops::Add<Output = Self> {
    /// More than every cost.
    const INFINITE: Self;
}

impl Cost for u64 {
    const INFINITE: u64 = u64::MAX;
}

impl std::ops::Add for OrdF64 {
    type Output = OrdF64;
    fn add(self, o: OrdF64) -> OrdF64 {
        OrdF64(self.0 + o.0)
    }
}

impl Cost for OrdF64 {
    const INFINITE: OrdF64 = OrdF64(f64::INFINITY);
}

/// A min-priority queue: the least key first (ties: the least item).
pub(crate) struct MinQueue<K: Ord, T: Ord>(BinaryHeap<Reverse<(K, T)>>);

impl<K: Ord, T: Ord> MinQueue<K, T> {
    /// An empty queue.
    pub(crate) fn new() -> Self {
        MinQueue(BinaryHeap::new())
    }

    /// Adds `item` with priority `key`.
    pub(crate) fn push(&mut self, key: K, item: T) {
        self.0.push(Reverse((key, item)));
    }

    /// The item of least key, and its key.
    pub(crate) fn pop(&mut self) -> Option<(K, T)> {
        self.0.pop().map(|Reverse(e)| e)
    }
}

/// What a best-first search found: the least cost to each node reached and
/// the node it was reached from.
pub(crate) struct BestFirst<C> {
    /// Least cost found to each node ([`Cost::INFINITE`]: not reached).
    pub(crate) cost: Vec<C>,
    parent: Vec<u32>,
    done: Vec<bool>,
}

impl<C: Cost> BestFirst<C> {
    /// Whether `v` was reached.
    pub(crate) fn reached(&self, v: usize) -> bool {
        self.cost[v] != C::INFINITE
    }

    /// The nodes from the source to `v` (reached), in order.
    pub(crate) fn path_to(&self, v: usize) -> Vec<usize> {
        let mut path = vec![v];
        let mut u = v;
        while self.parent[u] != NO_PARENT {
            u = self.parent[u] as usize;
            path.push(u);
        }
        path.reverse();
        path
    }
}

/// The edges a node offers during a best-first search: [`Relax::offer`]
/// each neighbour with the cost of reaching it.
pub(crate) struct Relax<'a, C> {
    from: u32,
    cost: &'a mut Vec<C>,
    parent: &'a mut Vec<u32>,
    done: &'a [bool],
    improved: Vec<usize>,
}

impl<C: Cost> Relax<'_, C> {
    /// Whether reaching `w` at `cost` would improve on what is known (never
    /// for a node already expanded): a caller with a costly edge test makes
    /// it only then.
    pub(crate) fn improves(&self, w: usize, cost: C) -> bool {
        !self.done[w] && cost < self.cost[w]
    }

    /// Reaches `w` at `cost` from the node being expanded, when that improves.
    pub(crate) fn offer(&mut self, w: usize, cost: C) {
        if self.improves(w, cost) {
            self.cost[w] = cost;
            self.parent[w] = self.from;
            self.improved.push(w);
        }
    }
}

/// Best-first search over nodes `0..n` from `source` (reached at
/// `source_cost`) until `goal` is expanded (or everything reachable, with
/// no goal): A* with the estimate `h` (zero: Dijkstra), each node expanded
/// once, the open node of least `cost + h` first, ties to the least
/// `tie(node)`. `expand(v, cost_v, relax)` offers `v`'s edges.
pub(crate) fn best_first<C: Cost, T: Ord>(
    n: usize,
    source: usize,
    source_cost: C,
    goal: Option<usize>,
    h: impl Fn(usize) -> C,
    tie: impl Fn(usize) -> T,
    mut expand: impl FnMut(usize, C, &mut Relax<C>),
) -> BestFirst<C> {
    let mut cost = vec![C::INFINITE; n];
    let mut parent = vec![NO_PARENT; n];
    let mut done = vec![false; n];
    let mut open: MinQueue<C, (T, usize)> = MinQueue::new();
    cost[source] = source_cost;
    open.push(source_cost + h(source), (tie(source), source));
    while let Some((_, (_, v))) = open.pop() {
        if done[v] {
            continue;
        }
        done[v] = true;
        if goal == Some(v) {
            break;
        }
        let mut relax = Relax {
            from: v as u32,
            cost: &mut cost,
            parent: &mut parent,
            done: &done,
            improved: Vec::new(),
        };
        expand(v, relax.cost[v], &mut relax);
        for w in std::mem::take(&mut relax.improved) {
            // A node improved twice in one expansion is queued at its last
            // cost; the earlier entry, still queued, finds it done later.
            open.push(cost[w] + h(w), (tie(w), w));
        }
    }
    BestFirst { cost, parent, done }
}

impl<C> BestFirst<C> {
    /// Whether `v` was expanded (its cost is final).
    pub(crate) fn expanded(&self, v: usize) -> bool {
        self.done[v]
    }
}

/// Scratch space of breadth-first searches over nodes `0..n`, reused from
/// one search to the next: a round counter marks what the current search
/// reached, so that no search pays for the nodes it does not reach.
pub(crate) struct Bfs {
    stamp: Vec<u32>,
    parent: Vec<u32>,
    round: u32,
    order: Vec<u32>,
}

/// No parent: a source, or not reached.
const NO_PARENT: u32 = u32::MAX;

/// The neighbours a node offers during a breadth-first search:
/// [`Frontier::reach`] each one.
pub(crate) struct Frontier<'a> {
    bfs: &'a mut Bfs,
    from: u32,
}

impl Frontier<'_> {
    /// Reaches `w` from the node being expanded, unless the search reached
    /// it already; whether it is new.
    pub(crate) fn reach(&mut self, w: usize) -> bool {
        self.bfs.enter(w, self.from)
    }

    /// Whether the search reached `w` already.
    pub(crate) fn reached(&self, w: usize) -> bool {
        self.bfs.reached(w)
    }

    /// Marks `w` seen from the node being expanded, unless the search saw
    /// it already, and reaches it (to be expanded) only when `test` passes:
    /// a node that fails its test is tested once per search. Whether `w` was
    /// new and passed.
    pub(crate) fn reach_if(&mut self, w: usize, test: impl FnOnce() -> bool) -> bool {
        let bfs = &mut *self.bfs;
        if bfs.stamp[w] == bfs.round {
            return false;
        }
        bfs.stamp[w] = bfs.round;
        if !test() {
            bfs.parent[w] = NO_PARENT;
            return false;
        }
        bfs.parent[w] = self.from;
        bfs.order.push(w as u32);
        true
    }
}

impl Bfs {
    /// Scratch space for searches over `n` nodes.
    pub(crate) fn new(n: usize) -> Self {
        Bfs {
            stamp: vec![0; n],
            parent: vec![NO_PARENT; n],
            round: 0,
            order: Vec::new(),
        }
    }

    fn enter(&mut self, w: usize, from: u32) -> bool {
        if self.stamp[w] == self.round {
            return false;
        }
        self.stamp[w] = self.round;
        self.parent[w] = from;
        self.order.push(w as u32);
        true
    }

    /// A search from `sources` (in order, each reached once): each node
    /// reached is expanded in turn, `expand(v, frontier)` reaching its
    /// neighbours, until none is left or `expand` returns `false`. The nodes
    /// reached, in the order reached.
    pub(crate) fn run(
        &mut self,
        sources: impl IntoIterator<Item = usize>,
        mut expand: impl FnMut(usize, &mut Frontier) -> bool,
    ) -> &[u32] {
        self.round = self.round.wrapping_add(1);
        if self.round == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.round = 1;
        }
        self.order.clear();
        for s in sources {
            self.enter(s, NO_PARENT);
        }
        let mut k = 0;
        while k < self.order.len() {
            let v = self.order[k];
            k += 1;
            let mut frontier = Frontier { bfs: self, from: v };
            if !expand(v as usize, &mut frontier) {
                break;
            }
        }
        &self.order
    }

    /// Whether the last search reached `v`.
    pub(crate) fn reached(&self, v: usize) -> bool {
        self.stamp[v] == self.round
    }

    /// The node the last search reached `v` from (`None` for a source or a
    /// node not reached).
    pub(crate) fn parent(&self, v: usize) -> Option<usize> {
        (self.reached(v) && self.parent[v] != NO_PARENT).then(|| self.parent[v] as usize)
    }

    /// The nodes from a source of the last search to `v` (reached), in order.
    pub(crate) fn path_to(&self, v: usize) -> Vec<usize> {
        let mut path = vec![v];
        while let Some(u) = self.parent(*path.last().expect("not empty")) {
            path.push(u);
        }
        path.reverse();
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid of 4 x 4 nodes, edges to the right and upwards of cost 1 and
    /// a diagonal shortcut of cost 1.5 from 0 to 5.
    fn grid_edges(v: usize, relax: &mut Relax<u64>, cost: u64) {
        let (x, y) = (v % 4, v / 4);
        if x < 3 {
            relax.offer(v + 1, cost + 2);
        }
        if y < 3 {
            relax.offer(v + 4, cost + 2);
        }
        if v == 0 {
            relax.offer(5, cost + 3);
        }
    }

    #[test]
    fn best_first_finds_least_costs_and_paths() {
        let found = best_first(
            16,
            0,
            0u64,
            None,
            |_| 0,
            |v| v,
            |v, c, r| grid_edges(v, r, c),
        );
        assert_eq!(found.cost[5], 3);
        assert_eq!(found.path_to(5), vec![0, 5]);
        assert_eq!(found.cost[15], 3 + 8);
        assert!(found.reached(15) && found.expanded(15));
        // A* with an admissible estimate stops at the goal with the same cost.
        let h = |v: usize| 2 * ((3 - v % 4) + (3 - v / 4)) as u64;
        let goal = best_first(
            16,
            0,
            0u64,
            Some(15),
            h,
            |v| v,
            |v, c, r| grid_edges(v, r, c),
        );
        assert_eq!(goal.cost[15], 11);
    }

    #[test]
    fn float_costs_order_totally() {
        let mut q = MinQueue::new();
        for (k, x) in [2.5, -1.0, 0.0, 7.0].into_iter().enumerate() {
            q.push(OrdF64(x), k);
        }
        let order: Vec<usize> = std::iter::from_fn(|| q.pop().map(|(_, k)| k)).collect();
        assert_eq!(order, vec![1, 2, 0, 3]);
    }

    #[test]
    fn breadth_first_reuses_its_space_and_stops_when_asked() {
        // A path 0 - 1 - 2 - ... - 9.
        let mut bfs = Bfs::new(10);
        let next = |v: usize, f: &mut Frontier| {
            if v + 1 < 10 {
                f.reach(v + 1);
            }
            if v > 0 {
                f.reach(v - 1);
            }
            true
        };
        assert_eq!(bfs.run([4], next).len(), 10);
        assert_eq!(bfs.path_to(0), vec![4, 3, 2, 1, 0]);
        // The next search forgets the last one.
        let reached: Vec<u32> = bfs
            .run([0], |v, f| {
                if v < 2 {
                    f.reach(v + 1);
                }
                true
            })
            .to_vec();
        assert_eq!(reached, vec![0, 1, 2]);
        assert!(!bfs.reached(5));
        assert_eq!(bfs.run([0], |_, f| !f.reach(1)).len(), 2);
    }
}
