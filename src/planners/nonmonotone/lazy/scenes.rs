//! Scenes shared by the unit tests of `lazy`'s parts.

use crate::instance::Instance;
use crate::regions::{RegionGraph, RegionSettings};

/// A corridor one disc wide with a pocket above its middle; objects 0 and 1
/// swap the ends, and the instance's one buffer lies in the pocket.
/// Positions: starts 0, 1; goals 2, 3; the buffer 4. Object 1 must wait in the
/// pocket while object 0 passes.
pub(super) fn pocket_corridor() -> (Instance, RegionGraph) {
    let ring = [
        [0.0, 0.0],
        [14.0, 0.0],
        [14.0, 2.2],
        [8.2, 2.2],
        [8.2, 5.0],
        [6.0, 5.0],
        [6.0, 2.2],
        [0.0, 2.2],
    ];
    let inst = Instance::from_json(
        &serde_json::json!({
            "radius": 1.0, "workspace": {"polygon": ring},
            "starts": [[1.1, 1.1], [12.9, 1.1]], "goals": [[12.9, 1.1], [1.1, 1.1]],
            "buffers": [[7.1, 3.9]]})
        .to_string(),
    )
    .unwrap();
    let g = RegionGraph::build(&inst, RegionSettings::default());
    (inst, g)
}
