//! Proofs that no plan exists at all, cheap enough to run before any planner.
//!
//! - **Locked objects** ([`locked`]): discs packed so tightly against each
//!   other, the walls and the obstacles that they never leave their starts.
//!   A locked object away from its goal, or a goal that overlaps a locked
//!   object's start, proves that no plan exists.
//! - **Reach**: an object whose start and goal lie in different connected parts
//!   of the free space left by the workspace, the obstacles and the locked
//!   objects. The free space is taken on the outer side ([`Bound::Outer`]),
//!   which contains the true one, so parts it keeps apart are really apart;
//!   no other disc can join them.
//!
//! Each proof names the objects that make the instance impossible.

mod locked;

use crate::geometry::Point;
use crate::geometry::overlay::shape_contains;
use crate::instance::{Instance, Workspace};
use crate::planners::Limits;
use crate::regions::{Bound, RegionSettings};
pub(crate) use locked::{Locked, locked};

/// A proof that an instance has no plan.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Infeasible {
    /// The proof in words, naming the objects.
    pub reason: String,
    /// The objects that make the instance impossible (ascending).
    pub culprits: Vec<usize>,
}

/// Why `inst` has no plan at all, when one of the proofs above finds it
/// (`Some(None)`: none does); `None` when `limits` stop the proofs first.
pub(crate) fn find(
    inst: &Instance,
    settings: &RegionSettings,
    limits: &Limits,
) -> Option<Option<Infeasible>> {
    // The proofs rest on the outer decomposition and the discs' contact
    // geometry, which objects of other shapes do not have yet.
    if inst.is_shaped() {
        return Some(None);
    }
    let held = locked(inst, limits)?;
    if let Some(proof) = locked_away(inst, &held) {
        return Some(Some(proof));
    }
    let proof = unreachable(inst, settings);
    (!limits.expired()).then_some(proof)
}

/// "a, b and c" for object ids.
fn list(ids: &[usize]) -> String {
    let words: Vec<String> = ids.iter().map(|i| i.to_string()).collect();
    match words.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// "object 3", "objects 1, 4 and 7"; past [`LISTED`] ids, the first of them
/// and how many more.
fn objects(ids: &[usize]) -> String {
    const LISTED: usize = 12;
    let noun = if ids.len() == 1 { "object" } else { "objects" };
    if ids.len() > LISTED {
        let head: Vec<String> = ids[..LISTED].iter().map(|i| i.to_string()).collect();
        format!("{} {noun} ({}, ...)", ids.len(), head.join(", "))
    } else {
        format!("{noun} {}", list(ids))
    }
}

/// A locked object away from its goal.
fn locked_away(inst: &Instance, held: &Locked) -> Option<Infeasible> {
    if held.objects.is_empty() {
        return None;
    }
    let away: Vec<usize> = held
        .objects
        .iter()
        .zip(&held.reach)
        .filter(|&(&o, &reach)| inst.starts[o].dist(inst.goals[o]) > reach)
        .map(|(&o, _)| o)
        .collect();
    let packed = format!(
        "{} {} packed against {} and the walls so tightly that none can leave its \
         start (a rattle of at most {:.1e} radii)",
        objects(&held.objects),
        if held.objects.len() == 1 { "is" } else { "are" },
        if held.objects.len() == 1 {
            "its neighbours"
        } else {
            "each other"
        },
        locked::RATTLE * std::f64::consts::SQRT_2
    );
    if away.is_empty() {
        return None;
    }
    Some(Infeasible {
        reason: format!(
            "{packed}; {} must reach {} elsewhere",
            objects(&away),
            if away.len() == 1 { "a goal" } else { "goals" }
        ),
        culprits: away,
    })
}

/// An object whose start and goal the walls and obstacles keep apart.
fn unreachable(inst: &Instance, settings: &RegionSettings) -> Option<Infeasible> {
    if inst.obstacles.is_empty() && matches!(inst.workspace, Workspace::Rect { .. }) {
        return None;
    }
    // The free space alone is cheap even with many sides: take the finest
    // level of the proofs.
    let segments = *settings.proof_levels().last().expect("at least one level");
    let settings = RegionSettings {
        segments,
        ..*settings
    };
    // The free space of each size of disc: a smaller disc passes where a
    // larger one cannot.
    let spaces = crate::regions::layers(inst, &[], &[], settings, Bound::Outer);
    let part = |i: usize, p: Point| {
        let space = spaces
            .iter()
            .find(|s| s.radius == inst.radius_of(i))
            .expect("a layer per radius");
        let ip = space.grid.to_int(p);
        space.free.iter().position(|s| shape_contains(s, ip))
    };
    let i = inst
        .moving()
        .into_iter()
        .find(|&i| part(i, inst.starts[i]) != part(i, inst.goals[i]))?;
    Some(Infeasible {
        reason: format!(
            "object {i}: its start and its goal lie in parts of the free space that \
             the workspace and obstacles keep apart"
        ),
        culprits: vec![i],
    })
}
