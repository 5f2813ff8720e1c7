//! The hand's collision shapes as triangle meshes, for pictures and interchange files.

use nalgebra::Point3;

use super::convert::to_point;
use super::shapes::HandShapes;
use crate::geometry::Mesh;
use crate::hand::Kinematics;

/// Facets around a capsule, cylinder or ball.
const SUBDIVISIONS: u32 = 16;

/// Each link's collision shapes as one triangle mesh in the object frame (as of the last
/// `kinematics.update`), with the link index; links without shapes are left out.
pub fn link_meshes(shapes: &HandShapes, kinematics: &Kinematics) -> Vec<(usize, Mesh)> {
    let mut out = Vec::new();
    for (link, range) in shapes.by_link.iter().enumerate() {
        let mut vertices: Vec<Point3<f64>> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        for shape in &shapes.shapes[range.clone()] {
            let s = shape.shape.as_ref();
            let (v, t) = if let Some(c) = s.as_capsule() {
                c.to_trimesh(SUBDIVISIONS, SUBDIVISIONS / 2)
            } else if let Some(c) = s.as_cuboid() {
                c.to_trimesh()
            } else if let Some(b) = s.as_ball() {
                b.to_trimesh(SUBDIVISIONS, SUBDIVISIONS / 2)
            } else if let Some(c) = s.as_cylinder() {
                c.to_trimesh(SUBDIVISIONS)
            } else if let Some(c) = s.as_convex_polyhedron() {
                c.to_trimesh()
            } else {
                continue;
            };
            let frame = kinematics.link_pose(link) * shape.origin;
            let base = vertices.len() as u32;
            vertices.extend(v.into_iter().map(|p| frame * to_point(p)));
            triangles.extend(t.into_iter().map(|[a, b, c]| [a + base, b + base, c + base]));
        }
        if let Ok(mesh) = Mesh::new(vertices, triangles) {
            out.push((link, mesh));
        }
    }
    out
}
