//! Stanford PLY, ASCII or binary, through `ply-rs-bw`.
//!
//! The `vertex` element must have `x`, `y` and `z`; every other scalar vertex property (normals,
//! texture coordinates, ground-truth labels, ...) becomes a per-vertex attribute of that name.
//! The `face` element's `vertex_indices` (or `vertex_index`) lists are triangulated as fans.

use std::io::Cursor;

use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};

use super::format::Malformed;
use crate::geometry::RawMesh;

/// Parses PLY bytes into raw mesh data, or says what is malformed.
pub(super) fn read(bytes: &[u8]) -> Result<RawMesh, Malformed> {
    let ply = Parser::<DefaultElement>::new()
        .read_ply(&mut Cursor::new(bytes))
        .map_err(crate::error::one_line)?;
    for (name, element) in &ply.header.elements {
        let found = ply.payload.get(name).map_or(0, Vec::len);
        if found != element.count {
            return Err(format!(
                "the header declares {} {name} elements but the data holds {found}",
                element.count
            )
            .into());
        }
    }
    let vertices =
        ply.payload.get("vertex").ok_or(Malformed::from("there is no vertex element"))?;
    let mut raw = RawMesh::default();
    raw.positions.reserve(vertices.len());
    for (index, vertex) in vertices.iter().enumerate() {
        let coordinate = |axis: &str| {
            vertex
                .get(axis)
                .and_then(scalar)
                .ok_or_else(|| format!("vertex {index} has no numeric {axis:?} property"))
        };
        raw.positions.push([coordinate("x")?, coordinate("y")?, coordinate("z")?]);
        for (name, property) in vertex {
            if let (false, Some(value)) =
                (matches!(name.as_str(), "x" | "y" | "z"), scalar(property))
            {
                raw.attributes.entry(name.clone()).or_default().push(value);
            }
        }
    }
    if let Some((name, values)) = raw.attributes.iter().find(|(_, v)| v.len() != vertices.len()) {
        return Err(format!(
            "vertex property {name:?} is present on {} of {} vertices",
            values.len(),
            vertices.len()
        )
        .into());
    }
    for (index, face) in ply.payload.get("face").into_iter().flatten().enumerate() {
        let list = face
            .get("vertex_indices")
            .or_else(|| face.get("vertex_index"))
            .and_then(index_list)
            .ok_or_else(|| format!("face {index} has no integer vertex_indices list"))?;
        if list.len() < 3 {
            return Err(format!(
                "face {index} has {} vertices; a face needs at least 3",
                list.len()
            )
            .into());
        }
        raw.faces.extend((1..list.len() - 1).map(|k| [list[0], list[k], list[k + 1]]));
    }
    Ok(raw)
}

/// A scalar property as `f64`, or `None` for a list.
fn scalar(property: &Property) -> Option<f64> {
    Some(match *property {
        Property::Char(v) => v.into(),
        Property::UChar(v) => v.into(),
        Property::Short(v) => v.into(),
        Property::UShort(v) => v.into(),
        Property::Int(v) => v.into(),
        Property::UInt(v) => v.into(),
        Property::Float(v) => v.into(),
        Property::Double(v) => v,
        _ => return None,
    })
}

/// An integer list property as `i64`s, or `None` for a scalar or a float list.
fn index_list(property: &Property) -> Option<Vec<i64>> {
    fn widen<T: Copy + Into<i64>>(values: &[T]) -> Vec<i64> {
        values.iter().map(|&v| v.into()).collect()
    }
    Some(match property {
        Property::ListChar(v) => widen(v),
        Property::ListUChar(v) => widen(v),
        Property::ListShort(v) => widen(v),
        Property::ListUShort(v) => widen(v),
        Property::ListInt(v) => widen(v),
        Property::ListUInt(v) => widen(v),
        _ => return None,
    })
}
