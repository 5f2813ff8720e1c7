//! Edge topology of a triangle mesh: is it closed, is its winding consistent, how many pieces.
//!
//! Vertices at bitwise-identical positions are welded first, so that a mesh stored with one
//! vertex per face corner (as STL and many scans are) is judged by its geometry, not its indexing.

use std::collections::HashMap;

use serde::Serialize;

use super::soup::Soup;

/// Edge statistics of a mesh, after welding coincident vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Topology {
    /// Distinct vertex positions.
    pub welded_vertices: usize,
    /// Distinct undirected edges.
    pub edges: usize,
    /// Edges used by exactly one triangle: the rims of holes.
    pub boundary_edges: usize,
    /// Edges used by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges shared by two triangles that traverse it in the same direction (inconsistent
    /// winding).
    pub misoriented_edges: usize,
    /// Connected pieces (triangles connected through shared edges).
    pub components: usize,
}

impl Topology {
    /// Every edge has exactly two triangles: the surface has no holes or fins.
    pub fn is_closed(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0
    }

    /// Closed and consistently wound: the mesh bounds a solid, so its volume is meaningful.
    pub fn is_watertight(&self) -> bool {
        self.is_closed() && self.misoriented_edges == 0
    }

    /// Computes the topology of `mesh` (use [`Mesh::topology`], which caches it).
    pub(super) fn of(mesh: Soup<'_>) -> Self {
        let table = EdgeTable::new(mesh);
        let mut pieces = UnionFind::new(mesh.triangles().len());
        let (mut boundary, mut non_manifold, mut misoriented) = (0, 0, 0);
        for group in table.groups() {
            match group {
                [_] => boundary += 1,
                [a, b] => {
                    if a.forward == b.forward {
                        misoriented += 1;
                    }
                }
                _ => non_manifold += 1,
            }
            for pair in group.windows(2) {
                pieces.union(pair[0].face as usize, pair[1].face as usize);
            }
        }
        Self {
            welded_vertices: table.welded_vertices,
            edges: table.groups().count(),
            boundary_edges: boundary,
            non_manifold_edges: non_manifold,
            misoriented_edges: misoriented,
            components: pieces.count_roots(),
        }
    }
}

/// One triangle's use of an undirected edge.
#[derive(Debug, Clone, Copy)]
pub(super) struct HalfEdge {
    /// The undirected edge, as (smaller, larger) welded vertex index.
    key: (u32, u32),
    /// The triangle.
    pub face: u32,
    /// Whether the triangle traverses the edge from the smaller to the larger index.
    pub forward: bool,
}

/// Every triangle edge, sorted so that the uses of one undirected edge are adjacent.
pub(super) struct EdgeTable {
    half_edges: Vec<HalfEdge>,
    welded_vertices: usize,
}

impl EdgeTable {
    pub(super) fn new(mesh: Soup<'_>) -> Self {
        let mut weld: HashMap<[u64; 3], u32> = HashMap::with_capacity(mesh.vertices().len());
        let welded: Vec<u32> = mesh
            .vertices()
            .iter()
            .map(|p| {
                let next = weld.len() as u32;
                // +0.0 turns -0.0 into 0.0 so that both weld together.
                *weld.entry([p.x, p.y, p.z].map(|c| (c + 0.0).to_bits())).or_insert(next)
            })
            .collect();
        let mut half_edges = Vec::with_capacity(3 * mesh.triangles().len());
        for (face, t) in mesh.triangles().iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (welded[t[k] as usize], welded[t[(k + 1) % 3] as usize]);
                half_edges.push(HalfEdge {
                    key: (a.min(b), a.max(b)),
                    face: face as u32,
                    forward: a < b,
                });
            }
        }
        half_edges.sort_unstable_by_key(|h| (h.key, h.face));
        Self { half_edges, welded_vertices: weld.len() }
    }

    /// The uses of each undirected edge, one slice per edge.
    pub(super) fn groups(&self) -> impl Iterator<Item = &[HalfEdge]> {
        self.half_edges.chunk_by(|a, b| a.key == b.key)
    }
}

/// Disjoint sets over `0..n` with path halving.
struct UnionFind(Vec<usize>);

impl UnionFind {
    fn new(n: usize) -> Self {
        Self((0..n).collect())
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        self.0[a.max(b)] = a.min(b);
    }

    fn count_roots(&mut self) -> usize {
        (0..self.0.len()).filter(|&i| self.find(i) == i).count()
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::{Mesh, primitives};

    #[test]
    fn a_cube_is_watertight_with_the_euler_counts() {
        let t = *primitives::cuboid([1.0, 1.0, 1.0]).topology();
        assert_eq!((t.welded_vertices, t.edges, t.components), (8, 18, 1));
        assert!(t.is_watertight());
    }

    #[test]
    fn removing_a_face_opens_the_surface() {
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        let mut triangles = cube.triangles().to_vec();
        triangles.pop();
        let open = Mesh::new(cube.vertices().to_vec(), triangles).unwrap();
        let t = open.topology();
        assert_eq!(t.boundary_edges, 3);
        assert!(!t.is_closed());
    }

    #[test]
    fn one_flipped_face_is_three_misoriented_edges() {
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        let mut triangles = cube.triangles().to_vec();
        triangles[0].swap(1, 2);
        let t = *Mesh::new(cube.vertices().to_vec(), triangles).unwrap().topology();
        assert_eq!(t.misoriented_edges, 3);
        assert!(t.is_closed() && !t.is_watertight());
    }

    #[test]
    fn unwelded_corners_still_form_a_closed_surface_and_two_bodies_are_two_components() {
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        // One vertex per corner of every face, as STL stores it, plus a far copy.
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for offset in [0.0, 5.0] {
            for f in 0..cube.triangles().len() {
                for p in cube.corners(f) {
                    triangles.push(vertices.len() as u32);
                    vertices.push(p + nalgebra::Vector3::new(offset, 0.0, 0.0));
                }
            }
        }
        let triangles = triangles.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let t = *Mesh::new(vertices, triangles).unwrap().topology();
        assert!(t.is_watertight());
        assert_eq!((t.welded_vertices, t.components), (16, 2));
    }
}
