//! Writing meshes as binary little-endian PLY, atomically and byte for byte reproducibly.

use std::path::Path;

use super::files::write_atomically;
use crate::error::Result;
use crate::geometry::Mesh;

/// Writes `mesh` to `path` as binary little-endian PLY: float `x y z`, then every per-vertex
/// attribute in name order (as `uchar` when all its values are integers in 0..=255, else as
/// `float`), then the triangles as `uchar 3, int` lists. `comments` become header comments.
///
/// The file appears atomically: the data goes to a temporary file beside it, which is renamed
/// over `path` once complete.
pub fn write_ply(path: impl AsRef<Path>, mesh: &Mesh, comments: &[String]) -> Result<()> {
    write_ply_at(path.as_ref(), mesh, comments)
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn write_ply_at(path: &Path, mesh: &Mesh, comments: &[String]) -> Result<()> {
    let attributes: Vec<(&String, &Vec<f64>, bool)> = mesh
        .attributes()
        .iter()
        .map(|(name, values)| {
            let small = values.iter().all(|&v| v.fract() == 0.0 && (0.0..=255.0).contains(&v));
            (name, values, small)
        })
        .collect();
    let mut out = Vec::new();
    out.extend_from_slice(b"ply\nformat binary_little_endian 1.0\n");
    for comment in comments {
        out.extend_from_slice(format!("comment {}\n", comment.replace('\n', " ")).as_bytes());
    }
    out.extend_from_slice(format!("element vertex {}\n", mesh.vertices().len()).as_bytes());
    out.extend_from_slice(b"property float x\nproperty float y\nproperty float z\n");
    for (name, _, small) in &attributes {
        let kind = if *small { "uchar" } else { "float" };
        out.extend_from_slice(format!("property {kind} {name}\n").as_bytes());
    }
    out.extend_from_slice(format!("element face {}\n", mesh.triangles().len()).as_bytes());
    out.extend_from_slice(b"property list uchar int vertex_indices\nend_header\n");
    for (i, p) in mesh.vertices().iter().enumerate() {
        for c in [p.x, p.y, p.z] {
            out.extend_from_slice(&(c as f32).to_le_bytes());
        }
        for (_, values, small) in &attributes {
            if *small {
                out.push(values[i] as u8);
            } else {
                out.extend_from_slice(&(values[i] as f32).to_le_bytes());
            }
        }
    }
    for t in mesh.triangles() {
        out.push(3);
        for &i in t {
            out.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    write_atomically(path, &out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RawMesh;
    use crate::io::{LoadOptions, load_mesh};

    #[test]
    fn a_written_mesh_reads_back_with_its_attributes() {
        let cube = crate::geometry::primitives::cuboid([0.1, 0.2, 0.3]);
        let mut raw = RawMesh {
            positions: cube.vertices().iter().map(|p| [p.x, p.y, p.z]).collect(),
            faces: cube.triangles().iter().map(|t| t.map(i64::from)).collect(),
            ..Default::default()
        };
        raw.attributes.insert("part".into(), (0..8).map(|i| (i % 3) as f64).collect());
        raw.attributes.insert("cx".into(), (0..8).map(|i| i as f64 * 0.25 - 0.3).collect());
        let mesh = raw.into_mesh().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cube.ply");
        write_ply(&path, &mesh, &["made by a test".into()]).unwrap();
        let back = load_mesh(&path, &LoadOptions::default()).unwrap();
        assert_eq!(back.triangles(), mesh.triangles());
        assert_eq!(back.attribute("part"), mesh.attribute("part"));
        for (a, b) in back.attribute("cx").unwrap().iter().zip(mesh.attribute("cx").unwrap()) {
            assert!((a - b).abs() < 1e-7);
        }
        let text = std::fs::read(&path).unwrap();
        assert!(text.windows(14).any(|w| w == b"property uchar"));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    }
}
