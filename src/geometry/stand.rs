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
