//! The squeeze: where the hand's position motors aim once the grasp is reached, so that the
//! fingers press on the object with bounded torques.
//!
//! Three rules ([`Squeeze`]):
//!
//! - **Uniform**: every closing joint of every finger aims past the grasp by the same share of
//!   its effort (GraspIt!'s auto-grasp closing, continued). The torques are not chosen to
//!   balance each other, so on a grasp that does not cage the object the squeeze alone pushes it
//!   away (on the default evaluation, most valid candidates move more than 1 cm under no load).
//!   This is *not* what DexGraspNet's and BODex's validators do, as this module's docs once
//!   said: they move only the links in contact, each towards its contact (next rule).
//! - **Contacts**: the contact-following squeeze of the anchors. Every link within
//!   `touch_distance` of the object aims `squeeze_depth` past its contact point, into the
//!   object along the contact normal; the joints' targets are the damped least-squares step
//!   that moves the contact points so (through the links' Jacobians). DexGraspNet's validator
//!   aims each touching link 1 mm past its contact by one Jacobian-transpose step; BODex and
//!   DexGraspBench aim at `2 * grasp - pregrasp`, the pregrasp holding the same contacts 1 cm
//!   off the surface, so about 1 cm past each contact. A joint that moves no touching link
//!   holds the grasp's value: a finger without a contact does not swing.
//! - **Balanced**: the joint torques of an equilibrium of internal contact forces, as a grasp
//!   force controller would apply them (the grasp force optimisation of the DLR hands): a
//!   linear programme over the contacts at the grasp finds forces inside shrunk friction cones
//!   that sum to no net force and no net torque on the object, with every joint torque they need
//!   within the squeeze share of its effort, pressing as hard in total as the limits allow; each
//!   motor then aims where its stiffness gives that torque. A grasp with no such equilibrium
//!   (fingers on one side only; a wedge outside the friction cone) gets no squeeze: the motors
//!   hold the grasp, and the object is held only as far as the hand cages it. A finger with no
//!   share in the equilibrium closes as in the uniform squeeze, so that it wraps the object
//!   where it can.

use nalgebra::{Point3, Vector3};

use super::config::{Squeeze, ValidateConfig};
use crate::hand::{Hand, HandShapes, Kinematics, ObjectCollider, point_jacobian, surface_contact};
use crate::quality::{LpOutcome, Simplex, any_tangent_basis};

/// Friction cone edges of the balanced squeeze's linear programme.
const CONE_EDGES: usize = 8;

/// The motors' targets for `config.squeeze_rule` at the grasp `q` (`kinematics` updated to it,
/// object frame).
pub(super) fn squeeze_targets(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    kinematics: &Kinematics,
    q: &[f64],
    config: &ValidateConfig,
) -> Vec<f64> {
    match config.squeeze_rule {
        Squeeze::Uniform => uniform_targets(hand, q, config),
        Squeeze::Contacts => contact_targets(hand, shapes, collider, kinematics, q, config),
        Squeeze::Balanced => {
            let torques = balanced_torques(hand, shapes, collider, kinematics, config);
            let mut target = q.to_vec();
            // Fingers the balanced squeeze leaves idle close as in the uniform squeeze.
            let uniform = uniform_targets(hand, q, config);
            for finger in &hand.fingers {
                let idle = finger
                    .joints
                    .iter()
                    .all(|&j| hand.model.joints[j].dof.is_none_or(|d| torques[d].abs() < 1e-9));
                if idle {
                    for &j in &finger.joints {
                        if let Some(d) = hand.model.joints[j].dof {
                            target[d] = uniform[d];
                        }
                    }
                }
            }
            for joint in &hand.model.joints {
                if let (Some(dof), None) = (joint.dof, joint.mimic) {
                    let effort = joint.effort.unwrap_or(config.default_effort);
                    let stiffness = effort / config.compliance_of(joint.kind);
                    if torques[dof] != 0.0 {
                        target[dof] = q[dof] + torques[dof] / stiffness;
                    }
                }
            }
            target
        }
    }
}

/// `q` with every closing joint advanced along its closing direction by `config.squeeze` times
/// its compliance, not clamped to the limits (a target past a limit keeps pushing against it).
fn uniform_targets(hand: &Hand, q: &[f64], config: &ValidateConfig) -> Vec<f64> {
    let mut out = q.to_vec();
    for finger in &hand.fingers {
        for (&joint, &direction) in finger.joints.iter().zip(&finger.closing) {
            let joint = &hand.model.joints[joint];
            if let Some(dof) = joint.dof {
                out[dof] += config.squeeze * config.compliance_of(joint.kind) * direction;
            }
        }
    }
    out
}

/// The targets of the contact-following squeeze: `q` plus the damped least-squares joint step
/// that moves every touching link's contact point `config.squeeze_depth` into the object
/// along its contact normal; joints that move no touching link keep their values.
fn contact_targets(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    kinematics: &Kinematics,
    q: &[f64],
    config: &ValidateConfig,
) -> Vec<f64> {
    let model = &hand.model;
    let dof = model.dof();
    let mut jacobian = vec![Vector3::zeros(); 6 + dof];
    // Rows: three per touch (x, y, z of its contact point's motion); columns: the joints.
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for touch in touches(hand, shapes, collider, kinematics, config) {
        let local = kinematics.link_pose(touch.link).inverse() * touch.link_point;
        point_jacobian(model, kinematics, touch.link, &local, &mut jacobian);
        let aim = -touch.normal * config.squeeze_depth;
        for axis in 0..3 {
            rows.push((jacobian[6..].iter().map(|j| j[axis]).collect(), aim[axis]));
        }
    }
    let moving: Vec<usize> = (0..dof).filter(|&d| rows.iter().any(|r| r.0[d] != 0.0)).collect();
    let mut target = q.to_vec();
    if moving.is_empty() {
        return target;
    }
    // (J^T J + lambda I) dq = J^T d over the joints that move a touching link.
    let j = nalgebra::DMatrix::from_fn(rows.len(), moving.len(), |r, k| rows[r].0[moving[k]]);
    let d = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|r| r.1));
    let normal = j.transpose() * &j
        + nalgebra::DMatrix::identity(moving.len(), moving.len()) * CONTACT_DAMPING;
    if let Some(step) = normal.cholesky().map(|c| c.solve(&(j.transpose() * d))) {
        for (k, &d) in moving.iter().enumerate() {
            target[d] += step[k];
        }
    }
    target
}

/// The damping of the contact-following squeeze's least squares (m^2 per rad^2): small beside
/// a finger joint's squared lever (about 0.05^2 m^2), so a joint that moves a contact follows
/// it, and a direction no joint moves well costs more than it gains.
const CONTACT_DAMPING: f64 = 1e-5;

/// One contact of the squeeze at the grasp: which link, the object's surface point and the
/// link's own nearest point, the object's outward normal there.
struct Touch {
    link: usize,
    point: Point3<f64>,
    link_point: Point3<f64>,
    normal: Vector3<f64>,
}

/// Every link within `config.touch_distance` of the object at the grasp, with its contact.
fn touches(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    kinematics: &Kinematics,
    config: &ValidateConfig,
) -> Vec<Touch> {
    (0..hand.model.links.len())
        .filter_map(|link| {
            let c = surface_contact(shapes, kinematics, collider, link, config.touch_distance)?;
            Some(Touch {
                link,
                point: c.surface,
                link_point: c.link_point,
                normal: c.normal.into_inner(),
            })
        })
        .collect()
}

/// The joint torques (N m or N, per dof) of the balanced squeeze; zeros where no equilibrium of
/// internal forces exists.
fn balanced_torques(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    kinematics: &Kinematics,
    config: &ValidateConfig,
) -> Vec<f64> {
    let model = &hand.model;
    let dof = model.dof();
    let touches = touches(hand, shapes, collider, kinematics, config);
    let mut torques = vec![0.0; dof];
    if touches.len() < 2 {
        return torques;
    }
    // Per touch and cone edge: the unit-normal-force edge direction and, per dof, the torque
    // it needs (tau_d = J_d . f, J the touch point's Jacobian).
    let mu = config.friction * config.squeeze_cone;
    let mut jacobian = vec![Vector3::zeros(); 6 + dof];
    let mut edges: Vec<(usize, Vector3<f64>, Vec<f64>)> = Vec::new();
    for (t, touch) in touches.iter().enumerate() {
        let local = kinematics.link_pose(touch.link).inverse() * touch.point;
        point_jacobian(model, kinematics, touch.link, &local, &mut jacobian);
        let (t1, t2) = any_tangent_basis(&touch.normal);
        for k in 0..CONE_EDGES {
            let phi = std::f64::consts::TAU * k as f64 / CONE_EDGES as f64;
            let f = -touch.normal + (t1 * phi.cos() + t2 * phi.sin()) * mu;
            let tau = jacobian[6..].iter().map(|j| j.dot(&f)).collect();
            edges.push((t, f, tau));
        }
    }
    // Variables: edge weights (normal forces), then per loaded dof two torque slacks, then per
    // touch a slack of its force cap. Rows: force and torque balance (6), the torque limits
    // (2 per loaded dof), the caps (1 per touch).
    let loaded: Vec<usize> =
        (0..dof).filter(|&d| edges.iter().any(|e| e.2[d].abs() > 1e-12)).collect();
    let (n_edges, n_touch) = (edges.len(), touches.len());
    let vars = n_edges + 2 * loaded.len() + n_touch;
    let rows = 6 + 2 * loaded.len() + n_touch;
    let mut a = vec![0.0; rows * vars];
    let mut b = vec![0.0; rows];
    let centre = collider.centre();
    for (e, (t, f, tau)) in edges.iter().enumerate() {
        let moment = (touches[*t].point - centre).cross(f);
        for axis in 0..3 {
            a[axis * vars + e] = f[axis];
            a[(3 + axis) * vars + e] = moment[axis];
        }
        for (i, &d) in loaded.iter().enumerate() {
            a[(6 + 2 * i) * vars + e] = tau[d];
            a[(7 + 2 * i) * vars + e] = -tau[d];
        }
        a[(6 + 2 * loaded.len() + t) * vars + e] = 1.0;
    }
    for (i, &d) in loaded.iter().enumerate() {
        let joint = model.joints.iter().find(|j| j.dof == Some(d) && j.mimic.is_none());
        let limit = config.squeeze * joint.and_then(|j| j.effort).unwrap_or(config.default_effort);
        for (row, slack) in [(6 + 2 * i, n_edges + 2 * i), (7 + 2 * i, n_edges + 2 * i + 1)] {
            a[row * vars + slack] = 1.0;
            b[row] = limit;
        }
    }
    for t in 0..n_touch {
        let row = 6 + 2 * loaded.len() + t;
        a[row * vars + n_edges + 2 * loaded.len() + t] = 1.0;
        b[row] = config.max_touch_force;
    }
    // Press as hard as the limits allow: the total normal force of the touches on moving links.
    let c: Vec<f64> = (0..vars)
        .map(|v| match edges.get(v) {
            Some((_, _, tau)) if tau.iter().any(|x| x.abs() > 1e-12) => 1.0,
            _ => 0.0,
        })
        .collect();
    let mut lp = Simplex::default();
    if let LpOutcome::Optimal { objective, .. } = lp.solve(&a, &b, &c, 0)
        && objective > 1e-9
    {
        for (e, (_, _, tau)) in edges.iter().enumerate() {
            let weight = lp.value(e);
            for (d, x) in tau.iter().enumerate() {
                torques[d] += weight * x;
            }
        }
    }
    torques
}
