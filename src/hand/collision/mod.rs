//! Collision between the hand and the object and within the hand, with parry3d-f64 (the only
//! module that uses parry). The object is an oriented triangle mesh whose BVH is built once and
//! shared read-only; the hand's links are convex shapes (URDF primitives, meshes as their convex
//! hulls, simplified to within [`HULL_TOLERANCE`]) placed by [`Kinematics`](super::Kinematics).

mod capsule;
mod contact;
mod convert;
mod grid;
mod hull;
mod lazy_grid;
mod mesh_contact;
mod meshes;
mod object;
mod penetration;
mod projection;
mod shapes;

pub use contact::{SurfaceContact, surface_contact};
pub use hull::HULL_TOLERANCE;
pub use meshes::link_meshes;
pub use object::{ObjectCollider, SurfacePoint};
pub use penetration::{
    Exactness, Penetration, collides, deepest_self_penetration, link_clearance, link_distance,
    link_pair_distance, object_penetrations, self_penetrations,
};
pub use shapes::{HandShapes, LinkShape, PROBE_ACCURACY, Probe};

/// The committed DLR/HIT hand II and its collision shapes, for the unit tests here.
#[cfg(test)]
fn dlr_hand() -> (crate::hand::Hand, HandShapes) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets/hands/dlr_hit2/dlr_hit2.toml");
    let hand = crate::hand::load_hand_description(path).expect("the committed hand loads");
    let shapes = HandShapes::new(&hand).expect("its shapes build");
    (hand, shapes)
}
