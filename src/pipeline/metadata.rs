//! What a database's Parquet metadata says about the run that wrote it: the version, manifest,
//! seed, shard and settings, and the catalogue of its objects (hand, meshes and grasp files, by
//! the names its rows use), so that a database can be drawn or re-judged without its manifest.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::manifest::{GenerateManifest, SourceObject, TargetObject};
use super::units::Shard;
use crate::error::{Error, Result};
use crate::hand::Hand;
use crate::io::Units;
use crate::output::{part_files, read_metadata};

/// The metadata key of the catalogue (JSON).
const CATALOGUE: &str = "objects";

/// The metadata key of the actuated joints' URDF names, in the order of the `joints` column
/// (JSON list).
pub const JOINT_NAMES: &str = "joint_names";

/// What the `hand_pose` and `joints` columns mean, stored with every database.
const HAND_FRAME: &str = "hand_pose: the pose of the hand model's root link (the URDF's root, \
    the frame the URDF's joint origins start from) in the target object's frame, as x, y, z (m) \
    then the unit quaternion w, x, y, z; joints: the actuated joints' values (rad, or m for \
    prismatic joints) in the order of the joint_names metadata; mimic joints follow their \
    leaders as the URDF's <mimic> says";

/// The URDF names of `hand`'s actuated joints, in the order of its joint vector.
pub fn joint_names(hand: &Hand) -> Vec<String> {
    let mut names = vec![String::new(); hand.model.dof()];
    for joint in &hand.model.joints {
        if let (Some(dof), None) = (joint.dof, joint.mimic) {
            names[dof] = joint.name.clone();
        }
    }
    names
}

/// The files behind a database's names: the hand, and each source and target object's mesh
/// (and each source grasp's file), as the run read them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Catalogue {
    /// The hand description.
    pub hand: PathBuf,
    /// The length unit of the mesh files.
    pub units: Units,
    /// The source objects, by the names of the `source_object` column.
    pub sources: Vec<SourceObject>,
    /// The target objects, by the names of the `target_object` column.
    pub targets: Vec<TargetObject>,
}

impl Catalogue {
    /// The source object called `name`.
    pub fn source(&self, name: &str) -> Result<&SourceObject> {
        self.sources.iter().find(|s| s.name == name).ok_or_else(|| missing("source", name))
    }

    /// The target object called `name`.
    pub fn target(&self, name: &str) -> Result<&TargetObject> {
        self.targets.iter().find(|t| t.name == name).ok_or_else(|| missing("target", name))
    }
}

fn missing(kind: &'static str, name: &str) -> Error {
    Error::InvalidParameter {
        name: kind,
        detail: format!("the database's catalogue has no {kind} object {name:?}"),
    }
}

impl GenerateManifest {
    /// The manifest's objects.
    pub fn catalogue(&self) -> Catalogue {
        Catalogue {
            hand: self.hand.clone(),
            units: self.parameters.units,
            sources: self.sources.clone(),
            targets: self.targets.clone(),
        }
    }
}

/// The metadata key of the physics test's protocol (`[parameters.physics]`, JSON of
/// [`Physics`](super::Physics)).
pub const PHYSICS: &str = "physics";

/// The metadata key of the friction coefficient mu (`parameters.friction`).
pub const FRICTION: &str = "friction";

/// The metadata key of which candidates were simulated (`parameters.validate`).
pub const VALIDATE: &str = "validate";

/// The metadata key of the most candidates simulated per unit (`parameters.validate_limit`).
pub const VALIDATE_LIMIT: &str = "validate_limit";

/// The value of `key` in a database's key-value metadata (`output::read_metadata`), if present.
pub fn metadata_value<'a>(metadata: &'a [(String, String)], key: &str) -> Option<&'a str> {
    metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// The metadata `generate` and `transfer` write into every file of a database (`shard` is
/// [`Shard::ALL`] for a transfer).
pub fn run_metadata(
    manifest: &GenerateManifest,
    hand: &Hand,
    shard: Shard,
) -> Vec<(String, String)> {
    let catalogue =
        serde_json::to_string(&manifest.catalogue()).expect("paths and names serialise");
    let p = &manifest.parameters;
    let mut metadata = vec![("warpgrasp_version", env!("CARGO_PKG_VERSION").to_string())];
    if !manifest.path.as_os_str().is_empty() {
        metadata.push(("manifest", manifest.path.display().to_string()));
    }
    metadata.extend([
        ("manifest_hash", manifest.hash.clone()),
        ("seed", manifest.seed.to_string()),
        ("shard", format!("{}/{}", shard.index, shard.count)),
        ("parameters", format!("{p:?}")),
        ("selection", p.selection.name().to_string()),
        ("pregrasp", p.pregrasp.name().to_string()),
        (FRICTION, p.friction.to_string()),
        (VALIDATE, p.validate.name().to_string()),
        (VALIDATE_LIMIT, p.validate_limit.to_string()),
        (PHYSICS, serde_json::to_string(&p.physics).expect("numbers serialise")),
        ("hand", manifest.hand.display().to_string()),
        ("hand_name", hand.model.name.clone()),
        (JOINT_NAMES, serde_json::to_string(&joint_names(hand)).expect("names serialise")),
        ("hand_frame", HAND_FRAME.to_string()),
        (CATALOGUE, catalogue),
    ]);
    metadata.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The catalogue a database (an output folder or a part file) stores; for one written before
/// catalogues were stored, that of the manifest its metadata names.
pub fn read_catalogue(db: impl AsRef<Path>) -> Result<Catalogue> {
    read_catalogue_at(db.as_ref())
}

fn read_catalogue_at(db: &Path) -> Result<Catalogue> {
    let part = part_files(db)?.swap_remove(0);
    let metadata = read_metadata(&part)?;
    let value = |key: &str| metadata_value(&metadata, key);
    if let Some(json) = value(CATALOGUE) {
        return serde_json::from_str(json).map_err(|e| Error::InvalidFile {
            path: part.clone(),
            kind: "database",
            detail: format!("metadata {CATALOGUE:?}: {e}"),
        });
    }
    match value("manifest") {
        Some(manifest) => Ok(super::load_manifest(manifest)?.catalogue()),
        None => Err(Error::InvalidFile {
            path: part.clone(),
            kind: "database",
            detail: "its metadata names neither its objects nor a manifest; give the manifest"
                .into(),
        }),
    }
}
