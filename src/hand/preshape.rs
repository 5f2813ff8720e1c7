//! Preshaping: each finger moves from its joints in one configuration straight towards another
//! (in joint space) until one of its links touches the object or it arrives. The replanner uses
//! it to carry the optimised finger placement Q_i over to a pose the open hand reached without
//! collision, before closing (Algorithm 1, step 4: the fingers close "starting from G_o").
//!
//! Motion is by conservative advancement, as in closing: each step is as large as the moving
//! links' distances to the object allow under a bound on their speed, so no link passes through
//! the surface however thin it is.

use nalgebra::Isometry3;

use super::closing::{ClosingConfig, finger_drives};
use super::collision::{HandShapes, ObjectCollider, link_clearance, link_distance};
use super::{Hand, Kinematics};

/// Moves every finger of `hand` at hand pose `pose` from the joints `from` towards `to`, all of
/// a finger's joints together along the straight line between them, and returns where the
/// fingers stopped: at `to`, or where a link of the finger first came within
/// `config.contact_distance` (m) of the object. Fingers move one after the other, so a finger
/// that stops does not stop the others. `from` must leave the hand outside the object (as
/// collision removal does); `kinematics` is a workspace for the hand's model.
#[allow(clippy::too_many_arguments)]
pub fn preshape_fingers(
    hand: &Hand,
    shapes: &HandShapes,
    object: &ObjectCollider,
    pose: &Isometry3<f64>,
    from: &[f64],
    to: &[f64],
    config: &ClosingConfig,
    kinematics: &mut Kinematics,
) -> Vec<f64> {
    let model = &hand.model;
    let mut q = from.to_vec();
    for finger in &hand.fingers {
        // The finger's DOFs and how far each has to go: rates per unit of the path parameter.
        let moves: Vec<(usize, f64)> = finger
            .joints
            .iter()
            .filter_map(|&j| model.joints[j].dof)
            .map(|dof| (dof, to[dof] - from[dof]))
            .filter(|&(_, delta)| delta != 0.0)
            .collect();
        let Some(largest) = moves.iter().map(|m| m.1.abs()).reduce(f64::max) else { continue };
        let drives = finger_drives(hand, shapes, &moves);
        // Bounds on how fast each link moves (m per unit of the path parameter).
        let speeds: Vec<f64> =
            drives.iter().map(|(_, ds)| ds.iter().map(|d| d.rate.abs() * d.lever).sum()).collect();
        let exact_below = 4.0 * config.contact_distance;
        let mut t = 0.0;
        for step_index in 0..config.max_iterations {
            for &(dof, delta) in &moves {
                q[dof] = from[dof] + t * delta;
            }
            kinematics.update(model, pose, &q);
            let mut step = (1.0 - t).min(config.max_step / largest);
            let mut touching = false;
            for (k, (link, _)) in drives.iter().enumerate() {
                let gap = if step_index == 0 {
                    link_distance(shapes, kinematics, object, *link, exact_below)
                } else {
                    link_clearance(shapes, kinematics, object, *link, exact_below)
                };
                if gap < config.contact_distance {
                    touching = true;
                    break;
                }
                if speeds[k] > 0.0 {
                    step = step.min((gap - 0.25 * config.contact_distance) / speeds[k]);
                }
            }
            if touching || t >= 1.0 {
                break;
            }
            t = (t + step).min(1.0);
        }
        for &(dof, delta) in &moves {
            q[dof] = from[dof] + t * delta;
        }
    }
    kinematics.update(model, pose, &q);
    q
}
