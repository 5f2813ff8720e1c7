//! Physics validation of grasps with rapier: the object as a free rigid body held by the hand's
//! links (kinematic bodies), squeezed, then pulled by a constant acceleration along each of the
//! six axis directions of the hand frame in turn, as the large grasp datasets test theirs in a
//! simulator (DexGraspNet in Isaac Gym, BODex in MuJoCo). A grasp passes when the object stays
//! within `max_displacement` and `max_rotation` of where it was in every direction.
//!
//! rapier is used only in `simulate.rs`; it takes the hand's parry shapes as they are (rapier
//! 0.36 is built on the same parry).

mod config;
mod grasp;
mod simulate;

pub use config::ValidateConfig;
pub use grasp::{Validation, squeezed, validate_grasp};
pub use simulate::{Motion, SimObject, simulate};
