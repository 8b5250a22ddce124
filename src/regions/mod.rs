//! Region decomposition (the paper's Alg. 1) and the region graph (Sec. IV);
//! walks with forbidden positions; turning a walk into an exact polyline.

mod adjacency;
mod bodies;
mod decompose;
mod graph;
mod interior;
mod parts;
mod path;
mod route;
mod shaped;
mod space;
#[cfg(test)]
pub(crate) mod testing;
#[cfg(test)]
mod tests;
mod turns;
mod walks;

pub use graph::RegionGraph;
pub use space::RegionSettings;

pub(crate) use bodies::BODY_SAFETY;
pub(crate) use decompose::Interrupt;
pub(crate) use graph::RegionId;
pub(crate) use parts::Parts;
pub(crate) use path::{RealizeError, realize, realize_in, realize_trying};
pub(crate) use route::{Route, realize_bodies, route_sweep};
pub(crate) use shaped::{Kind, body_positions, graph_of_bodies};
pub(crate) use space::{Bound, Space, layers, position_radii};
pub(crate) use walks::SparseInterference;
