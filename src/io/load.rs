//! The entry points: read a file (or bytes), parse it by format, validate, scale and orient.

use std::path::Path;

use crate::error::{Error, Result};
use crate::geometry::{Mesh, RawMesh};

use super::format::Malformed;
use super::options::{LoadOptions, Orientation};
use super::{obj, ply, stl};
use crate::error::MeshFormat;

/// Loads a triangle mesh from an OBJ, STL or PLY file, chosen by extension.
///
/// Coordinates are converted to metres by `options.units` and faces oriented outward unless
/// `options.orientation` says otherwise. Degenerate faces are dropped with a warning (counted in
/// [`Mesh::repairs`]). Errors name the file: missing or unreadable, unknown extension, malformed
/// or truncated data, non-finite coordinates, face indices out of range, no triangles.
///
/// ```
/// use warpgrasp::io::{LoadOptions, load_mesh};
///
/// let mesh = load_mesh("tests/fixtures/cube.obj", &LoadOptions::default())?;
/// assert_eq!(mesh.triangles().len(), 12);
/// # Ok::<(), warpgrasp::Error>(())
/// ```
pub fn load_mesh(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Mesh> {
    let path = path.as_ref();
    let format = MeshFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.into(), source })?;
    load_mesh_from_bytes(&bytes, format, path, options)
}

/// Like [`load_mesh`], for data already in memory; `name` is used in messages only.
pub fn load_mesh_from_bytes(
    bytes: &[u8],
    format: MeshFormat,
    name: &Path,
    options: &LoadOptions,
) -> Result<Mesh> {
    finish_mesh(parse_bytes(bytes, format, name, options)?, name, options)
}

/// Reads and parses the file at `path` into its raw data, scaled to metres.
pub(super) fn parse_mesh(path: &Path, options: &LoadOptions) -> Result<RawMesh> {
    let format = MeshFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.into(), source })?;
    parse_bytes(&bytes, format, path, options)
}

fn parse_bytes(
    bytes: &[u8],
    format: MeshFormat,
    name: &Path,
    options: &LoadOptions,
) -> Result<RawMesh> {
    let parsed = match format {
        MeshFormat::Obj => obj::read(bytes),
        MeshFormat::Stl => stl::read(bytes),
        MeshFormat::Ply => ply::read(bytes),
    };
    let mut raw = parsed.map_err(|Malformed(detail)| Error::Malformed {
        path: name.into(),
        format,
        detail,
    })?;
    let scale = options.units.metres_per_unit();
    if scale != 1.0 {
        for p in &mut raw.positions {
            *p = p.map(|c| c * scale);
        }
    }
    Ok(raw)
}

/// Validates raw data into a mesh and orients it as `options` say.
pub(super) fn finish_mesh(raw: RawMesh, name: &Path, options: &LoadOptions) -> Result<Mesh> {
    let mut mesh =
        raw.into_mesh().map_err(|problem| Error::InvalidMesh { path: name.into(), problem })?;
    let degenerate = mesh.repairs().degenerate_faces;
    if degenerate > 0 {
        tracing::warn!(file = %name.display(), "dropped {degenerate} degenerate (zero-area) faces");
    }
    if options.orientation == Orientation::Outward {
        let flipped = mesh.orient_outward();
        if flipped > 0 {
            tracing::info!(file = %name.display(), "flipped {flipped} faces to face outward");
        }
    }
    Ok(mesh)
}
