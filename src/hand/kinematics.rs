//! Forward kinematics and analytic point Jacobians, allocation-free after construction.

use nalgebra::{Isometry3, Point3, Vector3};

use super::model::{HandModel, JointKind};

/// Link poses for one hand configuration, kept in a reusable buffer (one per thread).
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// Pose of every link in the object frame.
    poses: Vec<Isometry3<f64>>,
    /// For every link, the joint whose child it is (`None` for the root).
    parent_joint: Vec<Option<usize>>,
    /// Each joint's value as of the last update.
    values: Vec<f64>,
    /// Whether an update has been made.
    updated: bool,
    /// Per link, whether the last update moved it (scratch).
    moved: Vec<bool>,
}

impl Kinematics {
    /// A workspace for `model`, and only for it (poses start at the identity).
    pub fn new(model: &HandModel) -> Self {
        let mut parent_joint = vec![None; model.links.len()];
        for (j, joint) in model.joints.iter().enumerate() {
            parent_joint[joint.child] = Some(j);
        }
        Self {
            poses: vec![Isometry3::identity(); model.links.len()],
            parent_joint,
            values: vec![0.0; model.joints.len()],
            updated: false,
            moved: vec![true; model.links.len()],
        }
    }

    /// Computes every link's pose in the object frame for the hand pose `pose` (hand frame to
    /// object frame) and the actuated joint values `q` (rad or m, `model.dof()` of them). Links
    /// whose parent and joint value are bit for bit as in the last update keep their pose (the
    /// one this would compute again), so closing one finger recomputes only that finger.
    pub fn update(&mut self, model: &HandModel, pose: &Isometry3<f64>, q: &[f64]) {
        crate::profile::measure(crate::profile::Operation::Kinematics, || {
            self.update_poses(model, pose, q)
        })
    }

    fn update_poses(&mut self, model: &HandModel, pose: &Isometry3<f64>, q: &[f64]) {
        debug_assert_eq!(q.len(), model.dof());
        self.moved[0] = !(self.updated && same_bits(&self.poses[0], pose));
        self.poses[0] = *pose;
        self.updated = true;
        for (j, joint) in model.joints.iter().enumerate() {
            let value = joint.value(q);
            let moved = self.moved[joint.parent] || value.to_bits() != self.values[j].to_bits();
            if moved {
                self.poses[joint.child] =
                    self.poses[joint.parent] * joint.origin * joint.motion(value);
                self.values[j] = value;
            }
            self.moved[joint.child] = moved;
        }
    }

    /// The pose of link `link` in the object frame, as of the last update.
    pub fn link_pose(&self, link: usize) -> &Isometry3<f64> {
        &self.poses[link]
    }

    /// A point given in link `link`'s frame, in the object frame.
    pub fn point(&self, link: usize, local: &Point3<f64>) -> Point3<f64> {
        self.poses[link] * local
    }
}

/// Whether two poses are equal bit for bit.
fn same_bits(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    let bits = |p: &Isometry3<f64>| {
        let (t, r) = (p.translation.vector, p.rotation.coords);
        [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(f64::to_bits)
    };
    bits(a) == bits(b)
}

/// The Jacobian of a point fixed in link `link` (`local`, link frame), as of the last
/// `kinematics.update`: `out[k]` is the derivative of the point's object-frame position with
/// respect to parameter k, where parameters 0..3 are a translation of the hand (m), 3..6 a
/// rotation of the hand about the object-frame origin (rad; the hand pose is perturbed as
/// `exp(delta) * T`), and 6.. the actuated joints in q order. `out` must hold `6 + dof` entries.
pub fn point_jacobian(
    model: &HandModel,
    kinematics: &Kinematics,
    link: usize,
    local: &Point3<f64>,
    out: &mut [Vector3<f64>],
) {
    debug_assert_eq!(out.len(), 6 + model.dof());
    let p = kinematics.point(link, local);
    out[0] = Vector3::x();
    out[1] = Vector3::y();
    out[2] = Vector3::z();
    // d(w x p)/dw = -[p]x: column k is e_k x p.
    out[3] = Vector3::x().cross(&p.coords);
    out[4] = Vector3::y().cross(&p.coords);
    out[5] = Vector3::z().cross(&p.coords);
    for column in &mut out[6..] {
        *column = Vector3::zeros();
    }
    let mut current = link;
    while let Some(j) = kinematics.parent_joint[current] {
        let joint = &model.joints[j];
        let frame = &kinematics.poses[joint.child];
        let axis = frame.rotation * joint.axis.into_inner();
        let along = match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                axis.cross(&(p - Point3::from(frame.translation.vector)))
            }
            JointKind::Prismatic => axis,
            JointKind::Fixed => Vector3::zeros(),
        };
        match (joint.dof, joint.mimic) {
            (Some(i), _) => out[6 + i] += along,
            (None, Some((leader, multiplier, _))) => out[6 + leader] += along * multiplier,
            _ => {}
        }
        current = joint.parent;
    }
}

/// The Jacobian of a direction fixed in link `link` (`local`, link frame; a reference point's
/// normal), as of the last `kinematics.update`, with the parameters of [`point_jacobian`]:
/// translations do not turn it, a rotation `w` of the hand or of a revolute joint about axis `a`
/// turns it at `w x d` or `a x d`. `out` must hold `6 + dof` entries.
pub fn direction_jacobian(
    model: &HandModel,
    kinematics: &Kinematics,
    link: usize,
    local: &Vector3<f64>,
    out: &mut [Vector3<f64>],
) {
    debug_assert_eq!(out.len(), 6 + model.dof());
    let d = kinematics.poses[link].rotation * local;
    for column in out.iter_mut() {
        *column = Vector3::zeros();
    }
    out[3] = Vector3::x().cross(&d);
    out[4] = Vector3::y().cross(&d);
    out[5] = Vector3::z().cross(&d);
    let mut current = link;
    while let Some(j) = kinematics.parent_joint[current] {
        let joint = &model.joints[j];
        if matches!(joint.kind, JointKind::Revolute | JointKind::Continuous) {
            let axis = kinematics.poses[joint.child].rotation * joint.axis.into_inner();
            let along = axis.cross(&d);
            match (joint.dof, joint.mimic) {
                (Some(i), _) => out[6 + i] += along,
                (None, Some((leader, multiplier, _))) => out[6 + leader] += along * multiplier,
                _ => {}
            }
        }
        current = joint.parent;
    }
}
