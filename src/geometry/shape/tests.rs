//! Shapes against sampling: pieces cover their polygon, gaps agree with
//! distances, turns proved clear are clear at every sampled angle.

use super::*;
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn square(c: Point, s: f64) -> Piece {
    let h = 0.5 * s;
    Piece {
        core: vec![
            p(c.x - h, c.y - h),
            p(c.x + h, c.y - h),
            p(c.x + h, c.y + h),
            p(c.x - h, c.y + h),
        ],
        r: 0.0,
    }
}

#[test]
fn gaps_of_squares_discs_and_segments() {
    let a = square(p(0.0, 0.0), 2.0);
    assert_eq!(gap(&a, &square(p(3.0, 0.0), 2.0)), 1.0);
    // Touching: zero; overlapping by a quarter: minus a quarter.
    assert_eq!(gap(&a, &square(p(2.0, 0.0), 2.0)), 0.0);
    assert_eq!(gap(&a, &square(p(1.75, 0.0), 2.0)), -0.25);
    let disc = |c: Point, r: f64| Piece { core: vec![c], r };
    assert!((gap(&a, &disc(p(3.0, 3.0), 1.0)) - (8f64.sqrt() - 1.0)).abs() < 1e-12);
    assert_eq!(gap(&disc(p(0.0, 0.0), 1.0), &disc(p(3.0, 0.0), 1.0)), 1.0);
    // A segment through the square, and one beside it.
    let seg = |a: Point, b: Point| Piece {
        core: vec![a, b],
        r: 0.0,
    };
    assert!(gap(&a, &seg(p(-5.0, 0.0), p(5.0, 0.0))) < 0.0);
    assert_eq!(gap(&a, &seg(p(-5.0, 1.0), p(5.0, 1.0))), 0.0);
    assert_eq!(gap(&a, &seg(p(-5.0, 3.0), p(5.0, 3.0))), 2.0);
    // Collinear segments apart along their line.
    assert_eq!(
        gap(
            &seg(p(0.0, 0.0), p(1.0, 0.0)),
            &seg(p(2.0, 0.0), p(3.0, 0.0))
        ),
        1.0
    );
}

#[test]
fn a_square_sliding_past_another_sweeps_its_way() {
    let moving = square(p(0.0, 0.0), 2.0);
    let rest = square(p(5.0, 2.5), 2.0);
    // Along y = 0 it passes below (the rest spans y 1.5 to 3.5): clear.
    assert!(gap(&moving.swept(p(10.0, 0.0)), &rest) > 0.0);
    // Along the diagonal it goes through.
    assert!(gap(&moving.swept(p(10.0, 5.0)), &rest) < 0.0);
}

fn l_shape() -> Vec<Point> {
    vec![
        p(0.0, 0.0),
        p(3.0, 0.0),
        p(3.0, 1.0),
        p(1.0, 1.0),
        p(1.0, 3.0),
        p(0.0, 3.0),
    ]
}

#[test]
fn pieces_cover_a_polygon_exactly() {
    let tetris_t = vec![
        p(-1.5, -0.5),
        p(-1.5, 0.5),
        p(-0.5, 0.5),
        p(-0.5, 1.5),
        p(0.5, 1.5),
        p(0.5, 0.5),
        p(1.5, 0.5),
        p(1.5, -0.5),
    ];
    for ring in [l_shape(), tetris_t] {
        let ring = ccw(ring);
        let pieces = convex_pieces(&ring);
        let area: f64 = pieces.iter().map(|c| 0.5 * ring_signed_area2(c)).sum();
        assert!(
            (area - 0.5 * ring_signed_area2(&ring)).abs() < 1e-12,
            "{pieces:?}"
        );
        assert!(pieces.iter().all(|c| is_convex_ccw(c)));
        assert!(pieces.len() <= 3, "{pieces:?}");
    }
}

#[test]
fn symmetries_of_the_shapes() {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    assert_eq!(Shape::Rectangle([2.0, 1.0]).symmetry(), Some(PI));
    assert_eq!(Shape::Rectangle([2.0, 2.0]).symmetry(), Some(FRAC_PI_2));
    assert_eq!(Shape::Disc(1.0).symmetry(), None);
    assert_eq!(Shape::Polygon(l_shape()).symmetry(), Some(TAU));
    let sq = Shape::Polygon(vec![p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)]);
    assert_eq!(sq.symmetry(), Some(FRAC_PI_2));
}

/// The least gap of a turning body to `other`, sampled every `step` radians.
fn sampled_least_gap(
    body: &Body,
    pivot: Point,
    (a, b): (f64, f64),
    other: &[Piece],
    samples: usize,
) -> f64 {
    (0..=samples)
        .map(|k| {
            let t = a + (b - a) * k as f64 / samples as f64;
            pieces_gap(&body.placed(&Pose::new(pivot, t)), other, f64::INFINITY)
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A turn proved clear is clear at every sampled angle; a turn found to
    /// hit overlaps at some angle.
    #[test]
    fn turns_agree_with_sampling(
        (w, h) in (0.5f64..4.0, 0.2f64..1.5),
        (ox, oy, os) in (-4.0f64..4.0, -4.0f64..4.0, 0.3f64..2.0),
        (a, span) in (0.0f64..6.3, -3.2f64..3.2),
    ) {
        let body = Shape::Rectangle([w, h]).body();
        let obstacle = vec![square(p(ox, oy), os)];
        let pivot = p(0.0, 0.0);
        // Not overlapping at the start.
        prop_assume!(pieces_gap(&body.placed(&Pose::new(pivot, a)), &obstacle, f64::INFINITY) > 1e-6);
        let hit = turn_hit(&body.pieces, body.reach, pivot, (a, a + span), &[&obstacle], 1e-9);
        let least = sampled_least_gap(&body, pivot, (a, a + span), &obstacle, 20_000);
        if hit.is_none() {
            prop_assert!(least > -1e-6, "proved clear, sampled overlap {least}");
        } else {
            prop_assert!(least < 1e-3, "found a hit, least sampled gap {least}");
        }
    }
}
