//! Consistent, outward face orientation.
//!
//! Faces are flipped to agree with their neighbours across every manifold edge (breadth-first
//! over each connected piece), then each piece is turned inside out if its signed volume, taken
//! about the piece's own centroid, is negative. For a closed piece that is exact; for an open one
//! (a scan with holes) it is the natural extension and leaves a flat sheet as it is.

use std::collections::VecDeque;

use nalgebra::{Point3, Vector3};

use super::soup::Soup;
use super::topology::EdgeTable;

/// For each triangle, whether it must be flipped to make the mesh consistently outward.
pub(super) fn outward_flips(mesh: Soup<'_>) -> Vec<bool> {
    let n = mesh.triangles().len();
    // Neighbours across manifold edges, with whether the two traverse the edge the same way.
    let mut neighbours: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
    for group in EdgeTable::new(mesh).groups() {
        if let [a, b] = group {
            let same = a.forward == b.forward;
            neighbours[a.face as usize].push((b.face, same));
            neighbours[b.face as usize].push((a.face, same));
        }
    }

    let mut flip = vec![false; n];
    let mut seen = vec![false; n];
    let mut queue = VecDeque::new();
    let mut piece = Vec::new();
    for start in 0..n {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        queue.push_back(start);
        piece.clear();
        while let Some(f) = queue.pop_front() {
            piece.push(f);
            for &(g, same) in &neighbours[f] {
                let g = g as usize;
                if !seen[g] {
                    seen[g] = true;
                    flip[g] = flip[f] ^ same;
                    queue.push_back(g);
                }
            }
        }
        if signed_volume(mesh, &piece, &flip) < 0.0 {
            for &f in &piece {
                flip[f] = !flip[f];
            }
        }
    }
    flip
}

/// Six times the signed volume enclosed by `faces` (with `flip` applied), about their centroid.
fn signed_volume(mesh: Soup<'_>, faces: &[usize], flip: &[bool]) -> f64 {
    let centroid =
        faces.iter().flat_map(|&f| mesh.corners(f)).fold(Vector3::zeros(), |sum, p| sum + p.coords)
            / (3 * faces.len()) as f64;
    let origin = Point3::from(centroid);
    faces
        .iter()
        .map(|&f| {
            let [a, b, c] = mesh.corners(f).map(|p| p - origin);
            let v = a.dot(&b.cross(&c));
            if flip[f] { -v } else { v }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use crate::geometry::{Mesh, primitives};

    fn scrambled(mesh: &Mesh, every: usize) -> Mesh {
        let mut triangles = mesh.triangles().to_vec();
        for t in triangles.iter_mut().step_by(every) {
            t.swap(1, 2);
        }
        Mesh::new(mesh.vertices().to_vec(), triangles).unwrap()
    }

    #[test]
    fn scrambled_and_inverted_spheres_come_back_outward() {
        let sphere = primitives::icosphere(1.0, 2);
        for every in [1, 2, 3, 7] {
            let mut mesh = scrambled(&sphere, every);
            mesh.orient_outward();
            assert!(mesh.topology().is_watertight());
            assert_eq!(mesh.triangles(), sphere.triangles(), "every {every}");
        }
    }

    #[test]
    fn an_outward_mesh_is_left_alone() {
        let mut cube = primitives::cuboid([0.2, 0.1, 0.3]);
        assert_eq!(cube.orient_outward(), 0);
        assert_eq!(cube.repairs().flipped_faces, 0);
    }
}
