//! Where one disc can go while the others stand still, on a fine grid of the
//! table, with paths the plan checker accepts.
//!
//! A cell is free for the mover when its centre keeps a margin of half a cell
//! (and a little more) beyond contact from every other disc and from the walls
//! and obstacles, so that the straight segment between two neighbouring free
//! cells is clear. The mover's *pocket* is flooded from the cells its centre
//! joins by a segment the checker's own test confirms; a target joins the
//! pocket the same way. Paths are polylines of such segments, straightened
//! where the exact test allows. A passage narrower than the margin is lost:
//! the grid finds fewer paths than exist, never a path that does not.

use crate::geometry::clearance::discs_overlap;
use crate::geometry::{Point, bbox, point_in_ring, point_ring_distance};
use crate::instance::Instance;
use crate::planners::slide_is_clear;
use crate::search::Bfs;

/// Grid cells per disc radius.
const CELLS_PER_RADIUS: f64 = 8.0;
/// Cells whose centres are at most this many cells from a point are tried to
/// join it to the grid.
const ATTACH_CELLS: i64 = 2;

/// The grid of one table whose discs all have the same radius.
pub(super) struct Grid<'i> {
    inst: &'i Instance,
    ring: Vec<Point>,
    /// Cell side.
    h: f64,
    /// Corner of cell (0, 0).
    origin: Point,
    nx: usize,
    ny: usize,
    /// Per cell, the clearance of its centre from the walls and obstacles
    /// beyond the radius and the margin (negative: not free).
    clearance: Vec<f32>,
    /// What a free cell keeps beyond contact.
    margin: f64,
    /// Flood scratch: the cells the last flood reached, and from where.
    bfs: Bfs,
    /// Work done so far: cells tested in floods, and segments tested.
    work: std::cell::Cell<u64>,
}

impl<'i> Grid<'i> {
    pub fn new(inst: &'i Instance) -> Grid<'i> {
        let ring = inst.workspace.ring();
        let r = inst.radius;
        let h = r / CELLS_PER_RADIUS;
        let (lo, hi) = bbox(&ring);
        let nx = ((hi.x - lo.x) / h).ceil().max(1.0) as usize;
        let ny = ((hi.y - lo.y) / h).ceil().max(1.0) as usize;
        let margin = 0.5 * h * (1.0 + 1e-6);
        let mut grid = Grid {
            inst,
            ring,
            h,
            origin: lo,
            nx,
            ny,
            clearance: Vec::new(),
            margin,
            bfs: Bfs::new(nx * ny),
            work: std::cell::Cell::new(0),
        };
        grid.clearance = (0..nx * ny)
            .map(|c| {
                let p = grid.centre(c as u32);
                if !point_in_ring(p, &grid.ring) {
                    return -1.0;
                }
                let mut d = point_ring_distance(p, &grid.ring);
                for obs in &inst.obstacles {
                    if point_in_ring(p, obs) {
                        return -1.0;
                    }
                    d = d.min(point_ring_distance(p, obs));
                }
                (d - r - margin) as f32
            })
            .collect();
        grid
    }

    /// The instance whose table the grid covers.
    pub fn instance(&self) -> &'i Instance {
        self.inst
    }

    /// The work done so far: grid cells tested in floods, and segments
    /// tested, since the grid was made.
    pub fn work(&self) -> u64 {
        self.work.get()
    }

    fn centre(&self, c: u32) -> Point {
        let (i, j) = (c as usize % self.nx, c as usize / self.nx);
        Point::new(
            self.origin.x + (i as f64 + 0.5) * self.h,
            self.origin.y + (j as f64 + 0.5) * self.h,
        )
    }

    /// The cells whose centres are within [`ATTACH_CELLS`] cells of `p`.
    fn around(&self, p: Point) -> impl Iterator<Item = u32> + '_ {
        let ci = ((p.x - self.origin.x) / self.h).floor() as i64;
        let cj = ((p.y - self.origin.y) / self.h).floor() as i64;
        (-ATTACH_CELLS..=ATTACH_CELLS).flat_map(move |dj| {
            (-ATTACH_CELLS..=ATTACH_CELLS).filter_map(move |di| {
                let (i, j) = (ci + di, cj + dj);
                (i >= 0 && j >= 0 && (i as usize) < self.nx && (j as usize) < self.ny)
                    .then(|| (j as usize * self.nx + i as usize) as u32)
            })
        })
    }

    /// Whether cell `c` is free for object `o` in arrangement `at`.
    fn free(&self, at: &[Point], o: usize, c: u32) -> bool {
        if self.clearance[c as usize] < 0.0 {
            return false;
        }
        let p = self.centre(c);
        let reach = 2.0 * self.inst.radius + self.margin;
        at.iter()
            .enumerate()
            .all(|(j, &q)| j == o || p.dist(q) >= reach)
    }

    /// Whether `o` can slide straight from `a` to `b` in `at` (the checker's
    /// test).
    pub fn straight(&self, at: &[Point], o: usize, a: Point, b: Point) -> bool {
        self.work.set(self.work.get() + 1);
        slide_is_clear(self.inst, &self.ring, at, o, a, b)
    }

    /// Floods the pocket of object `o` in arrangement `at`; the parents stay
    /// in the grid until the next flood.
    fn flood(&mut self, at: &[Point], o: usize) {
        let seeds: Vec<usize> = self
            .around(at[o])
            .filter(|&c| self.free(at, o, c) && self.straight(at, o, at[o], self.centre(c)))
            .map(|c| c as usize)
            .collect();
        let mut bfs = std::mem::replace(&mut self.bfs, Bfs::new(0));
        bfs.run(seeds, |c, frontier| {
            let (i, j) = (c % self.nx, c / self.nx);
            let next = [
                (i > 0).then(|| c - 1),
                (i + 1 < self.nx).then(|| c + 1),
                (j > 0).then(|| c - self.nx),
                (j + 1 < self.ny).then(|| c + self.nx),
            ];
            for d in next.into_iter().flatten() {
                frontier.reach_if(d, || {
                    self.work.set(self.work.get() + 1);
                    self.free(at, o, d as u32)
                });
            }
            true
        });
        self.bfs = bfs;
    }

    /// The first of `targets` (its index among them) that object `o`
    /// reaches from where it stands in `at`, and its path there, straightened
    /// where the exact test allows: a target is reached when it is free of the
    /// others and joins the mover's pocket (or the mover itself) by a clear
    /// segment.
    pub fn first_reached(
        &mut self,
        at: &[Point],
        o: usize,
        targets: impl IntoIterator<Item = Point>,
    ) -> Option<(usize, Vec<Point>)> {
        let r = self.inst.radius;
        let mut flooded = false;
        for (k, target) in targets.into_iter().enumerate() {
            if at
                .iter()
                .enumerate()
                .any(|(j, &q)| j != o && discs_overlap(q, r, target, r))
            {
                continue;
            }
            if self.straight(at, o, at[o], target) {
                return Some((k, vec![at[o], target]));
            }
            if !flooded {
                self.flood(at, o);
                flooded = true;
            }
            let Some(cell) = self.around(target).find(|&c| {
                self.bfs.reached(c as usize)
                    && self.free(at, o, c)
                    && self.straight(at, o, self.centre(c), target)
            }) else {
                continue;
            };
            let cells = self.bfs.path_to(cell as usize);
            let mut pts = vec![at[o]];
            pts.extend(cells.iter().map(|&c| self.centre(c as u32)));
            pts.push(target);
            pts.dedup();
            return Some((k, self.straighten(at, o, &pts)));
        }
        None
    }

    /// From each kept point of `pts`, the farthest later point reached by a
    /// clear segment among those probed (doubling, then halving).
    fn straighten(&self, at: &[Point], o: usize, pts: &[Point]) -> Vec<Point> {
        let mut out = vec![pts[0]];
        let mut a = 0;
        let last = pts.len() - 1;
        while a < last {
            let mut step = 1;
            while a + 2 * step <= last && self.straight(at, o, pts[a], pts[a + 2 * step]) {
                step *= 2;
            }
            let mut best = a + step;
            let mut probe = step / 2;
            while probe > 0 {
                let b = best + probe;
                if b <= last && self.straight(at, o, pts[a], pts[b]) {
                    best = b;
                }
                probe /= 2;
            }
            out.push(pts[best]);
            a = best;
        }
        out
    }
}
