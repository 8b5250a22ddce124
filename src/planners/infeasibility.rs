//! Proofs that no plan exists at all, cheap enough to run before any planner.
//!
//! Today's proof: an object whose start and goal lie in different connected
//! parts of the free space left by the workspace and the obstacles alone. The
//! free space is taken on the outer side ([`Bound::Outer`]), which contains the
//! true one, so parts it keeps apart are really apart; no other disc can join
//! them. A rectangle with no obstacle has one part.

use super::monotone;
use crate::geometry::Point;
use crate::geometry::overlay::shape_contains;
use crate::instance::{Instance, Workspace};
use crate::regions::{Bound, RegionSettings, Space};

/// Why `inst` has no plan at all, when the proof above finds it.
pub(crate) fn find(inst: &Instance, settings: &RegionSettings) -> Option<String> {
    if inst.obstacles.is_empty() && matches!(inst.workspace, Workspace::Rect { .. }) {
        return None;
    }
    // The free space alone is cheap even with many sides: take the finest
    // level of the proofs.
    let segments = *monotone::proof::levels(settings)
        .last()
        .expect("at least one level");
    let settings = RegionSettings {
        segments,
        ..*settings
    };
    let space = Space::bounded(inst, &[], settings, Bound::Outer);
    let part = |p: Point| {
        let ip = space.grid.to_int(p);
        space.free.iter().position(|s| shape_contains(s, ip))
    };
    (0..inst.n())
        .filter(|&i| inst.starts[i] != inst.goals[i])
        .find(|&i| part(inst.starts[i]) != part(inst.goals[i]))
        .map(|i| {
            format!(
                "object {i}: its start and its goal lie in parts of the free space that \
                 the workspace and obstacles keep apart"
            )
        })
}
