//! Seeded instance generation (paper Sec. VII) and classification.
//!
//! Starts and goals are sampled independently and uniformly in a square
//! workspace, each arrangement without overlaps. The size follows the paper's
//! density `n pi r^2 / area` (with discs of several sizes, their summed area
//! over the workspace's).

use crate::geometry::Point;
use crate::geometry::clearance::{self, discs_overlap};
use crate::geometry::shape::{Body, Pose, Shape, pieces_gap};
use crate::instance::{Instance, Shapes, Workspace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct GenerateSpec {
    /// Number of objects.
    pub objects: usize,
    /// The paper's density, `n pi r^2 / area`, in `(0, 0.9)`.
    pub density: f64,
    /// Seed of every random choice.
    pub seed: u64,
    /// Side of the square workspace; `None` fixes the radius to 1 instead.
    pub workspace_width: Option<f64>,
    /// Discs of several sizes: `(radius, share of the objects)` for each
    /// size (shares need not sum to one); empty for discs of one size. The
    /// radii are taken as given without a workspace width, and scaled
    /// together to meet the density with one. Objects `0, 1, ...` take the
    /// sizes in this order, each size as many objects as its share gives
    /// (largest remainders).
    pub sizes: Vec<(f64, f64)>,
    /// Objects of any shape: `(outline, share of the objects)` for each
    /// shape, empty for discs (and then `sizes` applies; the two do not
    /// mix). The outlines are taken as given without a workspace width, and
    /// scaled together to meet the density with one; the density counts
    /// their true areas. Objects `0, 1, ...` take the shapes in this order
    /// as for `sizes`; each start and goal angle is drawn uniformly (a
    /// disc's is 0).
    pub shapes: Vec<(Shape, f64)>,
}

/// Why no instance was generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GenerateError {
    /// The parameters are out of range.
    #[error("{0}")]
    BadSpec(String),
    /// Random placement kept failing: the density is too high to reach this way.
    #[error(
        "density {density} cannot be reached with {objects} objects: no room for object {object} of the {arrangement} arrangement after {attempts} restarts"
    )]
    TooDense {
        /// The density asked for.
        density: f64,
        /// Number of objects.
        objects: usize,
        /// The object that could not be placed.
        object: usize,
        /// "start" or "goal".
        arrangement: &'static str,
        /// Restarts tried.
        attempts: usize,
    },
    /// No instance of the requested kind was found.
    #[error("no {kind} instance found in {tries} tries from seed {seed}")]
    KindNotFound {
        /// The kind asked for.
        kind: &'static str,
        /// Instances generated and classified.
        tries: usize,
        /// The first seed.
        seed: u64,
    },
}

/// Restarts of one arrangement before giving up.
const RESTARTS: usize = 100;
/// Samples per disc within one restart.
const SAMPLES_PER_DISC: usize = 2000;

/// Generates a seeded instance: same spec, same instance.
///
/// # Errors
/// [`GenerateError::TooDense`] when random sequential placement cannot reach the density.
///
/// # Examples
/// ```
/// use rearrange::generate::{generate, GenerateSpec};
/// let spec = GenerateSpec {
///     objects: 10, density: 0.2, seed: 7, workspace_width: None,
///     sizes: Vec::new(), shapes: Vec::new(),
/// };
/// let inst = generate(&spec).unwrap();
/// assert_eq!(inst.n(), 10);
/// assert!((inst.density() - 0.2).abs() < 1e-12);
/// assert_eq!(inst, generate(&spec).unwrap());
/// ```
pub fn generate(spec: &GenerateSpec) -> Result<Instance, GenerateError> {
    let n = spec.objects;
    if let Err(e) = crate::planners::options::objects(n as i128) {
        return Err(GenerateError::BadSpec(format!("objects {e}")));
    }
    if !(spec.density > 0.0 && spec.density < 0.9) {
        return Err(GenerateError::BadSpec(format!(
            "density must be in (0, 0.9), got {}",
            spec.density
        )));
    }
    if !spec.shapes.is_empty() {
        return generate_shaped(spec);
    }
    let pi = std::f64::consts::PI;
    let relative = relative_radii(spec)?;
    // The discs' summed area over pi, for discs of relative radius 1 = one each.
    let unit_area: f64 = match &relative {
        Some(rel) => rel.iter().map(|r| r * r).sum(),
        None => n as f64,
    };
    let (width, radius) = match spec.workspace_width {
        Some(w) if w.is_finite() && w > 0.0 => {
            if n == 0 {
                (w, w / 10.0)
            } else {
                (w, (spec.density * w * w / (unit_area * pi)).sqrt())
            }
        }
        Some(w) => {
            return Err(GenerateError::BadSpec(format!(
                "workspace width must be positive, got {w}"
            )));
        }
        None if relative.is_some() && n > 0 => ((unit_area * pi / spec.density).sqrt(), 1.0),
        None => ((n.max(1) as f64 * pi / spec.density).sqrt(), 1.0),
    };
    let radii: Vec<f64> = match &relative {
        Some(rel) => rel.iter().map(|r| r * radius).collect(),
        None => vec![radius; n],
    };
    if !(width.is_finite() && radius.is_finite() && radius > 0.0) {
        return Err(GenerateError::BadSpec(format!(
            "{n} objects at density {:?} give a square of side {width:?} and discs of radius \
             {radius:?}, which floating point cannot hold",
            spec.density
        )));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let starts = place(&mut rng, &radii, width).map_err(|object| GenerateError::TooDense {
        density: spec.density,
        objects: n,
        object,
        arrangement: "start",
        attempts: RESTARTS,
    })?;
    let goals = place(&mut rng, &radii, width).map_err(|object| GenerateError::TooDense {
        density: spec.density,
        objects: n,
        object,
        arrangement: "goal",
        attempts: RESTARTS,
    })?;
    let largest = radii.iter().copied().fold(0.0, f64::max);
    let uniform = radii.iter().all(|&r| r == radii[0]);
    Ok(Instance {
        radius: if uniform && !radii.is_empty() {
            radii[0]
        } else if uniform {
            radius
        } else {
            largest
        },
        radii: if uniform { Vec::new() } else { radii },
        workspace: Workspace::Rect {
            width,
            height: width,
        },
        obstacles: Vec::new(),
        starts,
        goals,
        buffers: Vec::new(),
        shapes: Default::default(),
    })
}

/// The kind of instance `rearrange generate --kind` asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Whatever the seed gives.
    Any,
    /// One that a monotone plan solves.
    Monotone,
    /// One that no monotone plan solves.
    NonMonotone,
}

/// Seeds tried by [`generate_kind`] before giving up on a kind: a kind rarer
/// than one seed in a thousand at these settings is better asked for at
/// another density.
const KIND_TRIES: usize = 1000;

/// The time limit of the monotone decision (DFS_DP) that classifies each try.
const KIND_DECISION_SECONDS: f64 = 60.0;

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 3] = [Kind::Any, Kind::Monotone, Kind::NonMonotone];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Any => "any",
            Kind::Monotone => "monotone",
            Kind::NonMonotone => "non-monotone",
        }
    }

    /// The kind of that name (see [`Kind::name`]).
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Generates from seeds `spec.seed, spec.seed + 1, ...` until DFS_DP
/// classifies the instance as `kind` (within a minute per seed; an undecided
/// one is skipped); returns it with the seed that made it.
///
/// # Errors
/// [`GenerateError::KindNotFound`] after a thousand seeds, or the generation
/// error.
pub fn generate_kind(spec: &GenerateSpec, kind: Kind) -> Result<(Instance, u64), GenerateError> {
    let limits = || crate::planners::Limits::with_time(Some(KIND_DECISION_SECONDS));
    generate_kind_by(spec, kind, KIND_TRIES, |i| {
        crate::planners::monotone_decision(i, &limits())
    })
}

/// [`generate_kind`] with `tries` seeds at most and the monotone decision
/// `is_monotone` (`None` when undecided).
fn generate_kind_by(
    spec: &GenerateSpec,
    kind: Kind,
    tries: usize,
    is_monotone: impl Fn(&Instance) -> Option<bool>,
) -> Result<(Instance, u64), GenerateError> {
    for k in 0..tries.max(1) as u64 {
        let seed = spec.seed.wrapping_add(k);
        let inst = generate(&GenerateSpec {
            seed,
            ..spec.clone()
        })?;
        let wanted = match kind {
            Kind::Any => true,
            Kind::Monotone => is_monotone(&inst) == Some(true),
            Kind::NonMonotone => is_monotone(&inst) == Some(false),
        };
        if wanted {
            return Ok((inst, seed));
        }
    }
    Err(GenerateError::KindNotFound {
        kind: kind.name(),
        tries,
        seed: spec.seed,
    })
}

/// The radius of each object relative to the sizes' scale, when
/// `spec.sizes` asks for several sizes; `None` for discs of one size.
fn relative_radii(spec: &GenerateSpec) -> Result<Option<Vec<f64>>, GenerateError> {
    if spec.sizes.is_empty() {
        return Ok(None);
    }
    if let Some(r) = spec
        .sizes
        .iter()
        .map(|s| s.0)
        .find(|r| !(r.is_finite() && *r > 0.0))
    {
        return Err(GenerateError::BadSpec(format!(
            "every size must be a positive radius, got {r}"
        )));
    }
    let shares: Vec<f64> = spec.sizes.iter().map(|s| s.1).collect();
    let counts = share_counts(&shares, spec.objects)?;
    Ok(Some(
        spec.sizes
            .iter()
            .zip(counts)
            .flat_map(|(&(r, _), c)| std::iter::repeat_n(r, c))
            .collect(),
    ))
}

/// How many of `n` objects each share of a mix gives (largest remainders:
/// the counts sum to `n`); shares are checked finite and not negative.
fn share_counts(shares: &[f64], n: usize) -> Result<Vec<usize>, GenerateError> {
    if let Some(share) = shares.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
        return Err(GenerateError::BadSpec(format!(
            "every share of the mix must be a number at least 0, got {share}"
        )));
    }
    let total: f64 = shares.iter().sum();
    if total <= 0.0 {
        return Err(GenerateError::BadSpec("the mix's shares sum to 0".into()));
    }
    if !total.is_finite() {
        return Err(GenerateError::BadSpec(format!(
            "the mix's shares sum to {total}, which floating point cannot divide"
        )));
    }
    let exact: Vec<f64> = shares.iter().map(|s| s / total * n as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|e| e.floor() as usize).collect();
    let mut order: Vec<usize> = (0..exact.len()).collect();
    let rest = |k: usize| exact[k] - exact[k].floor();
    order.sort_by(|&a, &b| rest(b).total_cmp(&rest(a)));
    let mut left = n.saturating_sub(counts.iter().sum::<usize>());
    for &k in order.iter().cycle() {
        if left == 0 {
            break;
        }
        counts[k] += 1;
        left -= 1;
    }
    Ok(counts)
}

/// [`generate`] for objects of any shape (`spec.shapes` not empty).
fn generate_shaped(spec: &GenerateSpec) -> Result<Instance, GenerateError> {
    let n = spec.objects;
    if !spec.sizes.is_empty() {
        return Err(GenerateError::BadSpec(
            "give either sizes of discs or shapes, not both".into(),
        ));
    }
    for (k, (shape, _)) in spec.shapes.iter().enumerate() {
        if let Err(e) = crate::instance::validate::check_shape(k, shape) {
            let defect = e
                .to_string()
                .replacen(&format!("the shape of object {k}"), "", 1);
            return Err(GenerateError::BadSpec(format!(
                "shape {k} of the mix{defect}"
            )));
        }
    }
    let shares: Vec<f64> = spec.shapes.iter().map(|s| s.1).collect();
    let counts = share_counts(&shares, n)?;
    let given: Vec<&Shape> = spec
        .shapes
        .iter()
        .zip(counts)
        .flat_map(|((shape, _), c)| std::iter::repeat_n(shape, c))
        .collect();
    let area: f64 = given.iter().map(|s| s.area()).sum();
    let (width, scale) = match spec.workspace_width {
        Some(w) if w.is_finite() && w > 0.0 => {
            if n == 0 {
                (w, 1.0)
            } else {
                (w, (spec.density * w * w / area).sqrt())
            }
        }
        Some(w) => {
            return Err(GenerateError::BadSpec(format!(
                "workspace width must be positive, got {w}"
            )));
        }
        None if n == 0 => ((std::f64::consts::PI / spec.density).sqrt(), 1.0),
        None => ((area / spec.density).sqrt(), 1.0),
    };
    let outlines: Vec<Shape> = given.iter().map(|s| s.scaled(scale)).collect();
    if !(width.is_finite() && scale.is_finite() && scale > 0.0)
        || outlines
            .iter()
            .any(|s| !(s.reach().is_finite() && s.area() > 0.0))
    {
        return Err(GenerateError::BadSpec(format!(
            "{n} objects at density {:?} give a square of side {width:?} and shapes scaled by \
             {scale:?}, which floating point cannot hold",
            spec.density
        )));
    }
    let bodies: Vec<Body> = outlines.iter().map(Shape::body).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let too_dense = |object, arrangement| GenerateError::TooDense {
        density: spec.density,
        objects: n,
        object,
        arrangement,
        attempts: RESTARTS,
    };
    let starts = place_bodies(&mut rng, &outlines, &bodies, width)
        .map_err(|object| too_dense(object, "start"))?;
    let goals = place_bodies(&mut rng, &outlines, &bodies, width)
        .map_err(|object| too_dense(object, "goal"))?;
    let shapes = Shapes {
        outlines,
        start_angles: starts.iter().map(|p| p.theta).collect(),
        goal_angles: goals.iter().map(|p| p.theta).collect(),
        buffer_angles: Vec::new(),
    };
    Instance::with_shapes(
        Workspace::Rect {
            width,
            height: width,
        },
        Vec::new(),
        starts.iter().map(|p| p.at).collect(),
        goals.iter().map(|p| p.at).collect(),
        Vec::new(),
        shapes,
    )
    .map_err(|e| GenerateError::BadSpec(format!("the generated instance is refused: {e}")))
}

/// Random sequential placement of the objects `bodies` (of outlines
/// `outlines`) in the square of side `w`, the farthest-reaching first, each
/// at an angle drawn uniformly (0 for a disc) and apart from the others and
/// inside the square by more than the contact tolerance; `Err(i)` when
/// object `i` found no room in any restart.
fn place_bodies(
    rng: &mut ChaCha8Rng,
    outlines: &[Shape],
    bodies: &[Body],
    w: f64,
) -> Result<Vec<Pose>, usize> {
    let n = bodies.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| bodies[b].reach.total_cmp(&bodies[a].reach));
    let mut worst = 0;
    for _ in 0..RESTARTS {
        let mut poses = vec![Pose::default(); n];
        let mut placed: Vec<Vec<crate::geometry::shape::Piece>> = vec![Vec::new(); n];
        let mut done: Vec<usize> = Vec::with_capacity(n);
        let mut ok = true;
        for &i in &order {
            let body = &bodies[i];
            let wall_tol = clearance::body_tolerance(body.reach, 0.0);
            let mut found = false;
            for _ in 0..SAMPLES_PER_DISC {
                let theta = if outlines[i].symmetry().is_some() {
                    rng.random_range(0.0..std::f64::consts::TAU)
                } else {
                    0.0
                };
                // The box of the object turned to `theta` about its
                // reference point, kept inside the square with a margin.
                let at_origin = body.placed(&Pose::new(Point::new(0.0, 0.0), theta));
                let (mut lo, mut hi) = (
                    Point::new(f64::MAX, f64::MAX),
                    Point::new(f64::MIN, f64::MIN),
                );
                for piece in &at_origin {
                    for v in &piece.core {
                        lo = Point::new(lo.x.min(v.x - piece.r), lo.y.min(v.y - piece.r));
                        hi = Point::new(hi.x.max(v.x + piece.r), hi.y.max(v.y + piece.r));
                    }
                }
                let (x0, x1) = (wall_tol - lo.x, w - wall_tol - hi.x);
                let (y0, y1) = (wall_tol - lo.y, w - wall_tol - hi.y);
                if !(x0 <= x1 && y0 <= y1) {
                    continue;
                }
                let at = Point::new(rng.random_range(x0..=x1), rng.random_range(y0..=y1));
                let pose = Pose::new(at, theta);
                let pieces = body.placed(&pose);
                let clear = done.iter().all(|&j| {
                    let other = &bodies[j];
                    if at.dist(poses[j].at) > body.reach + other.reach {
                        return true;
                    }
                    let tol = clearance::body_tolerance(body.reach, other.reach);
                    pieces_gap(&pieces, &placed[j], 2.0 * tol) > tol
                });
                if clear {
                    poses[i] = pose;
                    placed[i] = pieces;
                    done.push(i);
                    found = true;
                    break;
                }
            }
            if !found {
                worst = worst.max(i);
                ok = false;
                break;
            }
        }
        if ok {
            return Ok(poses);
        }
    }
    Err(worst)
}

/// Random sequential placement of non-overlapping discs of radii `radii` in
/// the square of side `w`, the largest first (disc `i` of radius `radii[i]`
/// inside `[r_i, w - r_i]^2`); `Err(i)` when disc `i` found no room in any
/// restart.
fn place(rng: &mut ChaCha8Rng, radii: &[f64], w: f64) -> Result<Vec<Point>, usize> {
    let n = radii.len();
    let mut worst = 0;
    if radii.iter().any(|&r| w <= 2.0 * r) {
        return Err(0);
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]));
    for _ in 0..RESTARTS {
        let mut pts: Vec<Point> = vec![Point::new(0.0, 0.0); n];
        let mut done: Vec<usize> = Vec::with_capacity(n);
        let mut ok = true;
        for &i in &order {
            let r = radii[i];
            let mut placed = false;
            for _ in 0..SAMPLES_PER_DISC {
                let p = Point::new(rng.random_range(r..=w - r), rng.random_range(r..=w - r));
                if done.iter().all(|&j| {
                    let q = pts[j];
                    !discs_overlap(p, r, q, radii[j]) && p.dist(q) > r + radii[j]
                }) {
                    pts[i] = p;
                    done.push(i);
                    placed = true;
                    break;
                }
            }
            if !placed {
                worst = worst.max(i);
                ok = false;
                break;
            }
        }
        if ok {
            return Ok(pts);
        }
    }
    Err(worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_instance_and_valid() {
        let spec = GenerateSpec {
            objects: 30,
            density: 0.3,
            seed: 3,
            workspace_width: Some(1000.0),
            sizes: Vec::new(),
            shapes: Vec::new(),
        };
        let a = generate(&spec).unwrap();
        assert_eq!(a, generate(&spec).unwrap());
        a.validate().unwrap();
        assert!((a.density() - 0.3).abs() < 1e-9);
        let b = generate(&GenerateSpec { seed: 4, ..spec }).unwrap();
        assert_ne!(a, b);
    }

    #[test]
    fn sizes_follow_their_shares_and_the_density_counts_true_areas() {
        let spec = |objects: usize, sizes: Vec<(f64, f64)>| GenerateSpec {
            objects,
            density: 0.25,
            seed: 3,
            workspace_width: None,
            sizes,
            shapes: Vec::new(),
        };
        let inst = generate(&spec(5, vec![(1.0, 0.5), (1.5, 0.5)])).unwrap();
        assert_eq!(inst.radii, vec![1.0, 1.0, 1.0, 1.5, 1.5]);
        assert!((inst.density() - 0.25).abs() < 1e-12);
        inst.validate().unwrap();
        let wide = generate(&GenerateSpec {
            workspace_width: Some(40.0),
            ..spec(6, vec![(1.0, 1.0), (2.0, 2.0)])
        })
        .unwrap();
        assert_eq!(wide.radii[1] * 2.0, wide.radii[5]);
        assert!((wide.density() - 0.25).abs() < 1e-12);
        // No objects: an empty square as without sizes, a valid instance.
        let empty = generate(&spec(0, vec![(1.0, 1.0), (2.0, 1.0)])).unwrap();
        empty.validate().unwrap();
        assert_eq!(empty, generate(&spec(0, Vec::new())).unwrap());
        for bad in [
            vec![(1.0, 0.0), (2.0, 0.0)],
            vec![(1.0, 1.0), (2.0, 1e308), (3.0, 1e308)],
        ] {
            let e = generate(&spec(4, bad)).unwrap_err().to_string();
            assert!(e.contains("the mix's shares sum to"), "{e}");
        }
    }

    #[test]
    fn shapes_follow_their_shares_at_random_angles_and_the_density_counts_true_areas() {
        let mix = vec![
            (Shape::Rectangle([2.0, 1.0]), 2.0),
            (Shape::Disc(1.0), 1.0),
            (Shape::Ellipse([1.5, 0.8]), 1.0),
        ];
        let spec = GenerateSpec {
            objects: 12,
            density: 0.3,
            seed: 5,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: mix.clone(),
        };
        let inst = generate(&spec).unwrap();
        assert_eq!(inst, generate(&spec).unwrap());
        inst.validate().unwrap();
        assert!((inst.density() - 0.3).abs() < 1e-12);
        let sh = &inst.shapes;
        let count = |s: &Shape| sh.outlines.iter().filter(|o| *o == s).count();
        assert_eq!(
            [count(&mix[0].0), count(&mix[1].0), count(&mix[2].0)],
            [6, 3, 3]
        );
        // Objects take the shapes in order; a disc's angle is 0, the others'
        // are drawn (and differ between start and goal).
        assert_eq!(sh.outlines[0], mix[0].0);
        assert_eq!(sh.outlines[11], mix[2].0);
        for i in 0..12 {
            if sh.outlines[i].is_disc() {
                assert_eq!((sh.start_angles[i], sh.goal_angles[i]), (0.0, 0.0));
            } else {
                assert_ne!(sh.start_angles[i], sh.goal_angles[i]);
            }
        }
        // With a width the outlines are scaled together to the density.
        let wide = generate(&GenerateSpec {
            workspace_width: Some(100.0),
            ..spec.clone()
        })
        .unwrap();
        wide.validate().unwrap();
        assert!((wide.density() - 0.3).abs() < 1e-12);
        let (Shape::Rectangle([w, h]), Shape::Disc(r)) =
            (&wide.shapes.outlines[0], &wide.shapes.outlines[6])
        else {
            panic!("the mix's order is kept")
        };
        assert!((w / h - 2.0).abs() < 1e-12 && (w / r - 2.0).abs() < 1e-12);
        // Discs only, given as shapes: discs of those radii.
        let discs = generate(&GenerateSpec {
            shapes: vec![(Shape::Disc(1.0), 1.0), (Shape::Disc(1.5), 1.0)],
            ..spec.clone()
        })
        .unwrap();
        assert!(!discs.is_shaped());
        assert_eq!(discs.radii.iter().filter(|&&r| r == 1.5).count(), 6);
        for (bad, says) in [
            (
                GenerateSpec {
                    sizes: vec![(1.0, 1.0)],
                    ..spec.clone()
                },
                "either sizes of discs or shapes",
            ),
            (
                GenerateSpec {
                    shapes: vec![(Shape::Rectangle([1.0, -1.0]), 1.0)],
                    ..spec.clone()
                },
                "shape 0 of the mix has a size -1",
            ),
            (
                GenerateSpec {
                    shapes: vec![(Shape::Disc(1.0), 0.0)],
                    ..spec.clone()
                },
                "the mix's shares sum to 0",
            ),
            (
                GenerateSpec {
                    density: 0.8,
                    ..spec.clone()
                },
                "density 0.8 cannot be reached",
            ),
        ] {
            let e = generate(&bad).unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn unreachable_density_is_a_clear_error() {
        let spec = GenerateSpec {
            objects: 40,
            density: 0.85,
            seed: 1,
            workspace_width: None,
            sizes: Vec::new(),
            shapes: Vec::new(),
        };
        let e = generate(&spec).unwrap_err().to_string();
        assert!(e.contains("density 0.85 cannot be reached"), "{e}");
    }
}
