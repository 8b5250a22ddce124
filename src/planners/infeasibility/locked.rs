//! Locked objects: discs packed so tightly against each other, the walls and
//! the obstacles that they can never leave their starts, whatever the others
//! do.
//!
//! The collision model lets two discs come as close as `2r'` and a disc as
//! close as `r'` to a wall, with `r' = r (1 - CONTACT_TOLERANCE)`: a packing
//! that touches exactly still leaves each disc a rattle of about `1e-9 r`. So
//! "cannot move" is proved as "cannot move farther than `RATTLE` from its
//! start", with polygons of possible displacements:
//!
//! - every object `o` of a set `L` gets a convex polygon `P_o` (first the square
//!   of half-side `RATTLE`);
//! - a neighbour `j` of `L` at distance `D` (unit direction `u` from `o`) keeps
//!   `o`'s displacement `x` in the half-plane
//!   `u.x <= h_j(u) + (D^2 - s^2 + |x - y|^2) / (2D)`, where `s = 2r'` (for
//!   discs of radii `r_o` and `r_j`, `s = (r_o + r_j) (1 - CONTACT_TOLERANCE)`),
//!   `h_j` is the support function of `P_j` and `|x - y|^2 <= 8 RATTLE^2`
//!   (both displacements lie in the square); a wall edge whose foot stays
//!   inside the edge keeps it on its side (`-n.x <= h - r'`, `r'` the disc's
//!   own), a corner of the walls at distance `D` gives
//!   `u.x <= (D^2 - r'^2 + 2 RATTLE^2) / (2D)`;
//! - the polygons are clipped again from these half-planes until they stop
//!   shrinking (each round's polygon lies in the last one's: the supports only
//!   decrease).
//!
//! When every `P_o` ends strictly inside the square, no object of `L` ever
//! leaves its polygon: at the first moment one would, the others still lie in
//! theirs, so the mover's displacement satisfies the half-planes, which within
//! the square leave only points of its polygon, strictly inside the square.
//! Objects whose polygon reaches the square's edge are dropped from `L` and
//! the polygons computed again, until no one is dropped (a greatest fixpoint:
//! dropping an object only frees the others). Objects outside `L` are ignored
//! (their absence frees `L`, so the proof holds whatever they do).

use crate::geometry::clearance::CONTACT_TOLERANCE;
use crate::geometry::{Point, ring_edges};
use crate::instance::Instance;
use crate::planners::Limits;

/// How far from its start a locked object is proved to stay, in radii. Large
/// against the rattle of a packing (about `1e-9 r` per contact along a chain of
/// discs to a wall), small against the outer decomposition's shrink of the
/// discs (about `2e-6 r`), so that a locked disc may be treated as a disc at
/// its start in the proofs that use it.
pub(crate) const RATTLE: f64 = 1e-6;

/// Absorbs the rounding of the constants below (a few ulps of `r^2`).
const SAFETY: f64 = 1e-12;

/// Rounds of clipping: chains of contacts from a wall need about one round per
/// disc; the bound keeps a pathological input finite (then nobody is proved
/// locked).
const MAX_ROUNDS: usize = 400;

/// The locked objects and how far each is proved to stay from its start.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Locked {
    /// Object ids, ascending.
    pub objects: Vec<usize>,
    /// For each of `objects`, a bound on its distance from its start in any
    /// plan (at most `RATTLE * sqrt(2) * r`).
    pub reach: Vec<f64>,
}

/// A half-plane `dir . x <= offset`, `offset` computed from the neighbour's
/// support in `dir` (`of: Some(j)`) or fixed (walls).
#[derive(Clone, Copy, Debug)]
struct Contact {
    dir: Point,
    of: Option<usize>,
    constant: f64,
}

/// The objects of `inst` that can never leave their starts; `None` when
/// `limits` stop the rounds first.
pub(crate) fn locked(inst: &Instance, limits: &Limits) -> Option<Locked> {
    let n = inst.n();
    // `inst.radius` is the largest radius: the rattle and the rounding
    // allowance are taken on it.
    let r = inst.radius;
    let shrunk = |o: usize| inst.radius_of(o) * (1.0 - CONTACT_TOLERANCE);
    let rp: Vec<f64> = (0..n).map(shrunk).collect();
    let rho = RATTLE * r;
    let safety = SAFETY * r;
    let walls = wall_contacts(inst, &rp, rho, safety);
    let pairs = close_pairs(
        &inst.starts,
        2.0 * r * (1.0 - CONTACT_TOLERANCE) + 4.0 * rho,
    );
    let mut alive = vec![true; n];
    loop {
        if limits.expired() {
            return None;
        }
        let contacts: Vec<Vec<Contact>> = (0..n)
            .map(|o| {
                if !alive[o] {
                    return Vec::new();
                }
                let mut c = walls[o].clone();
                for &j in &pairs[o] {
                    let w = inst.starts[j].minus(inst.starts[o]);
                    let d = w.norm();
                    // The pair's contact distance, `2r'` for equal discs.
                    let s = (inst.radius_of(o) + inst.radius_of(j)) * (1.0 - CONTACT_TOLERANCE);
                    if alive[j] && d < s + 4.0 * rho {
                        c.push(Contact {
                            dir: w.scale(1.0 / d),
                            of: Some(j),
                            constant: (d * d - s * s + 8.0 * rho * rho) / (2.0 * d) + safety,
                        });
                    }
                }
                c
            })
            .collect();
        let polygons = shrink(&contacts, &alive, rho);
        let inside = |p: &Vec<Point>| {
            !p.is_empty()
                && p.iter()
                    .all(|v| v.x.abs() < rho * 0.999 && v.y.abs() < rho * 0.999)
        };
        let mut dropped = false;
        for o in 0..n {
            if alive[o] && !inside(&polygons[o]) {
                alive[o] = false;
                dropped = true;
            }
        }
        if !dropped {
            let objects: Vec<usize> = (0..n).filter(|&o| alive[o]).collect();
            let reach = objects
                .iter()
                .map(|&o| polygons[o].iter().map(|v| v.norm()).fold(0.0, f64::max) + safety)
                .collect();
            return Some(Locked { objects, reach });
        }
        if !alive.iter().any(|&a| a) {
            return Some(Locked::default());
        }
    }
}

/// The displacement polygons of the objects still `alive`, clipped from their
/// contacts until they stop shrinking (empty for the others).
fn shrink(contacts: &[Vec<Contact>], alive: &[bool], rho: f64) -> Vec<Vec<Point>> {
    let square = vec![
        Point::new(-rho, -rho),
        Point::new(rho, -rho),
        Point::new(rho, rho),
        Point::new(-rho, rho),
    ];
    let n = contacts.len();
    let mut polys: Vec<Vec<Point>> = (0..n)
        .map(|o| if alive[o] { square.clone() } else { Vec::new() })
        .collect();
    for _ in 0..MAX_ROUNDS {
        let support = |j: usize, d: Point| {
            polys[j]
                .iter()
                .map(|v| v.dot(d))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let next: Vec<Vec<Point>> = (0..n)
            .map(|o| {
                if !alive[o] {
                    return Vec::new();
                }
                let mut p = square.clone();
                for c in &contacts[o] {
                    let offset = c.constant + c.of.map_or(0.0, |j| support(j, c.dir));
                    p = clip(&p, c.dir, offset);
                    if p.is_empty() {
                        break;
                    }
                }
                p
            })
            .collect();
        let change = (0..n)
            .filter(|&o| alive[o])
            .map(|o| extent(&polys[o]) - extent(&next[o]))
            .fold(0.0, f64::max);
        polys = next;
        if change <= rho * 1e-9 {
            break;
        }
    }
    polys
}

/// The sum of a polygon's supports in sixteen directions (0 for an empty
/// one): it drops whenever the polygon shrinks noticeably on any side.
fn extent(p: &[Point]) -> f64 {
    const DIRECTIONS: usize = 16;
    if p.is_empty() {
        return 0.0;
    }
    (0..DIRECTIONS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / DIRECTIONS as f64;
            let d = Point::new(a.cos(), a.sin());
            p.iter().map(|v| v.dot(d)).fold(f64::NEG_INFINITY, f64::max)
        })
        .sum()
}

/// The part of convex polygon `p` where `dir . x <= offset`.
fn clip(p: &[Point], dir: Point, offset: f64) -> Vec<Point> {
    let mut out = Vec::with_capacity(p.len() + 1);
    for k in 0..p.len() {
        let (a, b) = (p[k], p[(k + 1) % p.len()]);
        let (fa, fb) = (a.dot(dir) - offset, b.dot(dir) - offset);
        if fa <= 0.0 {
            out.push(a);
        }
        if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
            let t = fa / (fa - fb);
            out.push(a.plus(b.minus(a).scale(t)));
        }
    }
    out
}

/// Pairs of starts closer than `reach`, as each object's list of neighbours
/// (a sweep along x).
fn close_pairs(starts: &[Point], reach: f64) -> Vec<Vec<usize>> {
    let mut order: Vec<usize> = (0..starts.len()).collect();
    order.sort_by(|&a, &b| starts[a].x.total_cmp(&starts[b].x));
    let mut near = vec![Vec::new(); starts.len()];
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if starts[b].x - starts[a].x >= reach {
                break;
            }
            if starts[a].dist(starts[b]) < reach {
                near[a].push(b);
                near[b].push(a);
            }
        }
    }
    near
}

/// The fixed half-planes the walls and obstacles give each object: an edge
/// whose foot stays inside it for every displacement in the square, and the
/// corners near the disc.
fn wall_contacts(inst: &Instance, rps: &[f64], rho: f64, safety: f64) -> Vec<Vec<Contact>> {
    let mut rings = vec![inst.workspace.ring()];
    rings.extend(inst.obstacles.iter().cloned());
    inst.starts
        .iter()
        .zip(rps)
        .map(|(&s, &rp)| {
            let mut out = Vec::new();
            for ring in &rings {
                for (a, b) in ring_edges(ring) {
                    let ab = b.minus(a);
                    let len = ab.norm();
                    if len == 0.0 {
                        continue;
                    }
                    let t = s.minus(a).dot(ab) / len;
                    let h = ab.cross(s.minus(a)) / len;
                    let margin = 2.0 * rho;
                    if t <= margin || t >= len - margin || h.abs() >= rp + 4.0 * rho {
                        continue;
                    }
                    // `n` points from the edge towards the disc.
                    let normal = Point::new(-ab.y, ab.x).scale(h.signum() / len);
                    out.push(Contact {
                        dir: normal.scale(-1.0),
                        of: None,
                        constant: h.abs() - rp + safety,
                    });
                }
                for &c in ring {
                    let w = c.minus(s);
                    let d = w.norm();
                    if d > 0.0 && d < rp + 4.0 * rho {
                        out.push(Contact {
                            dir: w.scale(1.0 / d),
                            of: None,
                            constant: (d * d - rp * rp + 2.0 * rho * rho) / (2.0 * d) + safety,
                        });
                    }
                }
            }
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn locked_now(inst: &Instance) -> Locked {
        locked(inst, &Limits::default()).expect("no limit")
    }
    use crate::instance::Workspace;

    /// `cols x rows` discs of radius 1 filling a box exactly, touching each
    /// other and the walls; `free` slots left empty.
    fn packed(cols: usize, rows: usize, free: &[(usize, usize)]) -> Instance {
        let mut starts = Vec::new();
        for y in 0..rows {
            for x in 0..cols {
                if !free.contains(&(x, y)) {
                    starts.push(Point::new(1.0 + 2.0 * x as f64, 1.0 + 2.0 * y as f64));
                }
            }
        }
        Instance {
            radius: 1.0,
            radii: Vec::new(),
            workspace: Workspace::Rect {
                width: 2.0 * cols as f64,
                height: 2.0 * rows as f64,
            },
            obstacles: Vec::new(),
            goals: starts.clone(),
            starts,
            buffers: Vec::new(),
            shapes: Default::default(),
        }
    }

    #[test]
    fn a_full_box_locks_every_disc() {
        let inst = packed(4, 3, &[]);
        let l = locked_now(&inst);
        assert_eq!(l.objects, (0..12).collect::<Vec<_>>());
        assert!(l.reach.iter().all(|&d| d < RATTLE * 1.5), "{:?}", l.reach);
    }

    #[test]
    fn a_free_slot_unlocks_the_whole_box() {
        // The centre slot of a 3 x 3 box: its neighbours can move into it,
        // then the corners into theirs.
        let inst = packed(3, 3, &[(1, 1)]);
        assert!(locked_now(&inst).objects.is_empty());
    }

    #[test]
    fn a_row_in_a_tight_corridor_is_locked_only_when_both_ends_close() {
        let closed = packed(5, 1, &[]);
        assert_eq!(locked_now(&closed).objects.len(), 5);
        // One slot free at the end: every disc can shift along.
        let open = packed(5, 1, &[(4, 0)]);
        assert!(locked_now(&open).objects.is_empty());
    }

    #[test]
    fn a_widened_gap_unlocks() {
        // The same full box, one disc a hair's breadth (1e-4 r) short of its
        // neighbour: it can move, and with it the row.
        let mut inst = packed(3, 1, &[]);
        inst.workspace = Workspace::Rect {
            width: 6.0001,
            height: 2.0,
        };
        assert!(locked_now(&inst).objects.is_empty());
    }

    #[test]
    fn obstacles_lock_a_block_as_walls_do() {
        // Four discs filling a 4 x 4 pen made of four obstacles in a large
        // room; then the same pen with its top wall lifted by a tenth.
        let pen = |top: f64| {
            let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
                vec![
                    Point::new(x0, y0),
                    Point::new(x1, y0),
                    Point::new(x1, y1),
                    Point::new(x0, y1),
                ]
            };
            let mut inst = packed(2, 2, &[]);
            for p in inst.starts.iter_mut().chain(inst.goals.iter_mut()) {
                *p = p.plus(Point::new(2.0, 2.0));
            }
            inst.workspace = Workspace::Rect {
                width: 10.0,
                height: 10.0,
            };
            inst.obstacles = vec![
                rect(1.0, 1.0, 2.0, 8.0),
                rect(6.0, 1.0, 7.0, 8.0),
                rect(2.0, 1.0, 6.0, 2.0),
                rect(2.0, top, 6.0, 8.0),
            ];
            inst
        };
        assert_eq!(locked_now(&pen(6.0)).objects, vec![0, 1, 2, 3]);
        assert!(locked_now(&pen(6.1)).objects.is_empty());
    }
}
