//! The six-direction test of one grasp: squeeze, then pull the object along each axis of the
//! hand frame in turn; it passes if the object stays with the hand in every direction.

use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

use super::config::ValidateConfig;
use super::simulate::{SimObject, simulate};
use crate::hand::{Exactness, Hand, HandShapes, Kinematics, ObjectCollider, object_penetrations};

/// The outcome of validating one grasp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    /// The object stayed in every direction.
    pub pass: bool,
    /// Per direction (hand frame +x, -x, +y, -y, +z, -z): whether it stayed, and how far it
    /// moved (m) and turned (rad).
    pub directions: Vec<(bool, f64, f64)>,
    /// The largest displacement over the directions (m).
    pub max_displacement: f64,
    /// The largest rotation over the directions (rad).
    pub max_rotation: f64,
    /// The deepest penetration of a hand shape into the object at the grasp, before the
    /// squeeze (m; 0 when none).
    pub penetration: f64,
}

/// The joint vector of `q` with every closing joint advanced by `amount` (rad) along its
/// closing direction, within its limits.
pub fn squeezed(hand: &Hand, q: &[f64], amount: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for finger in &hand.fingers {
        for (&joint, &direction) in finger.joints.iter().zip(&finger.closing) {
            let joint = &hand.model.joints[joint];
            if let (Some(dof), true) = (joint.dof, direction != 0.0) {
                let (lo, hi) = joint.limits;
                out[dof] = (out[dof] + amount * direction).clamp(lo, hi);
            }
        }
    }
    out
}

/// Validates the grasp (`pose`: hand frame to object frame, `q`: closed joints) on `object`
/// (its simulation body) and `collider` (for the start penetration).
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
    let target = squeezed(hand, q, config.squeeze);
    let trajectory =
        |s: f64| -> Vec<f64> { q.iter().zip(&target).map(|(a, b)| a + s * (b - a)).collect() };
    let axes =
        [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y(), Vector3::z(), -Vector3::z()];
    let accelerations: Vec<Vector3<f64>> =
        axes.iter().map(|axis| pose.rotation * axis * config.acceleration).collect();
    let directions: Vec<(bool, f64, f64)> =
        simulate(object, shapes, &hand.model, pose, &trajectory, &accelerations, config)
            .into_iter()
            .map(|motion| {
                let stayed = motion.displacement <= config.max_displacement
                    && motion.rotation <= config.max_rotation;
                (stayed, motion.displacement, motion.rotation)
            })
            .collect();
    Validation {
        pass: directions.iter().all(|d| d.0),
        max_displacement: directions.iter().map(|d| d.1).fold(0.0, f64::max),
        max_rotation: directions.iter().map(|d| d.2).fold(0.0, f64::max),
        directions,
        penetration,
    }
}
