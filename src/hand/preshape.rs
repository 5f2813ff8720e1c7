//! Preshaping: each finger moves from its joints in one configuration straight towards another
//! (in joint space) until one of its links touches the object or another link of the hand (the
//! pairs that self-collision checks, by the rule stated in `closing`), or it arrives. The replanner uses
//! it to carry the optimised finger placement Q_i over to a pose the open hand reached without
//! collision, before closing (Algorithm 1, step 4: the fingers close "starting from G_o").
//!
//! Motion is by conservative advancement, as in closing: each step is as large as the moving
//! links' distances to the object and to the rest of the hand allow under a bound on their
//! speed, so no link passes through the surface however thin it is, nor through another link.

use nalgebra::Isometry3;

use super::closing::{ClosingConfig, Obstacle, finger_drives, obstacles};
use super::collision::{
    HandShapes, ObjectCollider, link_clearance, link_distance, link_pair_distance,
};
use super::{Hand, Kinematics};

/// Moves every finger of `hand` at hand pose `pose` from the joints `from` towards `to`, all of
/// a finger's joints together along the straight line between them, and returns where the
/// fingers stopped: at `to`, or where a link of the finger first came within
/// `config.contact_distance` (m) of the object or of a link of the hand it is checked against
/// for self-collision. Fingers move one after the other, so a finger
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
        // The other links of the hand each moving link may touch (after the object, one per
        // drive, which are measured at every step), with lower bounds of their gaps (m): one is
        // measured again only when its bound could limit the step or report a touch, which
        // gives the step that measuring them all would.
        let pairs: Vec<(Obstacle, f64)> = obstacles(hand, shapes, &drives)
            .into_iter()
            .filter(|o| matches!(o, Obstacle::Link { .. }))
            .map(|o| (o, o.speed(&speeds)))
            .filter(|&(_, speed)| speed > 0.0)
            .collect();
        let mut pair_bounds = vec![f64::NEG_INFINITY; pairs.len()];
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
            if !touching {
                for (&(pair, speed), bound) in pairs.iter().zip(&mut pair_bounds) {
                    let allowed = |bound: f64| (bound - 0.25 * config.contact_distance) / speed;
                    if (*bound < config.contact_distance || allowed(*bound) < step)
                        && let Obstacle::Link { a, b, .. } = pair
                    {
                        *bound = link_pair_distance(shapes, kinematics, a, b);
                    }
                    if *bound < config.contact_distance {
                        touching = true;
                        break;
                    }
                    step = step.min(allowed(*bound));
                }
            }
            if touching || t >= 1.0 {
                break;
            }
            t = (t + step).min(1.0);
            for (&(_, speed), bound) in pairs.iter().zip(&mut pair_bounds) {
                *bound -= speed * step;
            }
        }
        for &(dof, delta) in &moves {
            q[dof] = from[dof] + t * delta;
        }
    }
    kinematics.update(model, pose, &q);
    q
}
