//! The hand description sidecar (TOML next to the URDF): which link is the palm, the fingers as
//! joint chains with their closing directions, the open (pre-grasp) configuration, and the
//! reference points of the paper's Fig. 3a; and what is derived where it says nothing (reference
//! points from the collision geometry, the approach direction, the palm's reference point).

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Isometry3, Point3, UnitVector3, Vector3};
use serde::Deserialize;

use super::anatomy::{Finger, Hand, ReferencePoint};
use super::kinematics::{Kinematics, point_jacobian};
use super::model::{CollisionGeometry, HandModel, JointKind, load_hand};
use super::roles::{Segment, derived_segments};
use crate::error::{Error, Result};
use crate::io::{LoadOptions, load_mesh};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DescriptionFile {
    urdf: String,
    palm: String,
    finger: Vec<FingerFile>,
    #[serde(default)]
    open: BTreeMap<String, f64>,
    #[serde(default)]
    reference_point: Vec<ReferencePointFile>,
    #[serde(default)]
    self_collision_ignore: Vec<[String; 2]>,
    effort: Option<EffortFile>,
    /// The approach direction (hand frame); derived when absent.
    approach: Option<[f64; 3]>,
}

/// Torque limits (N m) that replace the URDF's `effort` where that is a placeholder: one value
/// for every actuated joint, or a value per joint name.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum EffortFile {
    All(f64),
    ByJoint(BTreeMap<String, f64>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerFile {
    name: String,
    joints: Vec<String>,
    closing: Vec<f64>,
    /// Segment name to link name, overriding the derived segment links.
    #[serde(default)]
    segments: BTreeMap<String, String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferencePointFile {
    link: String,
    point: [f64; 3],
    normal: [f64; 3],
    #[serde(default = "one")]
    weight: f64,
}

fn one() -> f64 {
    1.0
}

/// Loads a hand from its description (TOML); the URDF path in it is relative to the TOML file.
/// Without `[[reference_point]]` entries the reference points are generated from the collision
/// geometry (see `generated_reference_points`).
/// An `effort` key (one torque in N m for every actuated joint, or a table of joint names)
/// replaces the URDF's `effort` limits, for a URDF whose limits are placeholders.
/// Errors name the file and the key: unknown links or joints, closing lists of the wrong
/// length, open values outside the joint limits, zero normals, negative weights, efforts that
/// are not positive.
pub fn load_hand_description(path: impl AsRef<Path>) -> Result<Hand> {
    load_hand_description_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn load_hand_description_at(path: &Path) -> Result<Hand> {
    let bad =
        |detail: String| Error::InvalidFile { path: path.into(), kind: "hand description", detail };
    let file: DescriptionFile = crate::io::load_toml(path, "hand description")?;
    let mut model = load_hand(path.parent().unwrap_or(Path::new(".")).join(&file.urdf))?;
    let link = |name: &str, key: &str| {
        model.link(name).ok_or_else(|| bad(format!("{key}: no link {name:?} in the URDF")))
    };
    let joint = |name: &str, key: &str| {
        model
            .joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| bad(format!("{key}: no joint {name:?} in the URDF")))
    };
    let efforts: Vec<(usize, f64)> = match &file.effort {
        None => Vec::new(),
        Some(EffortFile::All(value)) => model
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.dof.is_some())
            .map(|(j, _)| (j, *value))
            .collect(),
        Some(EffortFile::ByJoint(values)) => values
            .iter()
            .map(|(name, &value)| Ok((joint(name, "effort")?, value)))
            .collect::<Result<_>>()?,
    };
    let palm = link(&file.palm, "palm")?;
    let mut fingers = Vec::new();
    for (k, f) in file.finger.iter().enumerate() {
        let key = format!("finger[{k}] ({})", f.name);
        if f.closing.len() != f.joints.len() {
            return Err(bad(format!(
                "{key}: {} closing directions for {} joints",
                f.closing.len(),
                f.joints.len()
            )));
        }
        let joints = f.joints.iter().map(|j| joint(j, &key)).collect::<Result<Vec<_>>>()?;
        let mut segments = derived_segments(&model, &joints, &f.closing);
        for (segment, name) in &f.segments {
            let segment: Segment = segment
                .parse()
                .map_err(|e: super::roles::UnknownSegment| bad(format!("{key}: segments: {e}")))?;
            segments[segment as usize] = Some(link(name, &format!("{key}: segments"))?);
        }
        if fingers.iter().any(|g: &Finger| g.name == f.name) {
            return Err(bad(format!("{key}: a second finger named {:?}; name each once", f.name)));
        }
        fingers.push(Finger { name: f.name.clone(), joints, closing: f.closing.clone(), segments });
    }
    let mut open = vec![0.0; model.dof()];
    for (name, &value) in &file.open {
        let j = &model.joints[joint(name, "open")?];
        let dof = j.dof.ok_or_else(|| bad(format!("open: joint {name:?} is not actuated")))?;
        if !(j.limits.0..=j.limits.1).contains(&value) {
            return Err(bad(format!(
                "open: {name} = {value} is outside its limits {:?}",
                j.limits
            )));
        }
        open[dof] = value;
    }
    let mut reference_points = Vec::new();
    for (k, r) in file.reference_point.iter().enumerate() {
        let key = format!("reference_point[{k}]");
        let normal = UnitVector3::try_new(Vector3::from(r.normal), 1e-12)
            .ok_or_else(|| bad(format!("{key}: zero normal")))?;
        if r.weight.is_nan() || r.weight < 0.0 {
            return Err(bad(format!("{key}: weight {} must be at least 0", r.weight)));
        }
        reference_points.push(ReferencePoint {
            link: link(&r.link, &key)?,
            point: Point3::from(r.point),
            normal,
            weight: r.weight,
        });
    }
    if reference_points.is_empty() {
        reference_points = generated_reference_points(&model, &fingers, &open);
    }
    let self_collision_ignore = file
        .self_collision_ignore
        .iter()
        .map(|[a, b]| Ok((link(a, "self_collision_ignore")?, link(b, "self_collision_ignore")?)))
        .collect::<Result<Vec<_>>>()?;
    for (j, value) in efforts {
        let name = &model.joints[j].name;
        if !(value.is_finite() && value > 0.0) {
            return Err(bad(format!("effort: {name} = {value} must be a positive torque (N m)")));
        }
        if model.joints[j].dof.is_none() {
            return Err(bad(format!("effort: joint {name:?} is not actuated")));
        }
        model.joints[j].effort = Some(value);
    }
    let approach = match file.approach {
        Some(a) => UnitVector3::try_new(Vector3::from(a), 1e-12)
            .ok_or_else(|| bad("approach: a zero vector; give the palm's normal".into()))?,
        None => {
            derived_approach(&model, &fingers, &open, &reference_points, palm).ok_or_else(|| {
                bad("approach: the palm's normal cannot be derived from the reference points \
                 (none, or centred on the palm); give `approach = [x, y, z]` (hand frame)"
                    .into())
            })?
        }
    };
    let palm_point = palm_point(&model, palm, &open, &approach);
    Ok(Hand {
        model,
        palm,
        fingers,
        open,
        reference_points,
        self_collision_ignore,
        approach,
        palm_point,
    })
}

/// The approach direction of a description without `approach`: the mean, in the hand frame at
/// the open configuration, of the normals of the reference points on the fingers' proximal
/// links (they face the object as the palm does, in a hand whose open fingers are extended), or
/// of every reference point where no finger has a proximal one. Where those normals mostly
/// cancel (fingers facing each other, as a gripper's do; their mean shorter than half a unit),
/// the direction from the palm's middle (its collision shapes' centre, else its origin) to the
/// reference points' centroid, along which such fingers reach. `None` where that too is
/// undefined.
fn derived_approach(
    model: &HandModel,
    fingers: &[Finger],
    open: &[f64],
    reference_points: &[ReferencePoint],
    palm: usize,
) -> Option<UnitVector3<f64>> {
    let mut kinematics = Kinematics::new(model);
    kinematics.update(model, &Isometry3::identity(), open);
    let proximal: Vec<usize> =
        fingers.iter().filter_map(|f| f.segments[Segment::Proximal as usize]).collect();
    let facing = |r: &&ReferencePoint| proximal.contains(&r.link);
    let chosen: Vec<&ReferencePoint> = if reference_points.iter().any(|r| facing(&r)) {
        reference_points.iter().filter(facing).collect()
    } else {
        reference_points.iter().collect()
    };
    if chosen.is_empty() {
        return None;
    }
    let n = chosen.len() as f64;
    let mean: Vector3<f64> = chosen
        .iter()
        .map(|r| kinematics.link_pose(r.link).rotation * r.normal.into_inner())
        .sum::<Vector3<f64>>()
        / n;
    if mean.norm() >= 0.5 {
        return UnitVector3::try_new(mean, 1e-12);
    }
    let centroid: Vector3<f64> = reference_points
        .iter()
        .map(|r| kinematics.point(r.link, &r.point).coords)
        .sum::<Vector3<f64>>()
        / reference_points.len() as f64;
    // The palm's middle: its collision shapes' centre, else its origin.
    let palm_pose = kinematics.link_pose(palm);
    let shapes = &model.collisions[palm];
    let palm_middle = if shapes.is_empty() {
        palm_pose.translation.vector
    } else {
        shapes.iter().map(|c| (palm_pose * c.origin).translation.vector).sum::<Vector3<f64>>()
            / shapes.len() as f64
    };
    UnitVector3::try_new(centroid - palm_middle, 1e-6)
}

/// The palm's reference point ([`Hand::palm_point`]): the middle of the palm's face that looks
/// along `approach` (hand frame), with `approach` as its normal. Each of the palm's collision
/// shapes offers the middle of its side that faces that way (for a box the centre of that face,
/// for a capsule, cylinder or sphere the point on its radius, or the middle of its end along its
/// axis, for a mesh the middle of its vertices within 2 mm of the farthest); the point is the
/// middle of those the shapes offer, of the shapes that reach within 2 mm of the farthest (a palm
/// built of several boxes, as the Allegro and LEAP hands' are, has several front faces). A palm
/// without collision shapes gives its origin.
fn palm_point(
    model: &HandModel,
    palm: usize,
    open: &[f64],
    approach: &UnitVector3<f64>,
) -> ReferencePoint {
    let mut kinematics = Kinematics::new(model);
    kinematics.update(model, &Isometry3::identity(), open);
    let along = kinematics.link_pose(palm).rotation.inverse() * approach.into_inner();
    let fronts: Vec<Vector3<f64>> = model.collisions[palm]
        .iter()
        .filter_map(|shape| {
            let local = shape.origin.rotation.inverse() * along;
            let point = match &shape.geometry {
                CollisionGeometry::Mesh { path, scale, .. } => {
                    front_middle(&mesh_vertices(path, scale)?, &local.try_normalize(1e-12)?)?
                }
                // Along a capsule's or cylinder's axis: the middle of its end.
                CollisionGeometry::Capsule { radius, half_length }
                | CollisionGeometry::Cylinder { radius, half_length }
                    if Vector3::new(local.x, local.y, 0.0).norm() < 1e-9 =>
                {
                    let cap = match shape.geometry {
                        CollisionGeometry::Capsule { .. } => *radius,
                        _ => 0.0,
                    };
                    Vector3::new(0.0, 0.0, local.z.signum() * (half_length + cap))
                }
                geometry => support(geometry, &local)?.0.coords,
            };
            Some((shape.origin * Point3::from(point)).coords)
        })
        .collect();
    let point = front_middle(&fronts, &along).map_or_else(Point3::origin, Point3::from);
    ReferencePoint { link: palm, point, normal: UnitVector3::new_normalize(along), weight: 1.0 }
}

/// The middle of the points that reach within 2 mm of the farthest along the unit `direction`,
/// moved onto the farthest one's plane (the middle of a face that looks that way); `None` for no
/// points.
fn front_middle(points: &[Vector3<f64>], direction: &Vector3<f64>) -> Option<Vector3<f64>> {
    const NEAR: f64 = 0.002;
    let far = points.iter().map(|p| p.dot(direction)).reduce(f64::max)?;
    let front: Vec<&Vector3<f64>> =
        points.iter().filter(|p| p.dot(direction) >= far - NEAR).collect();
    let mean = front.iter().copied().sum::<Vector3<f64>>() / front.len() as f64;
    Some(mean + direction * (far - mean.dot(direction)))
}

/// The vertices of a collision mesh, scaled (shape frame); `None` where the mesh does not load
/// (loading the hand's shapes reports it).
fn mesh_vertices(path: &Path, scale: &Vector3<f64>) -> Option<Vec<Vector3<f64>>> {
    let mesh = load_mesh(path, &LoadOptions::default()).ok()?;
    Some(mesh.vertices().iter().map(|v| v.coords.component_mul(scale)).collect())
}

/// Reference points from the collision geometry, for a description that lists none: for every
/// finger link (moved by a finger joint, or fixed to such a link, as the Allegro hand's
/// fingertips are) with a box, capsule, cylinder or sphere, the point of the primitive's surface
/// that faces the direction its centre moves in when the finger closes (from the open
/// configuration), with that face's normal. For a box that is the centre of the face most
/// aligned with the motion; for a capsule or cylinder the mid-axis point on its radius; for a
/// mesh its vertex farthest along the motion.
fn generated_reference_points(
    model: &HandModel,
    fingers: &[Finger],
    open: &[f64],
) -> Vec<ReferencePoint> {
    let mut kinematics = Kinematics::new(model);
    kinematics.update(model, &Isometry3::identity(), open);
    let mut jacobian = vec![Vector3::zeros(); 6 + model.dof()];
    let mut points = Vec::new();
    for finger in fingers {
        // The actuated joints that close this finger, with their directions.
        let closing: Vec<(usize, f64)> = finger
            .joints
            .iter()
            .zip(&finger.closing)
            .filter_map(|(&j, &c)| model.joints[j].dof.filter(|_| c != 0.0).map(|dof| (dof, c)))
            .collect();
        // The finger joints' links, each followed by the links fixed to it.
        let mut links = Vec::new();
        for &j in &finger.joints {
            links.push(model.joints[j].child);
            let mut k = links.len() - 1;
            while k < links.len() {
                let parent = links[k];
                links.extend(
                    model
                        .joints
                        .iter()
                        .filter(|f| f.parent == parent && f.kind == JointKind::Fixed)
                        .map(|f| f.child),
                );
                k += 1;
            }
        }
        for link in links {
            let link_pose = *kinematics.link_pose(link);
            for shape in &model.collisions[link] {
                let centre = shape.origin * Point3::origin();
                point_jacobian(model, &kinematics, link, &centre, &mut jacobian);
                let motion: Vector3<f64> =
                    closing.iter().map(|&(dof, c)| jacobian[6 + dof] * c).sum();
                let local = (link_pose * shape.origin).rotation.inverse() * motion;
                let Some((point, normal)) = support(&shape.geometry, &local) else { continue };
                points.push(ReferencePoint {
                    link,
                    point: shape.origin * point,
                    normal: UnitVector3::new_normalize(shape.origin.rotation * normal),
                    weight: 1.0,
                });
            }
        }
    }
    points
}

/// The surface point of a primitive facing `direction` (shape frame) and its normal, or `None`
/// when there is no such direction (no motion, or motion along a capsule's axis, or a mesh).
fn support(
    geometry: &CollisionGeometry,
    direction: &Vector3<f64>,
) -> Option<(Point3<f64>, Vector3<f64>)> {
    let d = direction.try_normalize(1e-12)?;
    match geometry {
        CollisionGeometry::Box { half_extents } => {
            let k = (0..3).max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))?;
            let mut normal = Vector3::zeros();
            normal[k] = d[k].signum();
            Some((Point3::from(normal * half_extents[k]), normal))
        }
        CollisionGeometry::Capsule { radius, .. } | CollisionGeometry::Cylinder { radius, .. } => {
            let radial = Vector3::new(d.x, d.y, 0.0).try_normalize(1e-9)?;
            Some((Point3::from(radial * *radius), radial))
        }
        CollisionGeometry::Sphere { radius } => Some((Point3::from(d * *radius), d)),
        // The hull's vertex farthest along the motion, with the motion as its normal (what a
        // rounded fingertip's is); a mesh that does not load has none (loading the hand's
        // shapes reports it).
        CollisionGeometry::Mesh { path, scale, .. } => {
            let vertex = mesh_vertices(path, scale)?
                .into_iter()
                .max_by(|a, b| a.dot(&d).total_cmp(&b.dot(&d)))?;
            Some((Point3::from(vertex), d))
        }
    }
}
