//! STL, binary or ASCII, through `stl_io`, which welds bitwise-identical corners into shared
//! vertices. The per-face normals stored in the file are ignored: winding decides.

use std::io::Cursor;

use super::format::Malformed;
use crate::geometry::RawMesh;

/// Parses STL bytes into raw mesh data, or says what is malformed.
pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, Malformed> {
    let mesh = stl_io::read_stl(&mut Cursor::new(bytes)).map_err(|e| match e.kind() {
        std::io::ErrorKind::UnexpectedEof => format!("the data ends early ({e})"),
        _ => e.to_string(),
    })?;
    Ok(RawMesh {
        positions: mesh.vertices.iter().map(|v| v.0.map(f64::from)).collect(),
        faces: mesh.faces.iter().map(|f| f.vertices.map(|i| i as i64)).collect(),
        attributes: Default::default(),
    })
}
