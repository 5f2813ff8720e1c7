//! Source grasps (`GRASP.toml`): a hand configuration on a source object, whose contacts are
//! found by closing the hand from it, as the paper does.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::hand::{ClosingConfig, Hand, HandShapes, Kinematics, ObjectCollider, close_fingers};
use crate::warp::SourceContact;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GraspFile {
    #[serde(default)]
    hand: Option<String>,
    pose: PoseFile,
    #[serde(default)]
    joints: BTreeMap<String, f64>,
    #[serde(default)]
    weights: BTreeMap<String, f64>,
    #[serde(default)]
    key: BTreeMap<String, String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseFile {
    translation: [f64; 3],
    #[serde(default)]
    quaternion: Option<[f64; 4]>,
    #[serde(default)]
    rpy: Option<[f64; 3]>,
}

/// A source grasp: the hand pose in the source object's frame, joint values and per-link
/// weights kappa.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceGrasp {
    /// The hand description named by the file (relative paths resolved against its folder).
    pub hand: Option<PathBuf>,
    /// The hand pose: hand frame (URDF root) to source object frame (m).
    pub pose: Isometry3<f64>,
    /// Joint values by joint name (rad); actuated joints not listed take the open value.
    pub joints: BTreeMap<String, f64>,
    /// kappa by link name; links not listed weigh 1.
    pub weights: BTreeMap<String, f64>,
    /// Key contacts for the functional judge: link name to the category part it must touch
    /// (e.g. `index_distal = "trigger"`). Empty when the grasp has none.
    pub key: BTreeMap<String, String>,
}

/// Reads a source grasp:
///
/// ```toml
/// hand = "../hands/dlr_hit2/dlr_hit2.toml"   # optional, relative to this file
/// [pose]                                     # hand frame in the source object frame
/// translation = [0.0, -0.08, 0.05]           # m
/// quaternion = [1.0, 0.0, 0.0, 0.0]          # w, x, y, z; or rpy = [roll, pitch, yaw] (rad)
/// [joints]                                   # rad; unlisted actuated joints stay open
/// index_j1 = 0.3
/// [weights]                                  # kappa by link; unlisted links weigh 1
/// index_distal = 2.0
/// [key]                                      # optional: links the judge requires on a part
/// index_distal = "trigger"
/// ```
pub fn load_source_grasp(path: impl AsRef<Path>) -> Result<SourceGrasp> {
    load_source_grasp_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn load_source_grasp_at(path: &Path) -> Result<SourceGrasp> {
    let bad = |detail: String| Error::InvalidFile { path: path.into(), kind: "grasp", detail };
    let file: GraspFile = crate::io::load_toml(path, "grasp")?;
    let rotation = match (file.pose.quaternion, file.pose.rpy) {
        (Some([w, x, y, z]), None) => {
            let q = Quaternion::new(w, x, y, z);
            if q.norm().is_nan() || q.norm() <= 1e-9 {
                return Err(bad("pose.quaternion is zero or not finite".into()));
            }
            UnitQuaternion::new_normalize(q)
        }
        (None, Some([r, p, y])) => UnitQuaternion::from_euler_angles(r, p, y),
        (None, None) => UnitQuaternion::identity(),
        (Some(_), Some(_)) => {
            return Err(bad("pose gives both quaternion and rpy; give one".into()));
        }
    };
    let translation = Vector3::from(file.pose.translation);
    if !translation.iter().all(|v| v.is_finite()) {
        return Err(bad("pose.translation is not finite".into()));
    }
    for (name, &w) in &file.weights {
        if w.is_nan() || w < 0.0 {
            return Err(bad(format!("weights.{name} = {w} must be at least 0")));
        }
    }
    let folder = path.parent().unwrap_or(Path::new("."));
    Ok(SourceGrasp {
        hand: file.hand.map(|h| folder.join(h)),
        pose: Isometry3::from_parts(Translation3::from(translation), rotation),
        joints: file.joints,
        weights: file.weights,
        key: file.key,
    })
}

impl SourceGrasp {
    /// The grasp as [`load_source_grasp`] reads back what [`to_toml`](Self::to_toml) writes:
    /// the same values, the quaternion normalised again as the loader does (which may move its
    /// last bits, and so where the closing fingers stop).
    pub fn as_read_back(&self) -> SourceGrasp {
        let rotation = UnitQuaternion::new_normalize(*self.pose.rotation.quaternion());
        SourceGrasp { pose: Isometry3::from_parts(self.pose.translation, rotation), ..self.clone() }
    }

    /// The grasp in the file format [`load_source_grasp`] reads, with `hand` as the hand path
    /// and `comment` (any number of lines) as a leading comment. Values are written with full
    /// precision, so the file reads back to the same grasp.
    pub fn to_toml(&self, hand: Option<&str>, comment: &str) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        for line in comment.lines() {
            let _ = writeln!(out, "# {line}");
        }
        if let Some(hand) = hand {
            let _ = writeln!(out, "hand = {}", toml_string(hand));
        }
        let t = self.pose.translation.vector;
        let q = self.pose.rotation.into_inner();
        let _ = writeln!(out, "\n[pose]\ntranslation = [{:?}, {:?}, {:?}]", t.x, t.y, t.z);
        let _ = writeln!(out, "quaternion = [{:?}, {:?}, {:?}, {:?}]", q.w, q.i, q.j, q.k);
        let _ = writeln!(out, "\n[joints]");
        for (name, value) in &self.joints {
            let _ = writeln!(out, "{} = {value:?}", toml_key(name));
        }
        let _ = writeln!(out, "\n[weights]");
        for (name, value) in &self.weights {
            let _ = writeln!(out, "{} = {value:?}", toml_key(name));
        }
        if !self.key.is_empty() {
            let _ = writeln!(out, "\n[key]");
            for (name, part) in &self.key {
                let _ = writeln!(out, "{} = {}", toml_key(name), toml_string(part));
            }
        }
        out
    }

    /// The joint vector q for `hand`: listed joints set, the rest open. Errors name an unknown or
    /// passive joint and a value outside its limits.
    pub fn joint_vector(&self, hand: &Hand) -> Result<Vec<f64>> {
        let mut q = hand.open.clone();
        for (name, &value) in &self.joints {
            let joint = hand.model.joints.iter().find(|j| &j.name == name).ok_or_else(|| {
                Error::InvalidParameter {
                    name: "grasp joints",
                    detail: format!("no joint {name:?} in the hand"),
                }
            })?;
            let dof = joint.dof.ok_or_else(|| Error::InvalidParameter {
                name: "grasp joints",
                detail: format!("joint {name:?} is not actuated (a mimic or fixed joint)"),
            })?;
            if !(joint.limits.0..=joint.limits.1).contains(&value) {
                return Err(Error::InvalidParameter {
                    name: "grasp joints",
                    detail: format!("{name} = {value} is outside its limits {:?}", joint.limits),
                });
            }
            q[dof] = value;
        }
        Ok(q)
    }

    /// The grasp's contacts on the source object: the hand is closed from the grasp's
    /// configuration and each touching link gives a contact with its name and weight.
    pub fn contacts(
        &self,
        hand: &Hand,
        shapes: &HandShapes,
        object: &ObjectCollider,
        closing: &ClosingConfig,
    ) -> Result<(Vec<f64>, Vec<SourceContact>)> {
        let q = self.joint_vector(hand)?;
        let mut kinematics = Kinematics::new(&hand.model);
        let closed = close_fingers(hand, shapes, object, &self.pose, &q, closing, &mut kinematics);
        let contacts = closed
            .contacts
            .iter()
            .map(|c| {
                let link = hand.model.links[c.link].clone();
                let weight = self.weights.get(&link).copied().unwrap_or(1.0);
                SourceContact {
                    point: c.point,
                    normal: c.normal.into_inner(),
                    link: Some(link),
                    weight,
                }
            })
            .collect();
        Ok((closed.q, contacts))
    }
}

/// A TOML basic string.
/// A TOML string literal of `s`, escaped as TOML needs.
pub(crate) fn toml_string(s: &str) -> String {
    toml::Value::String(s.into()).to_string()
}

/// A TOML key: bare where TOML allows it, else quoted.
fn toml_key(s: &str) -> String {
    let bare =
        !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare { s.into() } else { toml_string(s) }
}
