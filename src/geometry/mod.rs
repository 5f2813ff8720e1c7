//! Surface geometry: triangle meshes, their mass properties and topology, surflets sampled from
//! them, and nearest-neighbour search over surflet clouds.
//!
//! Everything here lives in the object frame of the mesh as loaded, in metres.

mod bounds;
mod cloud;
mod mass;
mod mesh;
mod nearest;
mod normal_bins;
mod orient;
pub mod primitives;
mod sampling;
mod soup;
mod surflet;
mod topology;
mod triangle;

pub use bounds::Aabb;
pub use cloud::{Neighbour, SurfletCloud};
pub use mass::{MassModel, MassProperties};
pub use mesh::{Mesh, MeshRepairs, RawMesh};
pub use nearest::{k_nearest_surflets_brute_force, nearest_surflet_brute_force};
pub use sampling::{SampleOrigin, SampleSize, SamplingConfig, SurfaceSamples, sample_surface};
pub use surflet::{
    PAPER_DENSITY, PAPER_PATCH_POINTS, PAPER_PATCH_RADIUS, Surflet, surflet_distance,
};
pub use topology::Topology;
pub use triangle::closest_point_on_triangle;
