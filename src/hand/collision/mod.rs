//! Collision between the hand and the object and within the hand, with parry3d-f64 (the only
//! module that uses parry). The object is an oriented triangle mesh whose BVH is built once and
//! shared read-only; the hand's links are convex shapes (URDF primitives, meshes as their convex
//! hulls) placed by [`Kinematics`](super::Kinematics).

mod capsule;
mod contact;
mod convert;
mod grid;
mod lazy_grid;
mod mesh_contact;
mod meshes;
mod object;
mod penetration;
mod shapes;

pub use contact::{SurfaceContact, surface_contact};
pub use meshes::link_meshes;
pub use object::{ObjectCollider, SurfacePoint};
pub use penetration::{
    Exactness, Penetration, link_clearance, link_distance, object_penetrations, self_penetrations,
};
pub use shapes::{HandShapes, LinkShape, PROBE_ACCURACY, Probe};
