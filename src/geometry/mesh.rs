//! The triangle mesh every stage works on, and its validated construction.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use super::bounds::Aabb;
use super::mass::MassProperties;
use super::orient;
use super::soup::Soup;
use super::topology::Topology;
use crate::error::MeshError;

/// A face is degenerate, and dropped, when twice its area is at most this fraction of its longest
/// edge squared: its corners are collinear up to floating-point rounding.
const DEGENERATE_RELATIVE_AREA: f64 = 1e-12;

/// Mesh data as a file gave it, before validation: positions in metres, faces as signed indices
/// (so that a negative or out-of-range index can be reported rather than wrapped), and per-vertex
/// attributes by name.
#[derive(Debug, Clone, Default)]
pub struct RawMesh {
    /// Vertex positions (m).
    pub positions: Vec<[f64; 3]>,
    /// Triangles as zero-based vertex indices.
    pub faces: Vec<[i64; 3]>,
    /// Extra per-vertex values by name (for example PLY's `nx` or a ground-truth label), one value
    /// per entry of `positions`.
    pub attributes: BTreeMap<String, Vec<f64>>,
}

impl RawMesh {
    /// Validates the data and builds a [`Mesh`].
    ///
    /// Errors on a non-finite coordinate, a face index out of range, an attribute of the wrong
    /// length or no face with non-zero area. Degenerate faces (collinear corners, see
    /// [`MeshRepairs::degenerate_faces`]) are dropped and vertices no face uses are removed
    /// (attributes follow their vertices); both are counted in [`Mesh::repairs`].
    pub fn into_mesh(self) -> Result<Mesh, MeshError> {
        let vertex_count = self.positions.len();
        if vertex_count > u32::MAX as usize {
            return Err(MeshError::TooManyVertices(vertex_count));
        }
        if let Some((index, p)) =
            self.positions.iter().enumerate().find(|(_, p)| p.iter().any(|c| !c.is_finite()))
        {
            return Err(MeshError::NonFiniteVertex { index, coordinates: *p });
        }
        if let Some((name, values)) = self.attributes.iter().find(|(_, v)| v.len() != vertex_count)
        {
            return Err(MeshError::AttributeLength {
                name: name.clone(),
                len: values.len(),
                vertex_count,
            });
        }
        let positions: Vec<Point3<f64>> = self.positions.iter().map(|&p| p.into()).collect();

        let mut triangles = Vec::with_capacity(self.faces.len());
        let mut degenerate = 0;
        for (face, indices) in self.faces.iter().enumerate() {
            if let Some(&vertex) = indices.iter().find(|&&i| i < 0 || i as usize >= vertex_count) {
                return Err(MeshError::FaceIndexOutOfRange { face, vertex, vertex_count });
            }
            let t = indices.map(|i| i as u32);
            if is_degenerate(&positions, t) {
                degenerate += 1;
            } else {
                triangles.push(t);
            }
        }
        if triangles.is_empty() {
            return Err(MeshError::NoTriangles { degenerate });
        }

        // Keep only the vertices some triangle uses, in their original order.
        let mut new_index = vec![u32::MAX; vertex_count];
        let mut kept = Vec::new();
        for &i in triangles.iter().flatten() {
            if new_index[i as usize] == u32::MAX {
                new_index[i as usize] = 0;
            }
        }
        for (old, slot) in new_index.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = kept.len() as u32;
                kept.push(old);
            }
        }
        for t in &mut triangles {
            *t = t.map(|i| new_index[i as usize]);
        }
        let vertices = kept.iter().map(|&i| positions[i]).collect();
        let attributes = self
            .attributes
            .into_iter()
            .map(|(name, values)| (name, kept.iter().map(|&i| values[i]).collect()))
            .collect();

        Ok(Mesh {
            vertices,
            triangles,
            attributes,
            repairs: MeshRepairs {
                degenerate_faces: degenerate,
                unused_vertices: vertex_count - kept.len(),
                flipped_faces: 0,
            },
            topology: OnceLock::new(),
        })
    }
}

fn is_degenerate(positions: &[Point3<f64>], [a, b, c]: [u32; 3]) -> bool {
    let (a, b, c) = (positions[a as usize], positions[b as usize], positions[c as usize]);
    let twice_area = (b - a).cross(&(c - a)).norm();
    let longest = (b - a).norm_squared().max((c - b).norm_squared()).max((a - c).norm_squared());
    twice_area <= DEGENERATE_RELATIVE_AREA * longest
}

/// What construction and orientation changed relative to the input.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct MeshRepairs {
    /// Faces dropped because their corners are collinear (zero area up to rounding), including
    /// faces that repeat a vertex.
    pub degenerate_faces: usize,
    /// Vertices removed because no triangle uses them.
    pub unused_vertices: usize,
    /// Faces whose winding [`Mesh::orient_outward`] reversed.
    pub flipped_faces: usize,
}

/// A validated triangle mesh in the object frame (metres): finite vertices, every vertex used,
/// every triangle of non-zero area, and optional per-vertex attributes.
///
/// Triangles are counter-clockwise seen from outside once [`Mesh::orient_outward`] has run (the
/// loaders do that by default), so face normals point out.
#[derive(Debug, Clone)]
pub struct Mesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    attributes: BTreeMap<String, Vec<f64>>,
    repairs: MeshRepairs,
    topology: OnceLock<Topology>,
}

impl Mesh {
    /// A mesh from vertices (m) and triangles; see [`RawMesh::into_mesh`] for the checks.
    pub fn new(vertices: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        RawMesh {
            positions: vertices.iter().map(|p| [p.x, p.y, p.z]).collect(),
            faces: triangles.iter().map(|t| t.map(i64::from)).collect(),
            attributes: BTreeMap::new(),
        }
        .into_mesh()
    }

    /// The mesh moved by a rigid motion (triangles, attributes and repairs kept). Validity and
    /// orientation are preserved, so nothing is checked again.
    pub fn transformed(&self, motion: &nalgebra::Isometry3<f64>) -> Self {
        Self {
            vertices: self.vertices.iter().map(|p| motion * p).collect(),
            triangles: self.triangles.clone(),
            attributes: self.attributes.clone(),
            repairs: self.repairs,
            topology: self.topology.clone(),
        }
    }

    /// Vertex positions (m).
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// Triangles as indices into [`Mesh::vertices`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The corners of triangle `face`.
    #[inline]
    pub fn corners(&self, face: usize) -> [Point3<f64>; 3] {
        self.triangles[face].map(|i| self.vertices[i as usize])
    }

    /// The unnormalised normal of triangle `face`: its length is twice the area (m^2), its
    /// direction follows the winding (outward after orientation).
    #[inline]
    pub fn scaled_normal(&self, face: usize) -> Vector3<f64> {
        let [a, b, c] = self.corners(face);
        (b - a).cross(&(c - a))
    }

    /// Per-vertex attributes by name, one value per vertex.
    pub fn attributes(&self) -> &BTreeMap<String, Vec<f64>> {
        &self.attributes
    }

    /// One per-vertex attribute, if the file had it.
    pub fn attribute(&self, name: &str) -> Option<&[f64]> {
        self.attributes.get(name).map(Vec::as_slice)
    }

    /// Replaces (or adds) the attribute `name`, one value per vertex.
    pub(crate) fn set_attribute(&mut self, name: &str, values: Vec<f64>) {
        assert_eq!(values.len(), self.vertices.len(), "one value per vertex");
        self.attributes.insert(name.into(), values);
    }

    /// What construction and orientation changed relative to the input.
    pub fn repairs(&self) -> MeshRepairs {
        self.repairs
    }

    /// Total surface area (m^2).
    pub fn area(&self) -> f64 {
        (0..self.triangles.len()).map(|f| 0.5 * self.scaled_normal(f).norm()).sum()
    }

    /// The view the whole-mesh computations read.
    fn soup(&self) -> Soup<'_> {
        Soup::new(&self.vertices, &self.triangles)
    }

    /// The bounding box of the vertices.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(&self.vertices).expect("a mesh has at least one triangle")
    }

    /// Edge topology: boundary, non-manifold and misoriented edges, connected components.
    /// Computed once and cached.
    pub fn topology(&self) -> &Topology {
        self.topology.get_or_init(|| Topology::of(self.soup()))
    }

    /// Area, volume, centre of mass and radius; see [`MassProperties`].
    pub fn mass_properties(&self) -> MassProperties {
        MassProperties::of(self.soup(), self.topology().boundary_edges)
    }

    /// Makes the winding consistent across shared edges and outward-facing, component by
    /// component: a closed component whose signed volume is negative is turned inside out, and an
    /// open one is judged by its signed volume about its own centroid. Returns how many faces
    /// were flipped (also added to [`MeshRepairs::flipped_faces`]).
    pub fn orient_outward(&mut self) -> usize {
        let flips = orient::outward_flips(self.soup());
        let mut flipped = 0;
        for (t, flip) in self.triangles.iter_mut().zip(flips) {
            if flip {
                t.swap(1, 2);
                flipped += 1;
            }
        }
        if flipped > 0 {
            self.repairs.flipped_faces += flipped;
            self.topology = OnceLock::new();
        }
        flipped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(positions: Vec<[f64; 3]>, faces: Vec<[i64; 3]>) -> RawMesh {
        RawMesh { positions, faces, attributes: BTreeMap::new() }
    }

    const SQUARE: [[f64; 3]; 4] =
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn non_finite_vertices_are_rejected_with_their_index() {
        let mut positions = SQUARE.to_vec();
        positions[2][1] = f64::NAN;
        let err = raw(positions, vec![[0, 1, 2]]).into_mesh().unwrap_err();
        assert!(matches!(err, MeshError::NonFiniteVertex { index: 2, .. }), "{err}");
    }

    #[test]
    fn out_of_range_and_negative_indices_are_rejected() {
        let err = raw(SQUARE.to_vec(), vec![[0, 1, 2], [0, 2, 4]]).into_mesh().unwrap_err();
        assert_eq!(err, MeshError::FaceIndexOutOfRange { face: 1, vertex: 4, vertex_count: 4 });
        let err = raw(SQUARE.to_vec(), vec![[0, -1, 2]]).into_mesh().unwrap_err();
        assert!(matches!(err, MeshError::FaceIndexOutOfRange { vertex: -1, .. }));
    }

    #[test]
    fn degenerate_faces_are_dropped_and_counted_and_unused_vertices_removed() {
        let mut positions = SQUARE.to_vec();
        positions.push([2.0, 0.0, 0.0]); // collinear with 0 and 1
        positions.push([9.0, 9.0, 9.0]); // unused
        let mut mesh = raw(positions, vec![[0, 1, 2], [0, 1, 4], [2, 2, 3], [0, 2, 3]]);
        mesh.attributes.insert("label".into(), vec![10.0, 11.0, 12.0, 13.0, 14.0, 15.0]);
        let mesh = mesh.into_mesh().unwrap();
        assert_eq!(mesh.triangles().len(), 2);
        assert_eq!(mesh.repairs().degenerate_faces, 2);
        assert_eq!(mesh.repairs().unused_vertices, 2);
        assert_eq!(mesh.vertices().len(), 4);
        assert_eq!(mesh.attribute("label").unwrap(), &[10.0, 11.0, 12.0, 13.0]);
        assert!((mesh.area() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn only_degenerate_faces_is_no_triangles() {
        let err = raw(SQUARE.to_vec(), vec![[0, 0, 1], [1, 1, 1]]).into_mesh().unwrap_err();
        assert_eq!(err, MeshError::NoTriangles { degenerate: 2 });
        let err = raw(SQUARE.to_vec(), vec![]).into_mesh().unwrap_err();
        assert_eq!(err, MeshError::NoTriangles { degenerate: 0 });
    }

    #[test]
    fn a_thin_but_real_sliver_is_kept() {
        let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-5, 0.0]];
        assert_eq!(raw(positions, vec![[0, 1, 2]]).into_mesh().unwrap().triangles().len(), 1);
    }

    #[test]
    fn attribute_of_wrong_length_is_rejected() {
        let mut mesh = raw(SQUARE.to_vec(), vec![[0, 1, 2]]);
        mesh.attributes.insert("u".into(), vec![0.0; 3]);
        assert!(matches!(mesh.into_mesh(), Err(MeshError::AttributeLength { len: 3, .. })));
    }
}
