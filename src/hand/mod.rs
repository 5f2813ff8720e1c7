//! Hand models from URDF: the kinematic tree, forward kinematics and analytic Jacobians.
//!
//! A hand pose `T` maps the hand frame (the URDF root link) to the object frame. Joint values
//! `q` are the actuated joints only, in URDF order; `<mimic>` joints follow their leader.
//! A TOML sidecar describes the palm, the fingers, the open configuration and the reference
//! points. Collision, finger closing and collision removal (the rest of the hand issue) are not
//! here yet.

mod description;
mod kinematics;
mod model;

pub use description::{Finger, Hand, ReferencePoint, load_hand_description};
pub use kinematics::{Kinematics, point_jacobian};
pub use model::{CollisionGeometry, CollisionShape, HandJoint, HandModel, JointKind, load_hand};
