//! Reading a dataset folder back (`warpgrasp dataset generate`'s output: PLY instances with JSON
//! sidecars): its instances grouped by category, each turned back into its canonical pose.

use std::path::{Path, PathBuf};

use super::categories::CATEGORIES;
use super::instance::InstanceInfo;
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::io::{LoadOptions, load_mesh};

/// The instances of one category of a dataset folder, in their canonical pose.
#[derive(Debug, Clone)]
pub struct CategoryInstances {
    /// The category.
    pub category: String,
    /// Its instances, by file name.
    pub meshes: Vec<Mesh>,
}

/// The instances of the dataset folder `dir` (every `.ply` with its `.json` sidecar), grouped
/// by category in the order of [`CATEGORIES`] (unknown categories last), each in its canonical
/// pose; and the number of instances read.
pub fn load_dataset_folder(dir: &Path) -> Result<(Vec<CategoryInstances>, usize)> {
    let entries =
        std::fs::read_dir(dir).map_err(|source| Error::Io { path: dir.into(), source })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ply"))
        .collect();
    files.sort();
    let mut rows: Vec<CategoryInstances> = Vec::new();
    for path in &files {
        let mesh = load_mesh(path, &LoadOptions::default())?;
        let info = InstanceInfo::load(path.with_extension("json"))?;
        let mesh = mesh.transformed(&info.pose().inverse());
        match rows.iter_mut().find(|r| r.category == info.category) {
            Some(row) => row.meshes.push(mesh),
            None => {
                rows.push(CategoryInstances { category: info.category.clone(), meshes: vec![mesh] })
            }
        }
    }
    let rank = |c: &str| CATEGORIES.iter().position(|k| k.name == c).unwrap_or(usize::MAX);
    rows.sort_by_key(|r| rank(&r.category));
    Ok((rows, files.len()))
}
