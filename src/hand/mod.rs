//! Hand models from URDF: the kinematic tree, forward kinematics and analytic Jacobians.
//!
//! A hand pose `T` maps the hand frame (the URDF root link) to the object frame. Joint values
//! `q` are the actuated joints only, in URDF order; `<mimic>` joints follow their leader.
//! Collision, finger closing and collision removal (the rest of the hand issue) are not here yet.

mod kinematics;
mod model;

pub use kinematics::{Kinematics, point_jacobian};
pub use model::{HandJoint, HandModel, JointKind, load_hand};
