//! Dataset manifests: which instances of which categories make a set, and writing them.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::instance::generate_instance;
use crate::error::{Error, Result};
use crate::io::{write_atomically, write_ply};

/// A set of instances of one category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetSet {
    /// The category's name.
    pub category: String,
    /// How many instances (indices 0 to count - 1).
    pub count: u32,
    /// The set's seed.
    pub seed: u64,
    /// Put before every file name of the set (`dev_` gives `dev_bottle_00.ply`), so that a
    /// set's instances never share a name with another set's; default none.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub prefix: String,
}

impl DatasetSet {
    /// A prefix is part of a file name: letters, digits, `_`, `-` and `.` only.
    fn check_prefix(&self) -> Result<()> {
        let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
        if self.prefix.chars().all(allowed) {
            return Ok(());
        }
        Err(Error::InvalidParameter {
            name: "prefix",
            detail: format!(
                "{:?} is not part of a file name; use letters, digits, '_', '-' and '.'",
                self.prefix
            ),
        })
    }
}

/// A dataset manifest (TOML): a list of `[[set]]` tables.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetManifest {
    /// The sets, in order.
    pub set: Vec<DatasetSet>,
}

impl DatasetManifest {
    /// Reads a manifest, checking every category name.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        Self::load_at(path.as_ref())
    }

    // The body, not generic over the path type: compiled once, here, not again in every
    // crate that calls it.
    fn load_at(path: &Path) -> Result<Self> {
        let manifest: Self = crate::io::load_toml(path, "dataset manifest")?;
        for set in &manifest.set {
            set.check_prefix().map_err(|e| Error::InvalidFile {
                path: path.into(),
                kind: "dataset manifest",
                detail: e.to_string(),
            })?;
            super::category(&set.category).map_err(|e| Error::InvalidFile {
                path: path.into(),
                kind: "dataset manifest",
                detail: e.to_string(),
            })?;
        }
        Ok(manifest)
    }

    /// Writes every instance as `{prefix}{category}_{index:02}.ply` with a `.json` sidecar into `dir`
    /// (created if missing) and returns the PLY paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.into(), source })?;
        let mut written = Vec::new();
        for set in &self.set {
            set.check_prefix()?;
            let category = super::category(&set.category)?;
            for index in 0..set.count {
                let instance = generate_instance(category, set.seed, index);
                let stem = format!("{}{}_{index:02}", set.prefix, category.name);
                let ply = dir.join(format!("{stem}.ply"));
                let comments = [
                    format!(
                        "warpgrasp dataset instance {stem}: category {}, seed {}",
                        category.name, set.seed
                    ),
                    format!("parts {}", category.parts.join(" ")),
                ];
                write_ply(&ply, &instance.mesh, &comments)?;
                let json =
                    serde_json::to_string_pretty(&instance.info).expect("the sidecar serialises");
                write_atomically(
                    &dir.join(format!("{stem}.json")),
                    format!("{json}\n").as_bytes(),
                )?;
                written.push(ply);
            }
        }
        Ok(written)
    }
}
