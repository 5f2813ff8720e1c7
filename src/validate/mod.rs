//! Physics validation of grasps with rapier: the object as a free rigid body (its triangle mesh,
//! simplified within a tolerance for the contacts) held by an actuated hand (a multibody per finger on the fixed palm, joints
//! driven by position motors with bounded torques past the grasp), squeezed, then pulled by its
//! weight along each of the six axis directions of the hand frame in turn, as the large grasp
//! datasets test theirs in a simulator (DexGraspNet in Isaac Gym, BODex in MuJoCo). A grasp
//! passes when the object stays within `max_displacement` and `max_rotation` of where it was in
//! every direction.
//!
//! rapier is used only in `simulate.rs` (and its parry in `contact_mesh.rs`, to measure a
//! simplification); it takes the hand's parry shapes as they are (rapier 0.36 is built on the
//! same parry). meshopt is used only in `contact_mesh.rs`.

mod config;
mod contact_mesh;
mod grasp;
mod simulate;
mod squeeze;

pub use config::{FIXED_LOAD_MASS, Squeeze, ValidateConfig};
pub use contact_mesh::{contact_mesh, deviation};
pub use grasp::{Validation, validate_grasp};
pub use simulate::{Drive, Motion, Outcome, SimObject, simulate};
