//! Part labels for meshes that carry none: a JSON sidecar naming a part for every vertex of
//! the mesh file, in the file's vertex order. The labels become the mesh's `part` vertex
//! attribute (what the default dataset's PLY files carry), as indices into the sidecar's part
//! names:
//!
//! ```json
//! { "parts": ["body", "handle"], "vertex_parts": [0, 0, 1, 0, 1] }
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::files::load_json;
use super::load::{finish_mesh, parse_mesh};
use super::options::LoadOptions;
use crate::error::{Error, Result};
use crate::geometry::Mesh;

/// A part-label sidecar.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartLabels {
    /// The part names.
    pub parts: Vec<String>,
    /// Per vertex of the mesh file, in file order: an index into `parts`.
    pub vertex_parts: Vec<u32>,
}

/// Reads a part-label sidecar; errors name the file and what is wrong.
pub fn load_part_labels(path: impl AsRef<Path>) -> Result<PartLabels> {
    let path = path.as_ref();
    let labels: PartLabels = load_json(
        path,
        "part labels",
        r#"{"parts": ["body", ...], "vertex_parts": [0, ...]} (one part index per mesh vertex)"#,
    )?;
    if let Some((vertex, part)) =
        labels.vertex_parts.iter().enumerate().find(|(_, p)| **p as usize >= labels.parts.len())
    {
        return Err(Error::InvalidFile {
            path: path.into(),
            kind: "part labels",
            detail: format!(
                "vertex {vertex} has part {part}, but only {} part names are given",
                labels.parts.len()
            ),
        });
    }
    Ok(labels)
}

/// Loads the mesh at `mesh` (as [`load_mesh`](super::load_mesh)) with the labels of the sidecar
/// at `labels` as its `part` attribute; the sidecar must label every vertex of the file.
pub fn load_labelled_mesh(
    mesh: impl AsRef<Path>,
    labels: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<(Mesh, PartLabels)> {
    let (mesh, labels_path) = (mesh.as_ref(), labels.as_ref());
    let labels = load_part_labels(labels_path)?;
    let mut raw = parse_mesh(mesh, options)?;
    if raw.positions.len() != labels.vertex_parts.len() {
        return Err(Error::InvalidFile {
            path: labels_path.into(),
            kind: "part labels",
            detail: format!(
                "it labels {} vertices, but {} has {}; label that mesh's vertices in file order",
                labels.vertex_parts.len(),
                mesh.display(),
                raw.positions.len()
            ),
        });
    }
    raw.attributes
        .insert("part".into(), labels.vertex_parts.iter().map(|&p| f64::from(p)).collect());
    Ok((finish_mesh(raw, mesh, options)?, labels))
}
