//! What the tests of the region geometry build by hand: one layer for the
//! instance's radius, on either side of the true geometry, and its graph.

use super::RegionGraph;
use super::decompose::Interrupt;
use super::space::{Bound, RegionSettings, Space, position_radii};
use crate::geometry::Point;
use crate::instance::Instance;

/// The conservative geometry of the instance's positions, for a moving disc
/// of the instance's [`Instance::radius`].
pub(crate) fn space(inst: &Instance, settings: RegionSettings) -> Space {
    space_with_positions(inst, &inst.positions(), settings)
}

/// [`space`] for an explicit list of position centres (the instance's own
/// followed by planner-chosen buffers), every buffer a disc of the smallest
/// object's radius (see [`position_radii`]).
pub(crate) fn space_with_positions(
    inst: &Instance,
    centres: &[Point],
    settings: RegionSettings,
) -> Space {
    bounded_space(inst, centres, settings, Bound::Inner)
}

/// The geometry on the given side of the true one: [`Bound::Inner`] is
/// [`space_with_positions`]; [`Bound::Outer`] uses polygons inscribed in the
/// discs and a free space that contains the true one, and the positions'
/// centres as their anchors.
pub(crate) fn bounded_space(
    inst: &Instance,
    centres: &[Point],
    settings: RegionSettings,
    bound: Bound,
) -> Space {
    let radii = position_radii(inst, centres.len());
    Space::layer(inst, centres, &radii, inst.radius, settings, bound)
}

/// The region graph of a prepared [`Space`]; `None` when interrupted.
pub(crate) fn graph_of(space: &Space, interrupt: &dyn Interrupt) -> Option<RegionGraph> {
    RegionGraph::build_layers(vec![space.clone()], interrupt)
}

/// [`RegionGraph::build_by_splits`] on a prepared [`Space`].
pub(crate) fn graph_by_splits(space: &Space) -> RegionGraph {
    RegionGraph::by_splits_layers(vec![space.clone()])
}
