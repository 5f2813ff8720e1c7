//! Hand models from URDF: the kinematic tree, forward kinematics and analytic Jacobians,
//! collision with the object and within the hand, finger closing, preshaping and collision
//! removal.
//!
//! A hand pose `T` maps the hand frame (the URDF root link) to the object frame. Joint values
//! `q` are the actuated joints only, in URDF order; `<mimic>` joints follow their leader.
//! A TOML sidecar describes the palm, the fingers, the open configuration and the reference
//! points. Lengths are in metres, angles in radians; everything is in the object frame unless a
//! field says "link frame".
//!
//! ```
//! use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
//! use warpgrasp::geometry::primitives;
//! use warpgrasp::hand::*;
//!
//! let hand = load_hand_description("datasets/hands/dlr_hit2/dlr_hit2.toml")?;
//! let shapes = HandShapes::new(&hand)?;
//! // A cylinder of radius 3 cm across the palm's front, built once per object.
//! let across = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
//! let cylinder = primitives::cylinder(0.03, 0.25, 64)
//!     .transformed(&Isometry3::from_parts(Translation3::new(0.05, 0.0, 0.15), across));
//! let object = ObjectCollider::new(&cylinder)?;
//! let mut kinematics = Kinematics::new(&hand.model);
//! let pose = Isometry3::identity();
//! let free = remove_collisions(&hand, &shapes, &object, &pose, &hand.open, &Push::Free,
//!     &RemovalConfig::default(), &mut kinematics);
//! assert!(free.resolved);
//! let closed = close_fingers(&hand, &shapes, &object, &free.pose, &free.q,
//!     &ClosingConfig::default(), &mut kinematics);
//! assert!(closed.contacts.len() >= 5);
//! # Ok::<(), warpgrasp::Error>(())
//! ```

mod anatomy;
mod approach;
mod closing;
mod collision;
mod description;
mod kinematics;
mod model;
mod preshape;
mod removal;
mod roles;
mod self_check;

pub use anatomy::{Finger, Hand, ReferencePoint};
pub use approach::{Approach, ApproachConfig, approach_to_contact};
pub use closing::{Closing, ClosingConfig, HandContact, close_fingers};
pub use collision::{
    Exactness, HULL_TOLERANCE, HandShapes, LinkShape, ObjectCollider, PROBE_ACCURACY, Penetration,
    Probe, SurfaceContact, SurfacePoint, collides, deepest_self_penetration, link_clearance,
    link_distance, link_meshes, link_pair_distance, object_penetrations, self_penetrations,
    surface_contact,
};
pub use description::load_hand_description;
pub use kinematics::{Kinematics, direction_jacobian, point_jacobian};
pub use model::{CollisionGeometry, CollisionShape, HandJoint, HandModel, JointKind, load_hand};
pub use preshape::preshape_fingers;
pub use removal::{Push, Removal, RemovalConfig, remove_collisions};
pub use roles::{Role, RoleLink, Segment, UnknownSegment};
pub use self_check::{SelfCollision, self_collisions};
