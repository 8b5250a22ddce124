//! What stands on a place, for the overlap tests the planners and bounds
//! make between objects at rest: a disc (the paper's objects, and discs of
//! several sizes) or a body of any shape placed by its pose. Discs keep the
//! distance test of [`clearance::discs_overlap`]; bodies the signed gap of
//! their convex pieces against the checker's tolerance.

use super::Point;
use super::clearance::{self, body_tolerance, discs_overlap};
use super::shape::{Piece, pieces_gap};

/// An object at rest.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Stand {
    /// A disc: its centre and radius.
    Disc(Point, f64),
    /// A body: its reference point, its reach (the farthest point from the
    /// reference point) and its pieces, placed.
    Body {
        at: Point,
        reach: f64,
        pieces: Vec<Piece>,
    },
}

impl Stand {
    /// The reference point.
    pub(crate) fn centre(&self) -> Point {
        match self {
            Stand::Disc(c, _) => *c,
            Stand::Body { at, .. } => *at,
        }
    }

    /// How far the object reaches from its reference point.
    pub(crate) fn reach(&self) -> f64 {
        match self {
            Stand::Disc(_, r) => *r,
            Stand::Body { reach, .. } => *reach,
        }
    }

    /// Whether the two objects' interiors overlap (by more than the
    /// checker's tolerance).
    pub(crate) fn overlaps(&self, other: &Stand) -> bool {
        match (self, other) {
            (Stand::Disc(a, ra), Stand::Disc(b, rb)) => discs_overlap(*a, *ra, *b, *rb),
            _ => {
                let (ra, rb) = (self.reach(), other.reach());
                if self.centre().dist(other.centre()) >= ra + rb {
                    return false;
                }
                let disc = |c: Point, r: f64| vec![Piece { core: vec![c], r }];
                let pieces = |s: &Stand| match s {
                    Stand::Disc(c, r) => disc(*c, *r),
                    Stand::Body { pieces, .. } => pieces.clone(),
                };
                pieces_gap(&pieces(self), &pieces(other), 0.0) < -body_tolerance(ra, rb)
            }
        }
    }
}

/// Objects at rest bucketed by a grid of square cells, for asking which of
/// them overlap a given object among many (a parking spot's tests against
/// every object standing on a table of a thousand). Two objects overlap only
/// closer than their reaches summed, so only the cells within that of the
/// object asked about are looked at: the answers are those of a scan.
pub(crate) struct StandGrid<'a> {
    stands: &'a [Stand],
    /// The side of a cell, and the largest reach of the stands.
    cell: f64,
    reach: f64,
    cells: rustc_hash::FxHashMap<(i64, i64), Vec<u32>>,
}

impl<'a> StandGrid<'a> {
    /// The grid of `stands`.
    pub(crate) fn new(stands: &'a [Stand]) -> Self {
        let reach = stands.iter().map(Stand::reach).fold(0.0, f64::max);
        // No reach (no stands): one cell holds all.
        let cell = if reach > 0.0 {
            2.0 * reach
        } else {
            f64::INFINITY
        };
        let mut cells: rustc_hash::FxHashMap<(i64, i64), Vec<u32>> = Default::default();
        for (k, s) in stands.iter().enumerate() {
            let c = s.centre();
            cells
                .entry(((c.x / cell).floor() as i64, (c.y / cell).floor() as i64))
                .or_default()
                .push(k as u32);
        }
        StandGrid {
            stands,
            cell,
            reach,
            cells,
        }
    }

    /// Calls `f` with every stand that may overlap `s` (those of the cells
    /// within the two reaches of it), until it says stop (`false`). When
    /// those cells outnumber the stands (an object asked about that reaches
    /// far beyond the stands' own size, or no stands), every stand is passed.
    fn near(&self, s: &Stand, mut f: impl FnMut(&Stand) -> bool) {
        let (c, d) = (s.centre(), s.reach() + self.reach);
        let span = |v: f64| {
            (
                ((v - d) / self.cell).floor() as i64,
                ((v + d) / self.cell).floor() as i64,
            )
        };
        let ((x0, x1), (y0, y1)) = (span(c.x), span(c.y));
        let cells = (x1.saturating_sub(x0) as u128 + 1) * (y1.saturating_sub(y0) as u128 + 1);
        if cells > self.stands.len() as u128 {
            for t in self.stands {
                if !f(t) {
                    return;
                }
            }
            return;
        }
        for i in x0..=x1 {
            for j in y0..=y1 {
                for &k in self.cells.get(&(i, j)).into_iter().flatten() {
                    if !f(&self.stands[k as usize]) {
                        return;
                    }
                }
            }
        }
    }

    /// Whether any of the stands overlaps `s` (as [`Stand::overlaps`]).
    pub(crate) fn any_overlaps(&self, s: &Stand) -> bool {
        let mut any = false;
        self.near(s, |t| {
            any = t.overlaps(s);
            !any
        });
        any
    }

    /// How many of the stands overlap `s`.
    pub(crate) fn count_overlaps(&self, s: &Stand) -> usize {
        let mut count = 0;
        self.near(s, |t| {
            count += usize::from(t.overlaps(s));
            true
        });
        count
    }
}

/// Every pair `(a, b)` of an object `a` of `here` and an object `b` of
/// `there` that overlap, in increasing order (as
/// [`clearance::overlapping_pairs`], which it is for discs).
pub(crate) fn overlapping_stands(here: &[Stand], there: &[Stand]) -> Vec<(usize, usize)> {
    let as_disc = |s: &Stand| match s {
        Stand::Disc(c, r) => Some((*c, *r)),
        Stand::Body { .. } => None,
    };
    let discs = |v: &[Stand]| v.iter().map(as_disc).collect::<Option<Vec<_>>>();
    if let (Some(a), Some(b)) = (discs(here), discs(there)) {
        return clearance::overlapping_pairs(&a, &b);
    }
    let widest = here
        .iter()
        .chain(there)
        .map(Stand::reach)
        .fold(0.0, f64::max);
    let grid = super::PointGrid::new(
        there.iter().map(Stand::centre),
        2.0 * widest.max(f64::MIN_POSITIVE),
    );
    let mut pairs = Vec::new();
    for (a, s) in here.iter().enumerate() {
        let first = pairs.len();
        pairs.extend(
            grid.near(s.centre())
                .filter(|&b| s.overlaps(&there[b]))
                .map(|b| (a, b)),
        );
        pairs[first..].sort_unstable();
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// A disc or a box of random size, place and turn.
    fn random_stand(rng: &mut rand_chacha::ChaCha8Rng) -> Stand {
        let at = Point::new(rng.random_range(-5.0..25.0), rng.random_range(-5.0..25.0));
        if rng.random_bool(0.5) {
            return Stand::Disc(at, rng.random_range(0.2..1.5));
        }
        let (w, h, t) = (
            rng.random_range(0.2..2.0_f64),
            rng.random_range(0.2..1.0_f64),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        let corner = |x: f64, y: f64| {
            Point::new(
                at.x + x * t.cos() - y * t.sin(),
                at.y + x * t.sin() + y * t.cos(),
            )
        };
        Stand::Body {
            at,
            reach: (w * w + h * h).sqrt(),
            pieces: vec![Piece {
                core: vec![corner(-w, -h), corner(w, -h), corner(w, h), corner(-w, h)],
                r: 0.0,
            }],
        }
    }

    /// The grid answers as a scan of every stand does.
    #[test]
    fn the_grid_finds_what_a_scan_finds() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let stands: Vec<Stand> = (0..300).map(|_| random_stand(&mut rng)).collect();
        let grid = StandGrid::new(&stands);
        let mut hits = 0;
        for _ in 0..2_000 {
            let probe = random_stand(&mut rng);
            let scan = stands.iter().filter(|s| s.overlaps(&probe)).count();
            assert_eq!(grid.count_overlaps(&probe), scan, "{probe:?}");
            assert_eq!(grid.any_overlaps(&probe), scan > 0);
            hits += scan;
        }
        assert!(hits > 500, "{hits}");
        // No stands, and a probe reaching far past the stands' size, with
        // both signs of coordinates: answered at once.
        let empty = StandGrid::new(&[]);
        for probe in [
            Stand::Disc(Point::new(-3.0, 4.0), 1.0),
            Stand::Disc(Point::new(3.0, -4.0), 1.0),
        ] {
            assert!(!empty.any_overlaps(&probe));
            assert_eq!(empty.count_overlaps(&probe), 0);
        }
        let tiny = [Stand::Disc(Point::new(0.0, 0.0), 1e-9)];
        let huge = Stand::Disc(Point::new(-1.0, 1.0), 1e6);
        assert!(StandGrid::new(&tiny).any_overlaps(&huge));
    }
}
