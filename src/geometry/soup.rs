//! A borrowed view of a mesh's vertices and triangles: what the whole-mesh computations
//! (topology, orientation, mass properties) read, so that they need not know [`Mesh`], which
//! calls them.
//!
//! [`Mesh`]: super::Mesh

use nalgebra::Point3;

use super::bounds::Aabb;

/// Vertices (m) and triangles (vertex indices, counter-clockwise seen from outside once
/// oriented) of a mesh.
#[derive(Debug, Clone, Copy)]
pub(super) struct Soup<'a> {
    vertices: &'a [Point3<f64>],
    triangles: &'a [[u32; 3]],
}

impl<'a> Soup<'a> {
    /// The view of `vertices` and `triangles`, whose indices are in range.
    pub(super) fn new(vertices: &'a [Point3<f64>], triangles: &'a [[u32; 3]]) -> Self {
        Self { vertices, triangles }
    }

    pub(super) fn vertices(&self) -> &'a [Point3<f64>] {
        self.vertices
    }

    pub(super) fn triangles(&self) -> &'a [[u32; 3]] {
        self.triangles
    }

    /// The three corners of triangle `face`.
    pub(super) fn corners(&self, face: usize) -> [Point3<f64>; 3] {
        self.triangles[face].map(|i| self.vertices[i as usize])
    }

    /// The vertices' bounding box.
    pub(super) fn bounds(&self) -> Aabb {
        Aabb::from_points(self.vertices).expect("a mesh has at least one triangle")
    }
}
