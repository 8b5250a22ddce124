//! What a user gives by number (time limit, node budget, threads, objects to
//! generate, instances per benchmark cell), and the error of an unknown
//! planner name ([`super::by_name`]), checked once here for every front end:
//! the command line and the Python package show the same messages.

/// Most worker threads a benchmark may ask for: far more than any machine
/// this runs on has cores, few enough that the threads can always start.
pub const MAX_THREADS: usize = 1024;

/// Most objects the generator places: random sequential placement takes
/// quadratic time, and a larger table is better loaded from a file (files
/// have no cap).
pub const MAX_GENERATED_OBJECTS: usize = 10_000;

/// Most instances per benchmark cell.
pub const MAX_INSTANCES: usize = 10_000;

/// A setting that cannot be used, with what was given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionError {
    /// No planner has this name.
    #[error("unknown planner {name:?}; known: {known}")]
    UnknownPlanner {
        /// The name given.
        name: String,
        /// The registered names, comma-separated.
        known: String,
    },
    /// A time limit that is negative or not a number.
    #[error("must be a finite, non-negative number of seconds, got {0}")]
    TimeLimit(f64),
    /// A node budget below one (with what was given, here and below).
    #[error("must be a whole number of at least 1, got {0}")]
    NodeBudget(String),
    /// A thread count that cannot start.
    #[error("must be a whole number from 0 (all cores) to {MAX_THREADS}, got {0}")]
    Threads(String),
    /// More objects than the generator places, or fewer than none.
    #[error("must be a whole number from 0 to {MAX_GENERATED_OBJECTS}, got {0}")]
    Objects(String),
    /// More instances per cell than a benchmark runs, or fewer than none.
    #[error("must be a whole number from 0 to {MAX_INSTANCES}, got {0}")]
    Instances(String),
    /// Shares of the objects for sizes of discs or shapes, not one per size
    /// or shape.
    #[error("gives {shares} shares for {sizes} sizes or shapes: one share per size or shape")]
    Mix {
        /// Shares given.
        shares: usize,
        /// Sizes or shapes given.
        sizes: usize,
    },
    /// A shape that cannot be read (see [`shape`]).
    #[error("cannot read the shape {given:?}: {why}")]
    Shape {
        /// The text given.
        given: String,
        /// What is wrong with it.
        why: String,
    },
}

/// An object's outline as the generator's `--shapes` writes it:
/// `disc:R`, `ellipse:AxB` (semi-axes), `rect:WxH` (or `rectangle:WxH`,
/// sides) or `polygon:X:Y/X:Y/...` (vertices in order, at least three),
/// every number finite and every size positive.
///
/// # Errors
/// [`OptionError::Shape`], naming what is wrong.
///
/// # Examples
/// ```
/// use rearrange::geometry::shape::Shape;
/// use rearrange::planners::options::shape;
/// assert_eq!(shape("rect:2x1").unwrap(), Shape::Rectangle([2.0, 1.0]));
/// assert_eq!(shape("disc:1.5").unwrap(), Shape::Disc(1.5));
/// assert!(shape("star:5").is_err());
/// ```
pub fn shape(text: &str) -> Result<crate::geometry::shape::Shape, OptionError> {
    use crate::geometry::shape::Shape;
    let fail = |why: &str| OptionError::Shape {
        given: text.into(),
        why: why.into(),
    };
    let number = |t: &str| -> Result<f64, OptionError> {
        match t.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(fail(&format!("{t:?} is not a finite number"))),
        }
    };
    let positive = |t: &str| -> Result<f64, OptionError> {
        let x = number(t)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(fail(&format!("sizes must be positive, got {x}")))
        }
    };
    let pair = |t: &str| -> Result<[f64; 2], OptionError> {
        match t.split_once(['x', 'X']) {
            Some((a, b)) => Ok([positive(a)?, positive(b)?]),
            None => Err(fail("give two sizes as AxB")),
        }
    };
    let Some((kind, rest)) = text.trim().split_once(':') else {
        return Err(fail(
            "write disc:R, ellipse:AxB, rect:WxH or polygon:X:Y/X:Y/...",
        ));
    };
    let shape = match kind {
        "disc" => Shape::Disc(positive(rest)?),
        "ellipse" => Shape::Ellipse(pair(rest)?),
        "rect" | "rectangle" => Shape::Rectangle(pair(rest)?),
        "polygon" => {
            let mut ring = Vec::new();
            for vertex in rest.split('/') {
                let Some((x, y)) = vertex.split_once(':') else {
                    return Err(fail(&format!("vertex {vertex:?} is not X:Y")));
                };
                ring.push(crate::geometry::Point::new(number(x)?, number(y)?));
            }
            let polygon = Shape::Polygon(ring);
            if let Err(e) = crate::instance::validate::check_shape(0, &polygon) {
                let why = e.to_string().replacen("the shape of object 0 ", "", 1);
                return Err(fail(&why));
            }
            polygon
        }
        other => {
            return Err(fail(&format!(
                "unknown kind {other:?}; known: disc, ellipse, rect, polygon"
            )));
        }
    };
    Ok(shape)
}

/// The sizes of discs (or the shapes) with their shares of the objects, as
/// the generator takes them: `shares` empty means equal shares.
///
/// # Errors
/// [`OptionError::Mix`] when `shares` is neither empty nor one per size.
pub fn size_mix<T: Clone>(sizes: &[T], shares: &[f64]) -> Result<Vec<(T, f64)>, OptionError> {
    if shares.is_empty() {
        return Ok(sizes.iter().map(|r| (r.clone(), 1.0)).collect());
    }
    if shares.len() != sizes.len() {
        return Err(OptionError::Mix {
            shares: shares.len(),
            sizes: sizes.len(),
        });
    }
    Ok(sizes.iter().cloned().zip(shares.iter().copied()).collect())
}

/// [`size_mix`] for the generator's two lists: the shares go with the
/// shapes when there are any, else with the sizes (the generator refuses
/// both at once).
///
/// # Errors
/// [`OptionError::Mix`] as for [`size_mix`].
#[allow(clippy::type_complexity)]
pub fn object_mix(
    sizes: &[f64],
    shapes: &[crate::geometry::shape::Shape],
    shares: &[f64],
) -> Result<(Vec<(f64, f64)>, Vec<(crate::geometry::shape::Shape, f64)>), OptionError> {
    let (of_sizes, of_shapes) = if shapes.is_empty() {
        (shares, &[][..])
    } else {
        (&[][..], shares)
    };
    Ok((size_mix(sizes, of_sizes)?, size_mix(shapes, of_shapes)?))
}

/// A time limit in seconds: finite and not negative. (A limit too large for
/// the clock is accepted and means no deadline, see
/// [`Limits::with_time`](super::Limits::with_time).)
///
/// # Errors
/// [`OptionError::TimeLimit`].
pub fn time_limit(seconds: f64) -> Result<f64, OptionError> {
    if seconds.is_finite() && seconds >= 0.0 {
        Ok(seconds)
    } else {
        Err(OptionError::TimeLimit(seconds))
    }
}

/// A node budget: at least one node.
///
/// # Errors
/// [`OptionError::NodeBudget`].
pub fn node_budget(nodes: i128) -> Result<u64, OptionError> {
    u64::try_from(nodes)
        .ok()
        .filter(|&n| n >= 1)
        .ok_or_else(|| OptionError::NodeBudget(nodes.to_string()))
}

/// A number of worker threads: 0 (all cores) to [`MAX_THREADS`].
///
/// # Errors
/// [`OptionError::Threads`].
pub fn threads(threads: i128) -> Result<usize, OptionError> {
    usize::try_from(threads)
        .ok()
        .filter(|&t| t <= MAX_THREADS)
        .ok_or_else(|| OptionError::Threads(threads.to_string()))
}

/// A number of objects to generate: 0 to [`MAX_GENERATED_OBJECTS`].
///
/// # Errors
/// [`OptionError::Objects`].
pub fn objects(objects: i128) -> Result<usize, OptionError> {
    usize::try_from(objects)
        .ok()
        .filter(|&n| n <= MAX_GENERATED_OBJECTS)
        .ok_or_else(|| OptionError::Objects(objects.to_string()))
}

/// A number of instances per benchmark cell: 0 to [`MAX_INSTANCES`].
///
/// # Errors
/// [`OptionError::Instances`].
pub fn instances(instances: i128) -> Result<usize, OptionError> {
    usize::try_from(instances)
        .ok()
        .filter(|&k| k <= MAX_INSTANCES)
        .ok_or_else(|| OptionError::Instances(instances.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::Shape;

    #[test]
    fn settings_out_of_range_are_named_with_what_was_given() {
        assert!(super::super::by_name("lazy").is_ok());
        let e = super::super::by_name("lazzy").err().unwrap().to_string();
        assert!(
            e.starts_with("unknown planner \"lazzy\"; known: lazy, "),
            "{e}"
        );
        assert_eq!(time_limit(1e20), Ok(1e20));
        assert!(time_limit(f64::NAN).is_err() && time_limit(-1.0).is_err());
        assert_eq!(node_budget(1), Ok(1));
        assert_eq!(node_budget(0), Err(OptionError::NodeBudget("0".into())));
        assert_eq!(objects(10_000), Ok(10_000));
        assert!(objects(10_001).is_err() && objects(-1).is_err());
        assert!(instances(10_001).is_err());
        assert_eq!(size_mix(&[1.0, 2.0], &[]), Ok(vec![(1.0, 1.0), (2.0, 1.0)]));
        assert_eq!(
            size_mix(&[1.0, 2.0], &[1.0]).unwrap_err().to_string(),
            "gives 1 shares for 2 sizes or shapes: one share per size or shape"
        );
        assert_eq!(shape("ellipse:1.5x0.8"), Ok(Shape::Ellipse([1.5, 0.8])));
        assert_eq!(
            shape("polygon:0:0/2:0/0:1"),
            Ok(Shape::Polygon(vec![
                crate::geometry::Point::new(0.0, 0.0),
                crate::geometry::Point::new(2.0, 0.0),
                crate::geometry::Point::new(0.0, 1.0),
            ]))
        );
        for (bad, says) in [
            ("rect:2", "give two sizes as AxB"),
            ("disc:-1", "sizes must be positive"),
            ("disc:inf", "is not a finite number"),
            ("polygon:0:0/1:0", "fewer than three distinct vertices"),
            ("polygon:0:0/1", "is not X:Y"),
            ("box", "write disc:R"),
        ] {
            let e = shape(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
        assert_eq!(threads(0), Ok(0));
        assert_eq!(
            threads(100_000_000),
            Err(OptionError::Threads("100000000".into()))
        );
        assert_eq!(
            threads(-1).unwrap_err().to_string(),
            "must be a whole number from 0 (all cores) to 1024, got -1"
        );
    }
}
