//! The six-direction test of one grasp: the actuated hand squeezes, then the object's weight
//! pulls it along each axis of the hand frame in turn; it passes if the object stays with the
//! hand in every direction.

use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

use super::config::ValidateConfig;
use super::simulate::{Drive, Motion, SimObject, simulate};
use super::squeeze::squeeze_targets;
use crate::hand::{Exactness, Hand, HandShapes, Kinematics, ObjectCollider, object_penetrations};

/// The outcome of validating one grasp. A grasp that starts too deep in the object has no
/// directions and NaN motions (null in the database).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    /// The object stayed in every direction.
    pub pass: bool,
    /// Per direction (hand frame +x, -x, +y, -y, +z, -z): whether it stayed, and how far it
    /// moved (m) and turned (rad). It ends at the first direction that takes the object past
    /// the stop bounds (`stop_displacement`, `stop_rotation`): the grasp fails at every
    /// threshold below them, and the later directions are not simulated.
    pub directions: Vec<(bool, f64, f64)>,
    /// The largest displacement over the squeeze and the directions (m).
    pub max_displacement: f64,
    /// The largest rotation over the squeeze and the directions (rad).
    pub max_rotation: f64,
    /// How far the squeeze alone moved the object from the grasp (m); the directions' motions
    /// are measured from where it left the object. A pass needs it within the bounds too.
    pub squeeze_displacement: f64,
    /// How far the squeeze alone turned the object (rad).
    pub squeeze_rotation: f64,
    /// The deepest penetration of a hand shape into the object at the grasp, before the
    /// squeeze (m; 0 when none).
    pub penetration: f64,
}

/// Validates the grasp (`pose`: hand frame to object frame, `q`: closed joints) on `object`
/// (its simulation body) and `collider` (for the start penetration): a grasp that starts more
/// than `config.max_penetration` inside the object fails unsimulated; else the hand squeezes
/// (the motors' targets past the grasp by `config.squeeze`) and the object's weight times
/// `config.load_factor` (or of `config.load_mass`, if set) pulls it along each axis of the hand
/// frame in turn.
pub fn validate_grasp(
    hand: &Hand,
    shapes: &HandShapes,
    object: &SimObject,
    collider: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
    config: &ValidateConfig,
) -> Validation {
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, pose, q);
    let mut penetrations = Vec::new();
    object_penetrations(shapes, &kinematics, collider, 0.0, Exactness::Sampled, &mut penetrations);
    let penetration = penetrations.iter().map(|p| p.depth).fold(0.0, f64::max);
    if penetration > config.max_penetration {
        return Validation {
            pass: false,
            directions: Vec::new(),
            max_displacement: f64::NAN,
            max_rotation: f64::NAN,
            squeeze_displacement: f64::NAN,
            squeeze_rotation: f64::NAN,
            penetration,
        };
    }
    let drive = Drive {
        grasp: q.to_vec(),
        target: squeeze_targets(hand, shapes, collider, &kinematics, q, config),
    };
    let weight = config.load_mass.unwrap_or(object.mass()) * 9.81 * config.load_factor;
    let axes =
        [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()];
    let loads: Vec<Vector3<f64>> = axes.iter().map(|axis| pose.rotation * axis * weight).collect();
    let outcome = simulate(object, hand, shapes, pose, &drive, &loads, config);
    let stayed =
        |m: &Motion| m.displacement <= config.max_displacement && m.rotation <= config.max_rotation;
    let directions: Vec<(bool, f64, f64)> =
        outcome.loads.iter().map(|m| (stayed(m), m.displacement, m.rotation)).collect();
    let squeeze = outcome.squeeze;
    Validation {
        pass: stayed(&squeeze) && directions.iter().all(|d| d.0),
        max_displacement: directions.iter().map(|d| d.1).fold(squeeze.displacement, f64::max),
        max_rotation: directions.iter().map(|d| d.2).fold(squeeze.rotation, f64::max),
        directions,
        squeeze_displacement: squeeze.displacement,
        squeeze_rotation: squeeze.rotation,
        penetration,
    }
}
