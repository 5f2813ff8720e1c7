//! Ground-truth correspondence between instances of a category, through the canonical position
//! and part label each vertex carries.
//!
//! A surface point (face and barycentric weights) on instance A has a canonical position and a
//! part, interpolated from its face's vertices. Its correspondent on instance B is the point of
//! B's surface whose canonical position, among B's faces of the same part, is nearest: found by
//! a k-d tree over B's canonical vertex positions and an exact closest-point test on the faces
//! around the nearest ones.
//!
//! The other way, from an arbitrary surface point of an instance (a hand contact) to its
//! canonical position, goes through a second tree over the instance's own vertices.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;
use std::num::NonZero;

use crate::error::{Error, Result};
use crate::geometry::{Mesh, closest_point_on_triangle};

/// Canonical vertices examined per lookup; their incident faces are tested exactly.
const LOOKUP_VERTICES: usize = 12;

/// A point on an instance's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The triangle, an index into the mesh's triangles.
    pub face: u32,
    /// Barycentric weights of its corners.
    pub barycentric: [f64; 3],
    /// The point in the instance's object frame (m).
    pub point: Point3<f64>,
}

/// The ground truth of one instance mesh, indexed for lookups. Owns copies of what it needs,
/// so it can live beside the mesh in a cache.
pub struct GroundTruth {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    part: Vec<f64>,
    canonical: Vec<Point3<f64>>,
    tree: ImmutableKdTree<f64, 3>,
    /// The instance's own vertex positions, for mapping surface points back.
    world_tree: ImmutableKdTree<f64, 3>,
    /// Faces around each vertex, in CSR form.
    face_start: Vec<u32>,
    faces: Vec<u32>,
}

impl std::fmt::Debug for GroundTruth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GroundTruth").field("vertices", &self.vertices.len()).finish()
    }
}

impl GroundTruth {
    /// Indexes `mesh`, which must carry the attributes `part`, `cx`, `cy` and `cz`.
    pub fn new(mesh: &Mesh) -> Result<Self> {
        let missing = |name: &str| Error::InvalidParameter {
            name: "ground truth",
            detail: format!(
                "the mesh has no {name:?} vertex attribute; generate it with `warpgrasp dataset`"
            ),
        };
        let get = |name: &str| mesh.attribute(name).ok_or_else(|| missing(name));
        let (part, cx, cy, cz) = (get("part")?, get("cx")?, get("cy")?, get("cz")?);
        let canonical: Vec<Point3<f64>> =
            (0..cx.len()).map(|i| Point3::new(cx[i], cy[i], cz[i])).collect();
        let points: Vec<[f64; 3]> = canonical.iter().map(|p| p.coords.into()).collect();
        let tree = ImmutableKdTree::new_from_slice(&points).expect("a mesh has vertices");
        let world: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| p.coords.into()).collect();
        let world_tree = ImmutableKdTree::new_from_slice(&world).expect("a mesh has vertices");
        let mut count = vec![0u32; canonical.len() + 1];
        for &v in mesh.triangles().iter().flatten() {
            count[v as usize + 1] += 1;
        }
        for i in 1..count.len() {
            count[i] += count[i - 1];
        }
        let mut next = count.clone();
        let mut faces = vec![0; count[canonical.len()] as usize];
        for (f, t) in mesh.triangles().iter().enumerate() {
            for &v in t {
                faces[next[v as usize] as usize] = f as u32;
                next[v as usize] += 1;
            }
        }
        Ok(Self {
            vertices: mesh.vertices().to_vec(),
            triangles: mesh.triangles().to_vec(),
            part: part.to_vec(),
            canonical,
            tree,
            world_tree,
            face_start: count,
            faces,
        })
    }

    /// The part and canonical position at a surface point of this instance. The part is that of
    /// the corner with the largest weight.
    pub fn canonical_at(&self, face: u32, barycentric: [f64; 3]) -> (usize, Point3<f64>) {
        let t = self.triangles[face as usize];
        let c = t.map(|v| self.canonical[v as usize].coords);
        let p = c[0] * barycentric[0] + c[1] * barycentric[1] + c[2] * barycentric[2];
        let corner = (0..3).max_by(|&a, &b| barycentric[a].total_cmp(&barycentric[b])).unwrap_or(0);
        (self.part[t[corner] as usize] as usize, Point3::from(p))
    }

    /// The point of this instance whose canonical position is nearest to `canonical` among the
    /// faces touching part `part`, or `None` if no nearby vertex has that part.
    pub fn locate(&self, part: usize, canonical: &Point3<f64>) -> Option<SurfacePoint> {
        let k = NonZero::new(LOOKUP_VERTICES).expect("non-zero");
        let nearest = self
            .tree
            .query(&canonical.coords.into())
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute();
        let vertices = nearest.iter().map(|n| n.item as usize);
        let mut best: Option<(f64, SurfacePoint)> = None;
        for f in self.fans(vertices.filter(|&v| self.part[v] as usize == part)) {
            let t = self.triangles[f as usize];
            let corners = t.map(|i| &self.canonical[i as usize]);
            let (q, barycentric) = closest_point_on_triangle(canonical, corners);
            let distance = (q - canonical).norm();
            if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                let point = self.interpolate(t, barycentric);
                best = Some((distance, SurfacePoint { face: f, barycentric, point }));
            }
        }
        best.map(|(_, p)| p)
    }

    /// Like [`locate`](Self::locate), but when no nearby vertex has part `part` it searches
    /// every face of that part, so it finds the part's nearest point from anywhere.
    pub fn locate_nearest(&self, part: usize, canonical: &Point3<f64>) -> Option<SurfacePoint> {
        self.locate(part, canonical).or_else(|| {
            let mut best: Option<(f64, SurfacePoint)> = None;
            for (f, t) in self.triangles.iter().enumerate() {
                if !t.iter().any(|&v| self.part[v as usize] as usize == part) {
                    continue;
                }
                let corners = t.map(|i| &self.canonical[i as usize]);
                let (q, barycentric) = closest_point_on_triangle(canonical, corners);
                let distance = (q - canonical).norm();
                if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                    let point = self.interpolate(*t, barycentric);
                    best = Some((distance, SurfacePoint { face: f as u32, barycentric, point }));
                }
            }
            best.map(|(_, p)| p)
        })
    }

    /// The part and canonical position of the instance's surface point nearest to `point`
    /// (object frame, m), found among the faces around the nearest vertices.
    pub fn canonical_near(&self, point: &Point3<f64>) -> (usize, Point3<f64>) {
        let k = NonZero::new(LOOKUP_VERTICES).expect("non-zero");
        let nearest = self
            .world_tree
            .query(&point.coords.into())
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute();
        let mut best: Option<(f64, u32, [f64; 3])> = None;
        for f in self.fans(nearest.iter().map(|n| n.item as usize)) {
            let corners = self.triangles[f as usize].map(|i| &self.vertices[i as usize]);
            let (q, barycentric) = closest_point_on_triangle(point, corners);
            let distance = (q - point).norm();
            if best.is_none_or(|(d, ..)| distance < d) {
                best = Some((distance, f, barycentric));
            }
        }
        let (_, face, barycentric) = best.expect("a mesh has faces");
        self.canonical_at(face, barycentric)
    }

    /// The faces around `vertices`, each once, in the order the vertices' fans first name them
    /// (a face shared by several of them is measured once; the first nearest still wins).
    fn fans(&self, vertices: impl Iterator<Item = usize>) -> Vec<u32> {
        let mut faces = Vec::with_capacity(8 * LOOKUP_VERTICES);
        for v in vertices {
            let (start, end) = (self.face_start[v] as usize, self.face_start[v + 1] as usize);
            for &f in &self.faces[start..end] {
                if !faces.contains(&f) {
                    faces.push(f);
                }
            }
        }
        faces
    }

    fn interpolate(&self, t: [u32; 3], barycentric: [f64; 3]) -> Point3<f64> {
        let world = t.map(|i| self.vertices[i as usize].coords);
        Point3::from(
            world[0] * barycentric[0] + world[1] * barycentric[1] + world[2] * barycentric[2],
        )
    }

    /// The point on `other` corresponding to a surface point of this instance.
    pub fn correspond(
        &self,
        face: u32,
        barycentric: [f64; 3],
        other: &GroundTruth,
    ) -> Option<SurfacePoint> {
        let (part, canonical) = self.canonical_at(face, barycentric);
        other.locate(part, &canonical)
    }

    /// The distance (m) between two surface points of two instances in the canonical frame:
    /// zero for corresponding points.
    pub fn canonical_distance(
        &self,
        a: (u32, [f64; 3]),
        other: &GroundTruth,
        b: (u32, [f64; 3]),
    ) -> f64 {
        (self.canonical_at(a.0, a.1).1 - other.canonical_at(b.0, b.1).1).norm()
    }
}
