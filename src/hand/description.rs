//! The hand description sidecar (TOML next to the URDF): which link is the palm, the fingers as
//! joint chains with their closing directions, the open (pre-grasp) configuration, and the
//! reference points of the paper's Fig. 3a.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Point3, UnitVector3, Vector3};
use serde::{Deserialize, Serialize};

use super::model::{HandModel, load_hand};
use crate::error::{Error, Result};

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
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerFile {
    name: String,
    joints: Vec<String>,
    closing: Vec<f64>,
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

/// A finger: its joints from the palm outwards and the direction each closes in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finger {
    /// The finger's name.
    pub name: String,
    /// Indices into `HandModel::joints`, palm to tip.
    pub joints: Vec<usize>,
    /// For each joint, +1 or -1 if increasing it closes the finger, 0 if it does not take part.
    pub closing: Vec<f64>,
}

/// A point on a link's palmar surface with its inward (towards the grasped object) normal and
/// its weight kappa, in the link frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferencePoint {
    /// Index of the link.
    pub link: usize,
    /// The point in the link frame (m).
    pub point: Point3<f64>,
    /// The unit normal in the link frame, pointing away from the hand towards the object.
    pub normal: UnitVector3<f64>,
    /// The weight kappa of eqs. 7 and 9.
    pub weight: f64,
}

/// A hand: its kinematic model and its description.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hand {
    /// The kinematic tree.
    pub model: HandModel,
    /// Index of the palm link.
    pub palm: usize,
    /// The fingers.
    pub fingers: Vec<Finger>,
    /// The open (pre-grasp) configuration, in q order.
    pub open: Vec<f64>,
    /// The reference points.
    pub reference_points: Vec<ReferencePoint>,
}

/// Loads a hand from its description (TOML); the URDF path in it is relative to the TOML file.
/// Errors name the file and the key: unknown links or joints, closing lists of the wrong
/// length, open values outside the joint limits, zero normals, negative weights.
pub fn load_hand_description(path: impl AsRef<Path>) -> Result<Hand> {
    let path = path.as_ref();
    let bad =
        |detail: String| Error::InvalidFile { path: path.into(), kind: "hand description", detail };
    let text =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
    let file: DescriptionFile =
        toml::from_str(&text).map_err(|e| bad(e.to_string().trim().replace('\n', " ")))?;
    let model = load_hand(path.parent().unwrap_or(Path::new(".")).join(&file.urdf))?;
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
        fingers.push(Finger { name: f.name.clone(), joints, closing: f.closing.clone() });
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
    Ok(Hand { model, palm, fingers, open, reference_points })
}
