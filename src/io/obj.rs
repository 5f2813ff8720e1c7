//! Wavefront OBJ through `tobj`: every object and group is merged into one mesh, polygons are
//! triangulated, points, lines and materials are ignored.

use std::io::Cursor;

use super::format::Malformed;
use crate::geometry::RawMesh;

/// Parses OBJ text into raw mesh data, or says what is malformed.
pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, Malformed> {
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj_buf(&mut Cursor::new(bytes), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| e.to_string())?;
    let mut raw = RawMesh::default();
    for model in models {
        let mesh = model.mesh;
        let offset = raw.positions.len() as i64;
        raw.positions.extend(mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        raw.faces.extend(
            mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]].map(|i| offset + i64::from(i))),
        );
    }
    Ok(raw)
}
