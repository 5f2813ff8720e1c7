//! Finger closing (the paper's "fingers are closed around the object", after GraspIt!'s
//! autograsp): every finger's closing joints turn together until a link touches the object or
//! another link of the hand; the joints that move a touching link stop, the ones distal to it
//! keep closing; joints stop at their limits. Motion is by conservative advancement: each step
//! is as large as the distance of the moving links to the object and to the rest of the hand
//! allows under a bound on their speed, so no link passes through the surface however thin it
//! is, nor through another link.
//!
//! **The rule for the hand against itself.** A link touches another link when the two are
//! closer than [`ClosingConfig::contact_distance`] (the same 0.5 mm as for the object), for the
//! link pairs that self-collision checks ([`HandShapes::self_pairs`]: every two links with
//! shapes except neighbours, a link and the nearest ancestor with shapes, and the pairs the
//! description's `self_collision_ignore` lists). A touch stops every closing joint that moves
//! either link of the pair, exactly as a touch of the object stops the joints that move the
//! touching link: a finger closing onto a finger already closed stops at it, two links of one
//! finger that curl into each other stop that finger, and a thumb curling towards the palm
//! stops at the palm. Fingers close one after the other in the description's order, so a
//! finger meets the others where they are (closed, or still at the start for the later ones).
//! Pairs that start closer than the contact distance (or overlapping) stop their joints at
//! once; closing never deepens an overlap. Preshaping ([`preshape_fingers`]) follows the same
//! rule, and the physics test (`validate`) simulates contacts between the same pairs.
//!
//! [`preshape_fingers`]: super::preshape_fingers

use nalgebra::{Isometry3, Point3, UnitVector3};

use super::collision::{
    HandShapes, ObjectCollider, link_clearance, link_distance, link_pair_distance, surface_contact,
};
use super::{Hand, Kinematics};

/// Settings of [`close_fingers`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosingConfig {
    /// A link touches the object, or another link of the hand, once it is closer than this (m).
    /// Default 0.5 mm.
    pub contact_distance: f64,
    /// The largest joint step of one iteration (rad, or m for prismatic joints). Default 0.2.
    pub max_step: f64,
    /// The most iterations per finger. Default 400.
    pub max_iterations: usize,
}

impl Default for ClosingConfig {
    fn default() -> Self {
        Self { contact_distance: 5e-4, max_step: 0.2, max_iterations: 400 }
    }
}

/// A contact between a hand link and the object after closing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandContact {
    /// The touching link.
    pub link: usize,
    /// The object's surface point (object frame, m).
    pub point: Point3<f64>,
    /// The object's outward unit normal there.
    pub normal: UnitVector3<f64>,
    /// The gap between link and object (m): 0 when touching or penetrating.
    pub distance: f64,
    /// The reference point of `link` nearest to the contact (index into
    /// `Hand::reference_points`), if the link has one.
    pub reference_point: Option<usize>,
}

/// The result of [`close_fingers`].
#[derive(Debug, Clone, PartialEq)]
pub struct Closing {
    /// The closed joint values.
    pub q: Vec<f64>,
    /// Every link closer to the object than the contact distance, with its contact point.
    pub contacts: Vec<HandContact>,
    /// Iterations used, over all fingers.
    pub iterations: usize,
}

/// How an actuated joint drives a link: the joint's DOF, its closing rate (the finger's closing
/// direction times a mimic multiplier), and a bound on the distance of any point of the link from
/// the joint's axis, valid in every configuration.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drive {
    pub(super) dof: usize,
    pub(super) rate: f64,
    pub(super) lever: f64,
}

/// Closes every finger of `hand` from `q` at hand pose `pose` (hand frame to object frame) and
/// returns the final joints and the hand-object contacts. `kinematics` is a workspace for the
/// hand's model.
pub fn close_fingers(
    hand: &Hand,
    shapes: &HandShapes,
    object: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
    config: &ClosingConfig,
    kinematics: &mut Kinematics,
) -> Closing {
    let model = &hand.model;
    let mut q = q.to_vec();
    let mut iterations = 0;
    for finger in &hand.fingers {
        let mut closing: Vec<(usize, f64)> = finger
            .joints
            .iter()
            .zip(&finger.closing)
            .filter(|&(_, &c)| c != 0.0)
            .filter_map(|(&j, &c)| model.joints[j].dof.map(|dof| (dof, c.signum())))
            .collect();
        let drives = finger_drives(hand, shapes, &closing);
        let obstacles = obstacles(hand, shapes, &drives);
        // Per obstacle: a lower bound of its gap (m), exact where `fresh`. Queried obstacles
        // keep it true as the finger moves by subtracting how far they can have moved; one is
        // only queried again when its bound could limit the step or report a touch.
        let mut bounds = vec![f64::NEG_INFINITY; obstacles.len()];
        let mut fresh = vec![false; obstacles.len()];
        for step_index in 0..config.max_iterations {
            if closing.is_empty() {
                break;
            }
            iterations += 1;
            kinematics.update(model, pose, &q);
            let link_speeds: Vec<f64> = drives
                .iter()
                .map(|(_, link_drives)| {
                    link_drives
                        .iter()
                        .filter(|d| closing.iter().any(|&(dof, _)| dof == d.dof))
                        .map(|d| d.rate.abs() * d.lever)
                        .sum()
                })
                .collect();
            let speeds: Vec<f64> = obstacles.iter().map(|o| o.speed(&link_speeds)).collect();
            // Checked with inside tests once; conservative steps keep a link outside.
            let exact_below = 4.0 * config.contact_distance;
            let query = |k: usize, bounds: &mut [f64], fresh: &mut [bool]| {
                bounds[k] = match obstacles[k] {
                    Obstacle::Object(d) if step_index == 0 => {
                        link_distance(shapes, kinematics, object, drives[d].0, exact_below)
                    }
                    Obstacle::Object(d) => {
                        link_clearance(shapes, kinematics, object, drives[d].0, exact_below)
                    }
                    Obstacle::Link { a, b, .. } => link_pair_distance(shapes, kinematics, a, b),
                };
                fresh[k] = true;
            };
            // Every obstacle that may touch is measured.
            for k in 0..obstacles.len() {
                if speeds[k] > 0.0 && !fresh[k] && bounds[k] < config.contact_distance {
                    query(k, &mut bounds, &mut fresh);
                }
            }
            // The step is the smallest over obstacles of gap over speed; measuring the one
            // whose bound gives the smallest until that one is fresh gives the same minimum as
            // measuring them all, since a bound never exceeds what a query would return.
            let allowed =
                |k: usize, bounds: &[f64]| (bounds[k] - 0.25 * config.contact_distance) / speeds[k];
            let mut step = config.max_step;
            loop {
                let limiting = (0..obstacles.len())
                    .filter(|&k| speeds[k] > 0.0 && bounds[k] >= config.contact_distance)
                    .filter(|&k| allowed(k, &bounds) < config.max_step)
                    .min_by(|&a, &b| allowed(a, &bounds).total_cmp(&allowed(b, &bounds)));
                match limiting {
                    Some(k) if !fresh[k] => query(k, &mut bounds, &mut fresh),
                    Some(k) => {
                        step = allowed(k, &bounds);
                        break;
                    }
                    None => break,
                }
            }
            let touching: Vec<usize> = (0..obstacles.len())
                .filter(|&k| speeds[k] > 0.0 && bounds[k] < config.contact_distance)
                .flat_map(|k| obstacles[k].links(&drives))
                .collect();
            // A touching link stops every joint that moves it.
            closing.retain(|&(dof, _)| !touching.iter().any(|l| drives_link(&drives, *l, dof)));
            // Each joint stops at its limit.
            for &(dof, direction) in &closing {
                let (lo, hi) = model.joints[model.dofs[dof]].limits;
                let room = if direction > 0.0 { hi - q[dof] } else { q[dof] - lo };
                step = step.min(room.max(0.0));
            }
            if closing.is_empty() {
                break;
            }
            for &(dof, direction) in &closing {
                let (lo, hi) = model.joints[model.dofs[dof]].limits;
                q[dof] = (q[dof] + direction * step).clamp(lo, hi);
            }
            for k in 0..obstacles.len() {
                bounds[k] -= speeds[k] * step;
                fresh[k] = false;
            }
            closing.retain(|&(dof, direction)| {
                let (lo, hi) = model.joints[model.dofs[dof]].limits;
                if direction > 0.0 { q[dof] < hi } else { q[dof] > lo }
            });
        }
    }
    kinematics.update(model, pose, &q);
    let mut contacts = Vec::new();
    for link in 0..model.links.len() {
        let Some(found) =
            surface_contact(shapes, kinematics, object, link, config.contact_distance)
        else {
            continue;
        };
        let reference_point = hand
            .reference_points
            .iter()
            .enumerate()
            .filter(|(_, r)| r.link == link)
            .min_by(|(_, a), (_, b)| {
                let da = (kinematics.point(link, &a.point) - found.link_point).norm();
                let db = (kinematics.point(link, &b.point) - found.link_point).norm();
                da.total_cmp(&db)
            })
            .map(|(i, _)| i);
        contacts.push(HandContact {
            link,
            point: found.surface,
            normal: found.normal,
            distance: found.distance,
            reference_point,
        });
    }
    Closing { q, contacts, iterations }
}

/// What a moving link may touch while a finger moves.
#[derive(Debug, Clone, Copy)]
pub(super) enum Obstacle {
    /// The object, for the link `drives[k].0` of the finger's drives.
    Object(usize),
    /// Another link of the hand: links `a` and `b` of a pair that self-collision checks, at
    /// least one of them moved by the finger; `drive_a` and `drive_b` index the drives of
    /// those that move.
    Link { a: usize, b: usize, drive_a: Option<usize>, drive_b: Option<usize> },
}

impl Obstacle {
    /// A bound on how fast the gap closes (m per unit of time or path), from each moving
    /// link's speed bound (`link_speeds`, in drives order): two moving links approach at most
    /// at the sum of their speeds.
    pub(super) fn speed(&self, link_speeds: &[f64]) -> f64 {
        match *self {
            Obstacle::Object(k) => link_speeds[k],
            Obstacle::Link { drive_a, drive_b, .. } => {
                drive_a.map_or(0.0, |k| link_speeds[k]) + drive_b.map_or(0.0, |k| link_speeds[k])
            }
        }
    }

    /// The links that stop when the gap closes.
    pub(super) fn links(&self, drives: &[(usize, Vec<Drive>)]) -> Vec<usize> {
        match *self {
            Obstacle::Object(k) => vec![drives[k].0],
            Obstacle::Link { a, b, .. } => vec![a, b],
        }
    }
}

/// The obstacles of a finger's moving links (`drives`): the object for each, in drives order,
/// then every self-collision pair with a moving link, in `shapes.self_pairs` order.
pub(super) fn obstacles(
    hand: &Hand,
    shapes: &HandShapes,
    drives: &[(usize, Vec<Drive>)],
) -> Vec<Obstacle> {
    let mut drive_of = vec![None; hand.model.links.len()];
    for (k, (link, _)) in drives.iter().enumerate() {
        drive_of[*link] = Some(k);
    }
    let mut found: Vec<Obstacle> = (0..drives.len()).map(Obstacle::Object).collect();
    found.extend(
        shapes
            .self_pairs
            .iter()
            .filter(|&&(a, b)| drive_of[a].is_some() || drive_of[b].is_some())
            .map(|&(a, b)| Obstacle::Link { a, b, drive_a: drive_of[a], drive_b: drive_of[b] }),
    );
    found
}

fn drives_link(drives: &[(usize, Vec<Drive>)], link: usize, dof: usize) -> bool {
    drives.iter().any(|(l, ds)| *l == link && ds.iter().any(|d| d.dof == dof))
}

/// For every link with shapes that one of `closing`'s DOFs moves: how each moves it, at the
/// rate (per unit of time or path) paired with the DOF.
pub(super) fn finger_drives(
    hand: &Hand,
    shapes: &HandShapes,
    closing: &[(usize, f64)],
) -> Vec<(usize, Vec<Drive>)> {
    let model = &hand.model;
    let mut parent_joint = vec![None; model.links.len()];
    for (j, joint) in model.joints.iter().enumerate() {
        parent_joint[joint.child] = Some(j);
    }
    let mut result = Vec::new();
    for (link, _) in model.links.iter().enumerate() {
        let extent = shapes
            .of_link(link)
            .iter()
            .map(|s| s.centre.coords.norm() + s.radius)
            .fold(f64::NEG_INFINITY, f64::max);
        if extent == f64::NEG_INFINITY {
            continue;
        }
        // Walk towards the root; `reach` bounds the distance from the current joint's origin.
        let mut drives = Vec::new();
        let mut reach = extent;
        let mut current = link;
        while let Some(j) = parent_joint[current] {
            let joint = &model.joints[j];
            let (dof, multiplier) = match (joint.dof, joint.mimic) {
                (Some(d), _) => (Some(d), 1.0),
                (None, Some((leader, m, _))) => (Some(leader), m),
                _ => (None, 0.0),
            };
            if let Some(&(d, direction)) = dof.and_then(|d| closing.iter().find(|c| c.0 == d)) {
                let lever = match joint.kind {
                    super::JointKind::Prismatic => 1.0,
                    _ => reach,
                };
                drives.push(Drive { dof: d, rate: direction * multiplier, lever });
            }
            reach += joint.origin.translation.vector.norm();
            current = joint.parent;
        }
        if !drives.is_empty() {
            result.push((link, drives));
        }
    }
    result
}
