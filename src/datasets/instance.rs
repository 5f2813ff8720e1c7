//! Instances: a template deformed by sampled parameters and placed in a random pose.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::category::Category;
use super::template::template;
use crate::geometry::{Mesh, RawMesh};

/// How far (m) an instance's pose may translate it from the origin, per axis.
const POSE_TRANSLATION: f64 = 0.1;

/// A generated instance: its mesh (object frame, m, with the ground-truth attributes `part`,
/// `cx`, `cy`, `cz`) and the sidecar data that made it.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The mesh, posed.
    pub mesh: Mesh,
    /// Everything needed to regenerate and interpret it.
    pub info: InstanceInfo,
}

/// The sidecar of an instance, written next to its PLY as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstanceInfo {
    /// The category's name.
    pub category: String,
    /// The instance's index within its set.
    pub index: u32,
    /// The set's seed.
    pub seed: u64,
    /// Part names; the PLY's `part` attribute indexes this list.
    pub parts: Vec<String>,
    /// The sampled shape parameters by name (see the category's ranges).
    pub parameters: BTreeMap<String, f64>,
    /// The rigid pose applied last: canonical frame to object frame, translation (m).
    pub translation: [f64; 3],
    /// The pose's rotation as a unit quaternion `[w, x, y, z]`.
    pub rotation_wxyz: [f64; 4],
}

impl InstanceInfo {
    /// Reads a sidecar (the `.json` next to an instance's PLY).
    pub fn load(path: impl AsRef<std::path::Path>) -> crate::Result<Self> {
        crate::io::load_json(
            path.as_ref(),
            "instance sidecar",
            "the JSON sidecar `warpgrasp dataset` writes",
        )
    }

    /// The rigid pose (canonical frame to the instance's object frame).
    pub fn pose(&self) -> Isometry3<f64> {
        let [w, x, y, z] = self.rotation_wxyz;
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        Isometry3::from_parts(Translation3::from(Vector3::from(self.translation)), q)
    }
}

/// Generates instance `index` of `category` for the set seed `seed`. Deterministic: the same
/// arguments give the same instance, bit for bit.
pub fn generate_instance(category: &Category, seed: u64, index: u32) -> Instance {
    let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(seed, category.name, index));
    let values: Vec<f64> =
        category.parameters.iter().map(|r| r.min + (r.max - r.min) * rng.random::<f64>()).collect();
    let rotation = shoemake(rng.random(), rng.random(), rng.random());
    let translation = Vector3::from_fn(|_, _| POSE_TRANSLATION * (2.0 * rng.random::<f64>() - 1.0));
    let pose = Isometry3::from_parts(Translation3::from(translation), rotation);

    let template = template(category);
    let canonical = template.mesh.vertices();
    let mut raw = RawMesh {
        positions: canonical
            .iter()
            .map(|&p| {
                let q = pose * (category.deform)(&values, p);
                [q.x, q.y, q.z]
            })
            .collect(),
        faces: template.mesh.triangles().iter().map(|t| t.map(i64::from)).collect(),
        attributes: BTreeMap::new(),
    };
    raw.attributes.insert("part".into(), template.parts.iter().map(|&p| f64::from(p)).collect());
    for (k, name) in ["cx", "cy", "cz"].into_iter().enumerate() {
        raw.attributes.insert(name.into(), canonical.iter().map(|p: &Point3<f64>| p[k]).collect());
    }
    let mesh = raw.into_mesh().expect("a deformed template is a valid mesh");
    let q = rotation.into_inner();
    let info = InstanceInfo {
        category: category.name.into(),
        index,
        seed,
        parts: category.parts.iter().map(|&p| p.into()).collect(),
        parameters: category
            .parameters
            .iter()
            .zip(&values)
            .map(|(r, &v)| (r.name.into(), v))
            .collect(),
        translation: translation.into(),
        rotation_wxyz: [q.w, q.i, q.j, q.k],
    };
    Instance { mesh, info }
}

/// A uniformly random rotation from three uniform numbers in [0, 1) (Shoemake 1992).
fn shoemake(u1: f64, u2: f64, u3: f64) -> UnitQuaternion<f64> {
    use std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (TAU * u3).cos(),
        a * (TAU * u2).sin(),
        a * (TAU * u2).cos(),
        b * (TAU * u3).sin(),
    );
    UnitQuaternion::from_quaternion(q)
}

/// A stable 64-bit seed for one instance's random stream (FNV-1a over the ids).
fn stream_seed(seed: u64, category: &str, index: u32) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    let bytes = seed.to_le_bytes().into_iter().chain(category.bytes()).chain(index.to_le_bytes());
    for byte in bytes {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
    }
    hash
}
