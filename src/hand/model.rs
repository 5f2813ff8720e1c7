//! The kinematic tree of a hand, read from URDF with urdf-rs.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, UnitVector3, Vector3};
use serde::Serialize;

use crate::error::{Error, Result};

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    /// Rotation about the axis (rad), within limits.
    Revolute,
    /// Rotation about the axis (rad), unlimited.
    Continuous,
    /// Translation along the axis (m), within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

/// One joint of the tree.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HandJoint {
    /// The URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Child frame in the parent frame at zero joint value.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint (child) frame.
    pub axis: UnitVector3<f64>,
    /// Lower and upper limit (rad or m); infinite for continuous and fixed joints.
    pub limits: (f64, f64),
    /// For a mimic joint: (index into `HandModel::dofs` of the leader, multiplier, offset).
    pub mimic: Option<(usize, f64, f64)>,
    /// For an actuated joint: its index into the joint vector q.
    pub dof: Option<usize>,
    /// The URDF's `effort` limit: the largest torque (N m) or force (N) the joint's actuator
    /// exerts; `None` where the URDF gives none (or 0) and for fixed joints. The physics
    /// validation drives each joint with at most this.
    pub effort: Option<f64>,
}

impl HandJoint {
    /// The joint value for the actuated values `q`: its own, its leader's (mimic), or 0.
    #[inline]
    pub fn value(&self, q: &[f64]) -> f64 {
        match (self.dof, self.mimic) {
            (Some(i), _) => q[i],
            (None, Some((leader, multiplier, offset))) => multiplier * q[leader] + offset,
            _ => 0.0,
        }
    }

    /// The motion of the joint at `value`, in the child frame.
    #[inline]
    pub fn motion(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, value),
            ),
            JointKind::Prismatic => Isometry3::translation(
                self.axis.x * value,
                self.axis.y * value,
                self.axis.z * value,
            ),
            JointKind::Fixed => Isometry3::identity(),
        }
    }
}

/// A collision primitive of a link, in the link frame (m).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionGeometry {
    /// A box with these half extents.
    Box {
        /// Half extents along the shape frame's x, y and z.
        half_extents: Vector3<f64>,
    },
    /// A capsule along the shape frame's z axis (URDF's convention).
    Capsule {
        /// Radius.
        radius: f64,
        /// Half the length of its cylindrical part.
        half_length: f64,
    },
    /// A cylinder along the shape frame's z axis.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Half its length.
        half_length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A mesh file and its scale; the collision stage uses its convex hull.
    Mesh {
        /// The URDF's filename attribute.
        filename: String,
        /// The file it resolved to: relative to the URDF's folder, or for `package://NAME/REST`
        /// the first of `REST` and `NAME/REST` found in the URDF's folder or one of its parents.
        path: PathBuf,
        /// Per-axis scale.
        scale: Vector3<f64>,
    },
}

/// A collision primitive placed in its link's frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CollisionShape {
    /// The shape frame in the link frame.
    pub origin: Isometry3<f64>,
    /// The primitive.
    pub geometry: CollisionGeometry,
}

/// A hand's kinematic tree: links by index (root first), joints in parent-before-child order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HandModel {
    /// The robot's name in the URDF.
    pub name: String,
    /// Link names; index 0 is the root (the hand frame).
    pub links: Vec<String>,
    /// Each link's collision shapes.
    pub collisions: Vec<Vec<CollisionShape>>,
    /// Joints, each after the joint of its parent link.
    pub joints: Vec<HandJoint>,
    /// The actuated joints (indices into `joints`), in URDF order: q's layout.
    pub dofs: Vec<usize>,
}

impl HandModel {
    /// Number of actuated joints.
    pub fn dof(&self) -> usize {
        self.dofs.len()
    }

    /// The index of a link by name.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l == name)
    }
}

/// Loads the kinematic tree of a URDF hand. Errors name the file and the joint or link: unreadable
/// or malformed XML, a joint whose parent or child link does not exist, a link with two parents
/// or a cycle, more than one root, lower limit above upper, a mimic of an unknown joint.
pub fn load_hand(path: impl AsRef<Path>) -> Result<HandModel> {
    load_hand_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn load_hand_at(path: &Path) -> Result<HandModel> {
    let bad = invalid(path);
    if !path.exists() {
        return Err(Error::Io {
            path: path.into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        });
    }
    let robot = urdf_rs::read_file(path).map_err(|e| bad(crate::error::one_line(e)))?;
    let link_index: HashMap<&str, usize> =
        robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    let root = root_link(&robot, &link_index, &bad)?;
    let (order, joint_order) = tree_order(&robot, &link_index, root, &bad)?;
    let new_index: HashMap<usize, usize> =
        order.iter().enumerate().map(|(new, &old)| (old, new)).collect();
    let links = order.iter().map(|&l| robot.links[l].name.clone()).collect();
    let folder = path.parent().unwrap_or(Path::new("."));
    let collisions = order
        .iter()
        .map(|&l| link_collisions(&robot.links[l], folder, &bad))
        .collect::<Result<Vec<_>>>()?;
    // Actuated joints in URDF order.
    let actuated: Vec<usize> = robot
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.mimic.is_none() && !matches!(j.joint_type, urdf_rs::JointType::Fixed))
        .map(|(i, _)| i)
        .collect();
    let link = |name: &str| new_index[&link_index[name]];
    let joints = joint_order
        .iter()
        .map(|&j| hand_joint(&robot, j, &actuated, &link, &bad))
        .collect::<Result<Vec<_>>>()?;
    // q's layout follows URDF order; map each dof to its position in `joints`.
    let dofs = actuated
        .iter()
        .map(|&a| joint_order.iter().position(|&j| j == a).expect("every joint is in the tree"))
        .collect();
    Ok(HandModel { name: robot.name.clone(), links, collisions, joints, dofs })
}

/// The error of a URDF at `path` that is not a valid hand, with `detail`.
fn invalid(path: &Path) -> impl Fn(String) -> Error + '_ {
    move |detail| Error::InvalidFile { path: path.into(), kind: "URDF", detail }
}

/// The one link that no joint has as its child, after checking that every joint names links
/// that exist and that no link is the child of two joints.
fn root_link(
    robot: &urdf_rs::Robot,
    link_index: &HashMap<&str, usize>,
    bad: &impl Fn(String) -> Error,
) -> Result<usize> {
    let find = |name: &str, joint: &str, role: &str| {
        link_index.get(name).copied().ok_or_else(|| {
            bad(format!("joint {joint:?} names {role} link {name:?}, which does not exist"))
        })
    };
    // Parent of each link through its joint.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        let child = find(&joint.child.link, &joint.name, "child")?;
        find(&joint.parent.link, &joint.name, "parent")?;
        if parent_joint[child].replace(j).is_some() {
            return Err(bad(format!("link {:?} is the child of two joints", joint.child.link)));
        }
    }
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    match roots.as_slice() {
        [root] => Ok(*root),
        [] => Err(bad("every link has a parent: the joints form a cycle".into())),
        many => {
            let names: Vec<_> = many.iter().map(|&l| robot.links[l].name.as_str()).collect();
            Err(bad(format!("{} root links ({}); a hand has one", many.len(), names.join(", "))))
        }
    }
}

/// The links breadth-first from `root` (their URDF indices, root first) and the joints in the
/// same tree order; an error where some link cannot be reached.
fn tree_order(
    robot: &urdf_rs::Robot,
    link_index: &HashMap<&str, usize>,
    root: usize,
    bad: &impl Fn(String) -> Error,
) -> Result<(Vec<usize>, Vec<usize>)> {
    let mut order = vec![root];
    let mut joint_order = Vec::new();
    let mut k = 0;
    while k < order.len() {
        let link = order[k];
        for (j, joint) in robot.joints.iter().enumerate() {
            if link_index[joint.parent.link.as_str()] == link {
                order.push(link_index[joint.child.link.as_str()]);
                joint_order.push(j);
            }
        }
        k += 1;
    }
    if order.len() != robot.links.len() {
        return Err(bad(
            "some links are not reachable from the root: the joints form a cycle".into()
        ));
    }
    Ok((order, joint_order))
}

/// The collision shapes of `link`, meshes found from `folder`.
fn link_collisions(
    link: &urdf_rs::Link,
    folder: &Path,
    bad: &impl Fn(String) -> Error,
) -> Result<Vec<CollisionShape>> {
    link.collision
        .iter()
        .map(|c| collision_shape(c, folder).map_err(|e| bad(format!("link {:?}: {e}", link.name))))
        .collect()
}

/// URDF joint `j` as a [`HandJoint`]: its kind, limits, origin, axis and mimic, its links
/// renumbered by `link` (URDF name to tree index), its dof among the `actuated` joints.
fn hand_joint(
    robot: &urdf_rs::Robot,
    j: usize,
    actuated: &[usize],
    link: &impl Fn(&str) -> usize,
    bad: &impl Fn(String) -> Error,
) -> Result<HandJoint> {
    let joint = &robot.joints[j];
    let kind = match &joint.joint_type {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        other => {
            return Err(bad(format!(
                "joint {:?} is {other:?}; hands use revolute, continuous, prismatic or fixed joints",
                joint.name
            )));
        }
    };
    let limits = match kind {
        JointKind::Revolute | JointKind::Prismatic => (joint.limit.lower, joint.limit.upper),
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    };
    if limits.0 > limits.1 {
        return Err(bad(format!(
            "joint {:?} has lower limit {} above upper limit {}",
            joint.name, limits.0, limits.1
        )));
    }
    let axis = UnitVector3::try_new(Vector3::from(joint.axis.xyz.0), 1e-12)
        .ok_or_else(|| bad(format!("joint {:?} has a zero axis", joint.name)))?;
    let mimic = match &joint.mimic {
        Some(m) => Some(mimic(robot, joint, m, actuated, bad)?),
        None => None,
    };
    Ok(HandJoint {
        name: joint.name.clone(),
        kind,
        parent: link(&joint.parent.link),
        child: link(&joint.child.link),
        origin: pose(&joint.origin),
        axis,
        limits,
        mimic,
        dof: actuated.iter().position(|&a| a == j),
        effort: (kind != JointKind::Fixed && joint.limit.effort > 0.0)
            .then_some(joint.limit.effort),
    })
}

/// The (leader's dof, multiplier, offset) of `joint`'s mimic `m`; an error where the leader
/// does not exist or is not actuated.
fn mimic(
    robot: &urdf_rs::Robot,
    joint: &urdf_rs::Joint,
    m: &urdf_rs::Mimic,
    actuated: &[usize],
    bad: &impl Fn(String) -> Error,
) -> Result<(usize, f64, f64)> {
    let leader = robot.joints.iter().position(|o| o.name == m.joint).ok_or_else(|| {
        bad(format!("joint {:?} mimics {:?}, which does not exist", joint.name, m.joint))
    })?;
    let dof = actuated.iter().position(|&a| a == leader).ok_or_else(|| {
        bad(format!("joint {:?} mimics {:?}, which is not actuated", joint.name, m.joint))
    })?;
    Ok((dof, m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0)))
}

/// A URDF origin (xyz, roll-pitch-yaw) as an isometry.
fn pose(origin: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, p, y] = origin.rpy.0;
    Isometry3::from_parts(
        Translation3::from(Vector3::from(origin.xyz.0)),
        UnitQuaternion::from_euler_angles(r, p, y),
    )
}

fn collision_shape(
    collision: &urdf_rs::Collision,
    folder: &Path,
) -> std::result::Result<CollisionShape, MissingMesh> {
    let geometry = match &collision.geometry {
        urdf_rs::Geometry::Box { size } => {
            CollisionGeometry::Box { half_extents: Vector3::from(size.0) * 0.5 }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            CollisionGeometry::Capsule { radius: *radius, half_length: 0.5 * length }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            CollisionGeometry::Cylinder { radius: *radius, half_length: 0.5 * length }
        }
        urdf_rs::Geometry::Sphere { radius } => CollisionGeometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => CollisionGeometry::Mesh {
            filename: filename.clone(),
            path: resolve_mesh(filename, folder)?,
            scale: scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0)),
        },
    };
    Ok(CollisionShape { origin: pose(&collision.origin), geometry })
}

/// Finds a URDF mesh file: a plain or `file://` path relative to the URDF's folder, or a
/// `package://NAME/REST` path looked up as `REST` and `NAME/REST` in the URDF's folder and
/// each of its parents.
fn resolve_mesh(filename: &str, folder: &Path) -> std::result::Result<PathBuf, MissingMesh> {
    let candidates: Vec<PathBuf> = if let Some(rest) = filename.strip_prefix("package://") {
        let inside = rest.split_once('/').map_or(rest, |(_, inside)| inside);
        folder.ancestors().flat_map(|dir| [dir.join(inside), dir.join(rest)]).collect()
    } else {
        vec![folder.join(filename.strip_prefix("file://").unwrap_or(filename))]
    };
    candidates
        .iter()
        .find(|c| c.is_file())
        .cloned()
        .ok_or_else(|| MissingMesh { filename: filename.into(), looked_for: candidates[0].clone() })
}

/// A URDF collision mesh that is not where its filename says.
#[derive(Debug, thiserror::Error)]
#[error(
    "collision mesh {filename:?} not found (looked for {}); put the mesh there or fix the \
     filename",
    looked_for.display()
)]
struct MissingMesh {
    filename: String,
    looked_for: PathBuf,
}
