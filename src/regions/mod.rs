//! Region decomposition (the paper's Alg. 1) and the region graph (Sec. IV);
//! walks with forbidden positions; turning a walk into an exact polyline.

mod adjacency;
mod decompose;
mod graph;
mod parts;
mod path;
mod space;
#[cfg(test)]
pub(crate) mod testing;
#[cfg(test)]
mod tests;
mod walks;

pub use graph::RegionGraph;
pub use space::RegionSettings;

pub(crate) use decompose::Interrupt;
pub(crate) use graph::RegionId;
pub(crate) use parts::Parts;
pub(crate) use path::{RealizeError, realize, realize_in, realize_trying};
pub(crate) use space::{Bound, Space, layers, position_radii};
