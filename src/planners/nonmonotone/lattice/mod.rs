//! Plans for packed tables through a lattice of slots.
//!
//! On a table packed near its limit (public TRLB tables of density 0.5: ten
//! discs where a staggered lattice holds twelve), each disc moves only within
//! a small pocket, and the planners that choose spots on the region graph find
//! no plan. A graph of points turns the table into a sliding puzzle with a few
//! holes: a disc slides from its point along empty ones, and a slide between
//! two points is blocked only by discs on the points near its segment. On
//! that graph a best-first search over which disc stands on which point finds
//! the puzzle's moves. Two such plans are made ([`plan`], [`direct_plan`]):
//!
//! - *Direct*: the points are the starts, the goals and the slots of the
//!   roomiest lattice together (overlapping: a disc on one blocks the points
//!   its disc touches), and the puzzle takes each disc from its start to its
//!   goal, counting moves (a move may pass many points).
//! - *Through the lattice*: every disc is first slid onto a slot of a
//!   staggered lattice that fills the table, the discs then move from slot to
//!   slot until each stands on the slot it took from its goal, and the last
//!   part replays, in reverse, the moves that bring the goal arrangement onto
//!   the lattice. *Entry* (arrangement to lattice) is greedy: of the discs not
//!   on a slot, the one with a free slot its pocket reaches (see [`grid`])
//!   nearest to it goes there, until all are on slots; when that gets stuck, a
//!   few seeded tries draw the disc that moves at random. Moves are reversible
//!   (the same path, the others where they were), so the goal arrangement's
//!   entry, reversed, is the plan's exit. The lattices tried are staggered rows
//!   and columns of every shape that holds the discs with at least [`HOLES`]
//!   slots to spare, roomiest first. The direct search fails more often (its
//!   straight slides between points miss the pocket's curved paths), this one
//!   less, at the price of every disc's entry and exit.
//!
//! Each plan is then shortened: its windows are solved again on the graph of
//! its own points ([`windows`]), and it is polished ([`polish`]: a disc that
//! moves twice where once would do waits or hurries). The plans are long
//! still and not minimal: this is for tables where no other planner finds
//! one. Every plan is replayed by
//! the checker before it is returned; uniform discs only.

mod grid;
mod polish;
mod windows;

use crate::geometry::{Point, point_segment_distance};
use crate::instance::Instance;
use crate::plan::{Action, Plan, Status, check};
use crate::planners::{Limits, slide_is_clear};
use crate::search::{Bfs, MinQueue};
use grid::Grid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustc_hash::FxHashSet;

/// Empty slots a lattice must have beyond one per disc: with a single hole a
/// sliding puzzle reaches only some of the permutations (half of them on a
/// bipartite graph), and every disc next to the hole must wait for it.
const HOLES: usize = 2;
/// Largest number of rows or columns of a lattice tried.
const MAX_SIDE: usize = 24;
/// Lattices tried, roomiest first.
const LATTICES: usize = 8;
/// Weight of the puzzle's estimate against the moves made (above one: a
/// plan found sooner rather than a shorter one).
const WEIGHT: u32 = 3;
/// Two slots are neighbours (joined by a slide) when they are at most this
/// many times the lattice's smallest slot distance apart.
const NEIGHBOUR_REACH: f64 = 1.25;
/// Relative margin by which a slot must clear a slide's segment not to block
/// it (conservative: a disc touching the segment's swept disc blocks).
const BLOCK_MARGIN: f64 = 1e-6;
/// Tries of the entry to a lattice (the first greedy, the others drawing
/// the disc that moves at random).
const ENTRY_TRIES: u32 = 8;
/// Grid cells and segments the entries of one lattice plan may test in all
/// (see [`Grid::work`]): on the public density-0.5 tables a plan took at most
/// about 400 000; where the table has room but the runs failed (density 0.4,
/// 50 objects) the entries can test millions and still get stuck.
const ENTRY_WORK: u64 = 1_000_000;
/// Neighbours of the direct plan's graph: points at most this many disc
/// diameters apart (farther slides are blocked by more points, and the
/// search then takes longer for the same plans).
const DIRECT_REACH: f64 = 2.0;
/// Most discs the direct plan is tried on: on the public tables it finds
/// plans with ten and twenty discs, none on the five tables of thirty
/// (density 0.5) tried nor at fifty, where its searches only take the time
/// of the runs (density 0.4, 50 discs: the first plan came 17 s later).
const DIRECT_MAX_OBJECTS: usize = 24;
/// The direct plan's searches: on the slots of the roomiest lattice, then of
/// the two roomiest.
const DIRECT_LATTICES: usize = 2;
/// Slides the direct plan's search may examine: a failed search of 400 000
/// states examines about 5 x 10^8 on the public density-0.5 tables of twenty
/// discs (some five seconds), and each state costs more as the discs and the
/// points grow (50 discs: a minute for 40 000 states without this bound).
const DIRECT_WORK: u64 = 600_000_000;
/// Weight of the direct plan's estimate (moves and slides left) against the
/// moves made: two finds plans on the public density-0.5 tables of ten and
/// twenty discs that three does not, and shorter ones.
const DIRECT_WEIGHT: u32 = 2;
/// States the windows of one plan may expand in all ([`windows`]).
const WINDOWS_NODES: u64 = 2_000_000;
/// States one puzzle search may generate: each costs about 30 bytes (its
/// move and its fingerprint), so that a search stays within half a gigabyte
/// where many moves open from every state (the direct plan's graph of 50
/// discs has some 200 points).
const MAX_GENERATED: usize = 16_000_000;
/// Mixed into the entry's seeds.
const ENTRY_STREAM: u64 = 0x1A77_1CE0_E27E_0000;
/// Seed of the puzzle's Zobrist keys.
const ZOBRIST_STREAM: u64 = 0x2075_B215_7000_0000;
/// A disc's index on the lattice, or a slot's: lattices hold up to
/// [`MAX_SIDE`] x [`MAX_SIDE`] slots, past any byte.
type Small = u16;
/// Empty marker of a slot.
const EMPTY: Small = Small::MAX;

/// Why the lattice's plans do not apply to `inst`, if they do not: a lattice
/// holds discs of one size (its slots are spaced for them).
pub(crate) fn not_for(inst: &Instance) -> Option<&'static str> {
    if inst.is_shaped() {
        Some("the lattice of slots takes discs only")
    } else if !inst.radii.iter().all(|&r| r == inst.radius) {
        Some("the lattice of slots takes discs of one size only")
    } else if inst.n() >= EMPTY as usize {
        Some("the lattice of slots takes fewer objects")
    } else {
        None
    }
}

/// The plan through the lattice of `inst`, shortened ([`windows`],
/// [`polish`]), if one is found within `limits` and `nodes` puzzle states in
/// all (`None` as well where [`not_for`] says the lattice does not apply),
/// and the states expanded. `early` gets the plan as soon as it is found and
/// checked, before the shortening (which takes seconds on tables of twenty
/// discs), so that a caller can keep it meanwhile.
pub(crate) fn plan(
    inst: &Instance,
    limits: &Limits,
    nodes: u64,
    early: &mut dyn FnMut(Vec<Action>),
) -> (Option<Vec<Action>>, u64) {
    if not_for(inst).is_some() {
        return (None, 0);
    }
    let mut grid = Grid::new(inst);
    let all = lattices(inst);
    let roomiest = all.first().cloned().unwrap_or_default();
    let (actions, spent) = through_lattice(inst, &mut grid, all, nodes, limits);
    let Some(actions) = actions.and_then(|a| checked(inst, a)) else {
        return (None, spent);
    };
    early(actions.clone());
    let actions = shortened_plan(inst, &mut grid, &roomiest, actions, limits);
    (Some(actions), spent)
}

/// The direct plan of `inst` ([`direct`]), polished, if one is found within
/// `limits` and `nodes` puzzle states per search (`None` as well where
/// [`not_for`] says the lattice does not apply, and past
/// [`DIRECT_MAX_OBJECTS`] discs), and the states expanded.
/// The searches take the slots of the roomiest lattice, then of the two
/// roomiest (more points: shorter plans on some tables, none on others), and
/// the shorter plan is kept.
pub(crate) fn direct_plan(
    inst: &Instance,
    limits: &Limits,
    nodes: u64,
) -> (Option<Vec<Action>>, u64) {
    if not_for(inst).is_some() || inst.n() > DIRECT_MAX_OBJECTS {
        return (None, 0);
    }
    let all = lattices(inst);
    let reach = direct_reach(inst);
    let mut grid = Grid::new(inst);
    let mut best: Option<Vec<Action>> = None;
    let mut spent = 0;
    for k in 1..=DIRECT_LATTICES.min(all.len()) {
        let slots: Vec<Point> = all[..k].iter().flatten().copied().collect();
        let (actions, used) = direct(inst, &slots, reach, DIRECT_WEIGHT, nodes, limits);
        spent += used;
        let actions = actions
            .and_then(|a| checked(inst, a))
            .map(|a| shortened_plan(inst, &mut grid, &slots, a, limits));
        if let Some(a) = actions
            && best.as_ref().is_none_or(|b| a.len() < b.len())
        {
            best = Some(a);
        }
    }
    (best, spent)
}

/// The neighbour reach of the direct plan's graph and of the windows' graph
/// on `inst` ([`DIRECT_REACH`] diameters).
fn direct_reach(inst: &Instance) -> f64 {
    DIRECT_REACH * 2.0 * inst.radius
}

/// A puzzle's plan merged ([`merged`]), `None` if the checker refuses it.
fn checked(inst: &Instance, actions: Vec<Action>) -> Option<Vec<Action>> {
    Some(merged(actions)).filter(|a| valid(inst, a))
}

/// A checked plan (see [`checked`]) with its windows solved again on the
/// graph of its points and `slots` ([`windows`]), then polished. Both steps
/// test every segment as the checker does; the check after each is the
/// contract's, and the plan stands as it was before a step that fails it.
fn shortened_plan(
    inst: &Instance,
    grid: &mut Grid,
    slots: &[Point],
    actions: Vec<Action>,
    limits: &Limits,
) -> Vec<Action> {
    let reach = direct_reach(inst);
    let (shorter, _) =
        windows::shortened(inst, slots, reach, actions.clone(), WINDOWS_NODES, limits);
    let actions = if valid(inst, &shorter) {
        shorter
    } else {
        actions
    };
    let polished = merged(polish::polish(grid, actions.clone(), limits));
    if valid(inst, &polished) {
        polished
    } else {
        actions
    }
}

/// Where the discs of `inst` stand after `moves`.
fn standing_after(inst: &Instance, moves: &[Action]) -> Vec<Point> {
    let mut at = inst.starts.clone();
    for m in moves {
        at[m.object] = *m.path.last().expect("a path");
    }
    at
}

/// `points` without repeats (exactly equal points), in their first order.
fn distinct(points: impl IntoIterator<Item = Point>) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::new();
    for p in points {
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out
}

/// The plan through the lattice: entry onto the first of `all` (at most
/// [`LATTICES`]) whose entries and puzzle succeed within `nodes` states in
/// all, the puzzle, and the goal's entry reversed; checked. The states
/// expanded.
fn through_lattice(
    inst: &Instance,
    grid: &mut Grid,
    all: Vec<Vec<Point>>,
    nodes: u64,
    limits: &Limits,
) -> (Option<Vec<Action>>, u64) {
    let mut spent = 0;
    for slots in all.into_iter().take(LATTICES) {
        if limits.expired() || spent >= nodes || grid.work() > ENTRY_WORK {
            break;
        }
        let Some((enter, from)) = entry(grid, &inst.starts, &slots, limits) else {
            continue;
        };
        let Some((leave, to)) = entry(grid, &inst.goals, &slots, limits) else {
            continue;
        };
        let Some(lattice) = Lattice::new(inst, slots, limits) else {
            break;
        };
        let (moves, used) = lattice.puzzle(&from, &to, nodes - spent, limits);
        spent += used;
        let Some(moves) = moves else { continue };
        let mut actions = enter;
        actions.extend(moves);
        actions.extend(leave.into_iter().rev().map(|mut a| {
            a.path.reverse();
            a
        }));
        if valid(inst, &actions) {
            return (Some(actions), spent);
        }
    }
    (None, spent)
}

/// The direct plan: the puzzle played on the starts, the goals and the slots
/// of a lattice at once (they overlap: a disc on one blocks those its disc
/// touches), each disc from its start to its goal, the search counting moves
/// rather than slides. No disc needs to go onto the lattice and off it again,
/// so the plan is far shorter than [`plan`]'s when the starts and goals have
/// the room to move among them; `None` when the search fails within `nodes`
/// states (and the states expanded).
fn direct(
    inst: &Instance,
    slots: &[Point],
    reach: f64,
    weight: u32,
    nodes: u64,
    limits: &Limits,
) -> (Option<Vec<Action>>, u64) {
    let points = distinct(inst.starts.iter().chain(&inst.goals).chain(slots).copied());
    let index = |p: &Point| points.iter().position(|q| q == p).expect("a point");
    let from: Vec<usize> = inst.starts.iter().map(index).collect();
    let to: Vec<usize> = inst.goals.iter().map(index).collect();
    if points.len() >= EMPTY as usize {
        return (None, 0);
    }
    let Some(mut graph) = Lattice::with_reach(inst, points, reach, limits) else {
        return (None, 0);
    };
    graph.estimate = Estimate::MovesAndSlides;
    graph.weight = weight;
    graph.max_work = DIRECT_WORK;
    graph.puzzle(&from, &to, nodes, limits)
}

/// Whether `actions` is a valid plan of `inst` (the checker's replay).
fn valid(inst: &Instance, actions: &[Action]) -> bool {
    let plan = Plan {
        status: Status::Solved,
        planner: String::new(),
        actions: actions.to_vec(),
        stats: Default::default(),
    };
    check(inst, &plan).is_ok()
}

/// The actions with those of one object in a row joined into one, and those
/// that end where they began dropped (the others never see them), until
/// neither applies.
fn merged(mut actions: Vec<Action>) -> Vec<Action> {
    loop {
        let before = actions.len();
        let mut out: Vec<Action> = Vec::with_capacity(actions.len());
        for a in actions {
            match out.last_mut() {
                Some(last) if last.object == a.object => {
                    last.path.extend(a.path.into_iter().skip(1));
                }
                _ => out.push(a),
            }
        }
        out.retain(|a| a.path.first() != a.path.last());
        for a in &mut out {
            a.path.dedup();
        }
        if out.len() == before {
            return out;
        }
        actions = out;
    }
}

/// The staggered lattices that fit `inst`'s workspace with at least
/// [`HOLES`] slots beyond one per disc, roomiest first (largest distance
/// between two slots): rows of `k` slots, every other row shifted by half a
/// step, spanning the bounding box of the workspace, and the same by columns;
/// slots where the disc does not fit (walls, obstacles) left out.
fn lattices(inst: &Instance) -> Vec<Vec<Point>> {
    let ring = inst.workspace.ring();
    let (lo, hi) = crate::geometry::bbox(&ring);
    let r = inst.radius;
    let (w, h) = (hi.x - lo.x - 2.0 * r, hi.y - lo.y - 2.0 * r);
    let need = inst.n() + HOLES;
    let mut found: Vec<(f64, Vec<Point>)> = Vec::new();
    for transpose in [false, true] {
        let (along, across) = if transpose { (h, w) } else { (w, h) };
        for k in 2..=MAX_SIDE {
            for rows in (2..=MAX_SIDE).filter(|rows| k * rows >= need) {
                let step = along / (k as f64 - 0.5);
                let rise = across / (rows as f64 - 1.0);
                let diagonal = (0.25 * step * step + rise * rise).sqrt();
                let spacing = step.min(diagonal).min(2.0 * rise);
                if spacing < 2.0 * r {
                    continue;
                }
                for shifted in [0, 1] {
                    let slots: Vec<Point> = (0..rows)
                        .flat_map(|j| {
                            let shift = if (j + shifted) % 2 == 1 { 0.5 } else { 0.0 };
                            (0..k).map(move |c| ((c as f64 + shift) * step, j as f64 * rise))
                        })
                        .map(|(a, b)| {
                            let (x, y) = if transpose { (b, a) } else { (a, b) };
                            Point::new(lo.x + r + x, lo.y + r + y)
                        })
                        .filter(|&p| slide_is_clear(inst, &ring, &[], 0, p, p))
                        .collect();
                    if slots.len() >= need {
                        found.push((spacing, slots));
                    }
                }
            }
        }
    }
    found.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.len().cmp(&b.1.len())));
    found.into_iter().map(|(_, s)| s).collect()
}

/// Entry: the moves (exact paths) that bring the discs from `arrangement`
/// onto distinct slots, and the slot each ends on; `None` when every try gets
/// stuck. Each step moves one disc not on a slot to the nearest free slot its
/// pocket reaches: in the first try the disc with the nearest such slot, in
/// each of the [`ENTRY_TRIES`] - 1 others a disc drawn at random (seeded).
fn entry(
    grid: &mut Grid,
    arrangement: &[Point],
    slots: &[Point],
    limits: &Limits,
) -> Option<(Vec<Action>, Vec<usize>)> {
    (0..ENTRY_TRIES).find_map(|t| {
        let mut rng = (t > 0).then(|| ChaCha8Rng::seed_from_u64(ENTRY_STREAM ^ u64::from(t)));
        entry_try(grid, arrangement, slots, limits, rng.as_mut())
    })
}

/// One try of [`entry`]: the disc with the nearest reachable slot moves, or
/// with `rng`, a disc drawn among those that reach one.
fn entry_try(
    grid: &mut Grid,
    arrangement: &[Point],
    slots: &[Point],
    limits: &Limits,
    mut rng: Option<&mut ChaCha8Rng>,
) -> Option<(Vec<Action>, Vec<usize>)> {
    let n = arrangement.len();
    let mut at = arrangement.to_vec();
    let mut on: Vec<Option<usize>> = vec![None; n];
    let mut taken = vec![false; slots.len()];
    let mut moves = Vec::new();
    while on.iter().any(Option::is_none) {
        if limits.expired() || grid.work() > ENTRY_WORK {
            return None;
        }
        // For each disc not on a slot, the nearest free slot its pocket
        // reaches.
        let mut options: Vec<(f64, usize, usize, Vec<Point>)> = Vec::new();
        for o in (0..n).filter(|&o| on[o].is_none()) {
            let mut free: Vec<usize> = (0..slots.len()).filter(|&s| !taken[s]).collect();
            free.sort_by(|&a, &b| at[o].dist(slots[a]).total_cmp(&at[o].dist(slots[b])));
            if let Some((k, path)) = grid.first_reached(&at, o, free.iter().map(|&s| slots[s])) {
                options.push((at[o].dist(slots[free[k]]), o, free[k], path));
            }
        }
        if options.is_empty() {
            return None;
        }
        let k = match rng.as_deref_mut() {
            Some(rng) => rng.random_range(0..options.len()),
            None => (0..options.len())
                .min_by(|&a, &b| options[a].0.total_cmp(&options[b].0))
                .expect("non-empty"),
        };
        let (_, o, s, path) = options.swap_remove(k);
        at[o] = slots[s];
        on[o] = Some(s);
        taken[s] = true;
        if path[0] != path[path.len() - 1] {
            moves.push(Action::sliding(o, path));
        }
    }
    Some((
        moves,
        on.into_iter().map(|s| s.expect("on a slot")).collect(),
    ))
}

/// What the puzzle's estimate counts per disc not on its target.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Estimate {
    /// The slides to its target slot (each move counts once in the cost,
    /// however many slides it makes: a plan found soon rather than short).
    Slides,
    /// One for the move it needs, plus those slides.
    MovesAndSlides,
    /// One for the move it needs: never more than the moves left, so that
    /// with weight one the search finds the fewest moves on its graph.
    Moves,
}

/// The slot graph of one lattice.
struct Lattice {
    slots: Vec<Point>,
    /// Per slot, its neighbours and, per neighbour, the slots whose discs
    /// block the slide between them.
    next: Vec<Vec<(usize, Vec<usize>)>>,
    /// Fewest slides between two slots, ignoring what blocks them.
    hops: Vec<Vec<u32>>,
    /// What the estimate counts per disc.
    estimate: Estimate,
    /// Weight of the estimate against the moves made (above one: a plan
    /// found sooner rather than a shorter one).
    weight: u32,
    /// Slides one search may examine (a work count: the cost of an
    /// expansion grows with the discs and the points).
    max_work: u64,
}

impl Lattice {
    /// The slot graph of a lattice (neighbours: slots at most
    /// [`NEIGHBOUR_REACH`] times the smallest slot distance apart), `None`
    /// when the deadline passes meanwhile.
    fn new(inst: &Instance, slots: Vec<Point>, limits: &Limits) -> Option<Lattice> {
        let m = slots.len();
        let nearest = (0..m)
            .flat_map(|a| (a + 1..m).map(move |b| (a, b)))
            .map(|(a, b)| slots[a].dist(slots[b]))
            .fold(f64::INFINITY, f64::min);
        Lattice::with_reach(inst, slots, NEIGHBOUR_REACH * nearest, limits)
    }

    /// The graph of `slots` (any points where a disc fits, overlapping or
    /// not), neighbours at most `reach` apart; a slide is blocked by every
    /// slot whose disc would touch the moving one on its segment (the end
    /// slot among them, and those that overlap it). `None` when the
    /// deadline passes meanwhile.
    fn with_reach(
        inst: &Instance,
        slots: Vec<Point>,
        reach: f64,
        limits: &Limits,
    ) -> Option<Lattice> {
        let m = slots.len();
        let ring = inst.workspace.ring();
        let r = inst.radius;
        let mut next = vec![Vec::new(); m];
        for a in 0..m {
            if limits.expired() {
                return None;
            }
            for b in 0..m {
                if a == b
                    || slots[a].dist(slots[b]) > reach
                    || !slide_is_clear(inst, &ring, &[], 0, slots[a], slots[b])
                {
                    continue;
                }
                let block: Vec<usize> = (0..m)
                    .filter(|&w| {
                        w != a
                            && point_segment_distance(slots[w], slots[a], slots[b])
                                < 2.0 * r * (1.0 + BLOCK_MARGIN)
                    })
                    .collect();
                next[a].push((b, block));
            }
        }
        let mut bfs = Bfs::new(m);
        let hops = (0..m)
            .map(|a| {
                let mut d = vec![u32::MAX; m];
                d[a] = 0;
                bfs.run([a], |u, frontier| {
                    for &(v, _) in &next[u] {
                        if frontier.reach(v) {
                            d[v] = d[u] + 1;
                        }
                    }
                    true
                });
                d
            })
            .collect();
        Some(Lattice {
            slots,
            next,
            hops,
            estimate: Estimate::Slides,
            weight: WEIGHT,
            max_work: u64::MAX,
        })
    }

    /// The estimate of a state (`state[s]`: the disc on slot `s`): the slides
    /// each disc needs to its target slot, ignoring the others.
    fn estimate(&self, state: &[Small], target: &[usize]) -> Option<u32> {
        let mut h = 0u32;
        for (s, &d) in state.iter().enumerate() {
            if d != EMPTY {
                if self.hops[s][target[d as usize]] == u32::MAX {
                    return None;
                }
                h += self.cost(s, target[d as usize]);
            }
        }
        Some(h)
    }

    /// A disc's share of the estimate on slot `s` with target `t` (reached:
    /// `t` is reachable from `s`).
    fn cost(&self, s: usize, t: usize) -> u32 {
        match self.estimate {
            Estimate::Slides => self.hops[s][t],
            Estimate::MovesAndSlides => u32::from(s != t) + self.hops[s][t],
            Estimate::Moves => u32::from(s != t),
        }
    }

    /// The slots disc `d` on slot `u` of `state` reaches along empty slots,
    /// with the slides their neighbours leave open (its own slot vacated):
    /// `u` first, then in the order reached; `bfs` keeps the way to each, and
    /// `work` counts the slides examined.
    fn reach(&self, state: &[Small], u: usize, bfs: &mut Bfs, work: &mut u64) -> Vec<usize> {
        bfs.run([u], |a, frontier| {
            *work += self.next[a].len() as u64;
            for (b, block) in &self.next[a] {
                if !frontier.reached(*b) && block.iter().all(|&w| w == u || state[w] == EMPTY) {
                    frontier.reach(*b);
                }
            }
            true
        })
        .iter()
        .map(|&s| s as usize)
        .collect()
    }

    /// The puzzle's moves from slots `from` to slots `to` (per disc), by a
    /// weighted best-first search (`f = g + weight h`) that expands at most
    /// `nodes` states and generates at most [`MAX_GENERATED`]; the states
    /// expanded. Compact: each state generated
    /// keeps only its move and the expanded state it came from, and states
    /// are told apart by Zobrist fingerprints (a collision could only hide a
    /// state, never yield a wrong move: the plan is checked).
    fn puzzle(
        &self,
        from: &[usize],
        to: &[usize],
        nodes: u64,
        limits: &Limits,
    ) -> (Option<Vec<Action>>, u64) {
        let m = self.slots.len();
        let n = from.len();
        let mut rng = ChaCha8Rng::seed_from_u64(ZOBRIST_STREAM);
        let zobrist: Vec<u64> = (0..m * n).map(|_| rng.random()).collect();
        let print = |state: &[Small]| {
            state
                .iter()
                .enumerate()
                .filter(|&(_, &d)| d != EMPTY)
                .fold(0u64, |x, (s, &d)| x ^ zobrist[s * n + d as usize])
        };
        let mut start = vec![EMPTY; m];
        for (d, &s) in from.iter().enumerate() {
            start[s] = d as Small;
        }
        let mut goal = vec![EMPTY; m];
        for (d, &s) in to.iter().enumerate() {
            goal[s] = d as Small;
        }
        let Some(h0) = self.estimate(&start, to) else {
            return (None, 0);
        };
        // Generated states: (expanded parent, disc, from, to, g); the first
        // is the start.
        let mut made: Vec<(u32, Small, Small, Small, u32)> = vec![(u32::MAX, 0, 0, 0, 0)];
        // Expanded states, `m` bytes each, and the generated state each was.
        let mut arena: Vec<Small> = Vec::new();
        let mut was: Vec<u32> = Vec::new();
        let mut seen: FxHashSet<u64> = FxHashSet::default();
        seen.insert(print(&start));
        let mut work = 0u64;
        let mut open = MinQueue::new();
        open.push((self.weight * h0, h0), 0u32);
        let mut spent = 0u64;
        let mut bfs = Bfs::new(m);
        let mut state = vec![EMPTY; m];
        while let Some(((_, h), k)) = open.pop() {
            let (parent, d, u, v, g) = made[k as usize];
            if parent == u32::MAX {
                state.copy_from_slice(&start);
            } else {
                let p = parent as usize * m;
                state.copy_from_slice(&arena[p..p + m]);
                state[u as usize] = EMPTY;
                state[v as usize] = d;
            }
            if h == 0 && state == goal {
                return (Some(self.replay(&made, &arena, &was, k)), spent);
            }
            spent += 1;
            if spent >= nodes
                || made.len() > MAX_GENERATED
                || work > self.max_work
                || (spent.is_multiple_of(256) && limits.expired())
            {
                return (None, spent);
            }
            let here = (arena.len() / m) as u32;
            arena.extend_from_slice(&state);
            was.push(k);
            let fp = print(&state);
            for u in 0..m {
                let d = state[u];
                if d == EMPTY {
                    continue;
                }
                let t = to[d as usize];
                let reached = self.reach(&state, u, &mut bfs, &mut work);
                for &v in &reached[1..] {
                    let next_fp = fp ^ zobrist[u * n + d as usize] ^ zobrist[v * n + d as usize];
                    if !seen.insert(next_fp) {
                        continue;
                    }
                    if self.hops[v][t] == u32::MAX {
                        continue;
                    }
                    let h2 = h + self.cost(v, t) - self.cost(u, t);
                    made.push((here, d, u as Small, v as Small, g + 1));
                    let id = (made.len() - 1) as u32;
                    open.push((g + 1 + self.weight * h2, h2), id);
                }
            }
        }
        (None, spent)
    }

    /// The actions that lead to generated state `k`, each along the slots
    /// its disc passes (`arena`: the expanded states, `was`: the generated
    /// state each one was).
    fn replay(
        &self,
        made: &[(u32, Small, Small, Small, u32)],
        arena: &[Small],
        was: &[u32],
        mut k: u32,
    ) -> Vec<Action> {
        let m = self.slots.len();
        let mut steps = Vec::new();
        loop {
            let (parent, d, u, v, _) = made[k as usize];
            if parent == u32::MAX {
                break;
            }
            steps.push((parent, d, u as usize, v as usize));
            k = was[parent as usize];
        }
        steps.reverse();
        let mut bfs = Bfs::new(m);
        steps
            .into_iter()
            .map(|(parent, d, u, v)| {
                let p = parent as usize * m;
                let state = &arena[p..p + m];
                self.reach(state, u, &mut bfs, &mut 0);
                let way = bfs.path_to(v);
                Action::sliding(d as usize, way.iter().map(|&s| self.slots[s]).collect())
            })
            .collect()
    }
}
#[cfg(test)]
mod tests;
