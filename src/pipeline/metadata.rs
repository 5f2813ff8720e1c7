//! What a database's Parquet metadata says about the run that wrote it ([`RunMetadata`]): the
//! version, manifest, seed, shard and parameters (JSON of [`Parameters`]), and the catalogue of its objects (hand, meshes and grasp files, by the names
//! its rows use), so that a database can be drawn, re-judged or resumed without its manifest.
//! Every key is a constant of [`keys`]; nothing else spells one.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::manifest::{GenerateManifest, Parameters, SourceObject, TargetObject};
use super::plan::Shard;
use crate::error::{Error, Result};
use crate::hand::Hand;
use crate::io::Units;
use crate::output::{part_files, read_metadata};

/// The metadata's keys.
pub mod keys {
    /// The warpgrasp version that wrote the file.
    pub const VERSION: &str = "warpgrasp_version";
    /// The manifest's path (absent for `transfer`'s one-transfer manifests).
    pub const MANIFEST: &str = "manifest";
    /// A hash of the manifest's text (hex).
    pub const MANIFEST_HASH: &str = "manifest_hash";
    /// The run seed.
    pub const SEED: &str = "seed";
    /// The shard, `I/N`.
    pub const SHARD: &str = "shard";
    /// Every stage parameter (JSON of [`Parameters`](crate::pipeline::Parameters)).
    pub const PARAMETERS: &str = "parameters";
    /// `parameters.selection`'s name.
    pub const SELECTION: &str = "selection";
    /// `parameters.pregrasp`'s name.
    pub const PREGRASP: &str = "pregrasp";
    /// The friction coefficient mu (`parameters.friction`).
    pub const FRICTION: &str = "friction";
    /// Which candidates were simulated (`parameters.validate`).
    pub const VALIDATE: &str = "validate";
    /// The most candidates simulated per unit (`parameters.validate_limit`).
    pub const VALIDATE_LIMIT: &str = "validate_limit";
    /// The physics test's protocol (`[parameters.physics]`, JSON of
    /// [`Physics`](crate::pipeline::Physics)).
    pub const PHYSICS: &str = "physics";
    /// The hand description's path.
    pub const HAND: &str = "hand";
    /// The hand model's name (the URDF's robot name).
    pub const HAND_NAME: &str = "hand_name";
    /// The actuated joints' URDF names, in the order of the `joints` column (JSON list).
    pub const JOINT_NAMES: &str = "joint_names";
    /// What the `hand_pose` and `joints` columns mean.
    pub const HAND_FRAME: &str = "hand_frame";
    /// The catalogue of the objects (JSON of [`Catalogue`](crate::pipeline::Catalogue)).
    pub const CATALOGUE: &str = "objects";
}

use keys::CATALOGUE;
pub use keys::{FRICTION, JOINT_NAMES, PHYSICS, VALIDATE, VALIDATE_LIMIT};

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

/// The value of `key` in a database's key-value metadata (`output::read_metadata`), if present.
pub fn metadata_value<'a>(metadata: &'a [(String, String)], key: &str) -> Option<&'a str> {
    metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// What `generate` and `transfer` write into the metadata of every file of a database.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetadata {
    /// The manifest's path (`None` for a one-transfer manifest, which has no file).
    pub manifest: Option<PathBuf>,
    /// A hash of the manifest's text.
    pub manifest_hash: String,
    /// The run seed.
    pub seed: u64,
    /// The shard ([`Shard::ALL`] for a transfer).
    pub shard: Shard,
    /// Every stage parameter.
    pub parameters: Parameters,
    /// The hand description.
    pub hand: PathBuf,
    /// The hand model's name.
    pub hand_name: String,
    /// The actuated joints' URDF names, in the order of the `joints` column.
    pub joint_names: Vec<String>,
    /// The objects behind the rows' names.
    pub catalogue: Catalogue,
}

impl RunMetadata {
    /// The metadata of the run of `manifest`'s `shard` with `hand`.
    pub fn new(manifest: &GenerateManifest, hand: &Hand, shard: Shard) -> Self {
        Self {
            manifest: Some(manifest.path.clone()).filter(|p| !p.as_os_str().is_empty()),
            manifest_hash: manifest.hash.clone(),
            seed: manifest.seed,
            shard,
            parameters: manifest.parameters.clone(),
            hand: manifest.hand.clone(),
            hand_name: hand.model.name.clone(),
            joint_names: joint_names(hand),
            catalogue: manifest.catalogue(),
        }
    }

    /// The key-value pairs written (each key of [`keys`]): the settings a reader without
    /// warpgrasp wants as plain values (selection, friction, ...) beside the JSON of them all.
    pub fn pairs(&self) -> Vec<(String, String)> {
        let p = &self.parameters;
        let mut pairs = vec![(keys::VERSION, env!("CARGO_PKG_VERSION").to_string())];
        if let Some(manifest) = &self.manifest {
            pairs.push((keys::MANIFEST, manifest.display().to_string()));
        }
        pairs.extend([
            (keys::MANIFEST_HASH, self.manifest_hash.clone()),
            (keys::SEED, self.seed.to_string()),
            (keys::SHARD, format!("{}/{}", self.shard.index, self.shard.count)),
            (keys::PARAMETERS, json(p)),
            (keys::SELECTION, p.selection.name().to_string()),
            (keys::PREGRASP, p.pregrasp.name().to_string()),
            (keys::FRICTION, p.friction.to_string()),
            (keys::VALIDATE, p.validate.name().to_string()),
            (keys::VALIDATE_LIMIT, p.validate_limit.to_string()),
            (keys::PHYSICS, json(&p.physics)),
            (keys::HAND, self.hand.display().to_string()),
            (keys::HAND_NAME, self.hand_name.clone()),
            (keys::JOINT_NAMES, json(&self.joint_names)),
            (keys::HAND_FRAME, HAND_FRAME.to_string()),
            (keys::CATALOGUE, json(&self.catalogue)),
        ]);
        pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
    }

    /// Whether a file with the metadata `pairs` was written by the same manifest with the same
    /// parameters: what `--resume` asks of a checkpoint before it reuses it. The parameters are
    /// compared as their JSON (serialising is exact and deterministic, where reading a float
    /// back need not be), or, for a checkpoint of a warpgrasp that stored their Debug text, as
    /// that text.
    pub fn same_run(&self, pairs: &[(String, String)]) -> bool {
        let hash = metadata_value(pairs, keys::MANIFEST_HASH);
        let stored = metadata_value(pairs, keys::PARAMETERS);
        let parameters = stored.is_some_and(|stored| {
            stored == json(&self.parameters) || stored == format!("{:?}", self.parameters)
        });
        hash == Some(self.manifest_hash.as_str()) && parameters
    }
}

/// JSON of one of the metadata's values, which are plain data that always serialise.
fn json<T: Serialize + ?Sized>(value: &T) -> String {
    serde_json::to_string(value).expect("plain data serialises")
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
    match value(keys::MANIFEST) {
        Some(manifest) => Ok(super::load_manifest(manifest)?.catalogue()),
        None => Err(Error::InvalidFile {
            path: part.clone(),
            kind: "database",
            detail: "its metadata names neither its objects nor a manifest; give the manifest"
                .into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{EarlyStop, ValidateMode};

    fn metadata(parameters: Parameters) -> RunMetadata {
        RunMetadata {
            manifest: None,
            manifest_hash: "abc".into(),
            seed: 3,
            shard: Shard::ALL,
            parameters,
            hand: "hand.toml".into(),
            hand_name: "hand".into(),
            joint_names: Vec::new(),
            catalogue: Catalogue {
                hand: "hand.toml".into(),
                units: Units::Metres,
                sources: Vec::new(),
                targets: Vec::new(),
            },
        }
    }

    /// A checkpoint of the same parameters is reused, whatever their values (floats with 17
    /// significant digits, options set, enums), also one written with their Debug text; one of
    /// other parameters or another manifest is not.
    #[test]
    fn a_run_knows_its_own_checkpoints() {
        let parameters = Parameters {
            friction: 0.945_270_695_553_922_3,
            validate: ValidateMode::Fc,
            early_stop: Some(EarlyStop { f_c: Some(20.0), ..EarlyStop::default() }),
            max_mesh_mb: 512.0,
            units: Units::Millimetres,
            ..Parameters::default()
        };
        let run = metadata(parameters.clone());
        assert!(run.same_run(&run.pairs()));
        let debug = [
            (keys::MANIFEST_HASH.to_string(), "abc".to_string()),
            (keys::PARAMETERS.to_string(), format!("{parameters:?}")),
        ];
        assert!(run.same_run(&debug));
        let other = metadata(Parameters { friction: 0.5, ..parameters.clone() });
        assert!(!run.same_run(&other.pairs()));
        let elsewhere = RunMetadata { manifest_hash: "abd".into(), ..metadata(parameters) };
        assert!(!run.same_run(&elsewhere.pairs()));
        assert!(!run.same_run(&[]));
    }
}
