//! The object as parry sees it: a triangle mesh with its BVH and pseudo-normals, built once and
//! shared read-only across threads.

use std::sync::OnceLock;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, UnitVector3, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use super::convert::{to_nalgebra, to_point, to_vector};
use super::grid::{DistanceGrid, GridOracle};
use super::lazy_grid::LazyGrid;
use super::projection::{contains, project};
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::profile::{Operation, count, measure};

/// Nodes of the exact grid closer to the surface than this hold their exact distance (m).
const EXACT_NODES: f64 = 0.02;

/// The cell of the exact grid (m), unless that would give it more than [`EXACT_GRID_NODES`].
/// Finer cells prove more queries empty but cost more node queries per object: on the default
/// dataset's drills 2 mm made finger closing 8 % faster than 4 mm and a whole transfer 15 %
/// slower.
const EXACT_GRID_CELL: f64 = 0.004;

/// The most nodes the exact grid has (8 bytes each; the signed grid of the fast removal, on
/// the same nodes, as many again).
const EXACT_GRID_NODES: f64 = (1 << 22) as f64;

/// The grids cover the bounding box grown by this (m).
const GRID_MARGIN: f64 = 0.03;

/// A closed, outward-oriented object mesh ready for collision queries (object frame, m).
/// `Send + Sync`: build it once per object and share it (by reference or `Arc`).
pub struct ObjectCollider {
    pub(crate) mesh: TriMesh,
    /// The mesh's vertices and triangle centroids, for finding the surface inside a link box.
    points: Vec<Point3<f64>>,
    tree: ImmutableKdTree<f64, 3>,
    /// Every surface point lies within this distance (m) of a sample: the largest distance from
    /// a triangle's centroid to its corners.
    sample_gap: f64,
    /// The centre of the bounding box and the radius of the ball about it holding the mesh.
    centre: Point3<f64>,
    radius: f64,
    /// Lower bounds of the distance on a coarse grid, built on first use.
    grid: OnceLock<DistanceGrid>,
    /// A fine grid of exact distances near the surface, computed node by node as queries need
    /// them, to skip point queries it proves empty; made once `grid` is.
    exact_grid: OnceLock<LazyGrid>,
    /// The same nodes' signed distances (negative inside), computed as interpolation needs
    /// them, for the approximate penetrations of collision removal's iterations.
    signed_grid: OnceLock<LazyGrid>,
    /// Whether the mesh is closed and consistently oriented (see [`is_closed`](Self::is_closed)).
    closed: bool,
}

/// `r` (m) and a hair more for rounding: a search bound that must not fall short of a distance
/// computed another way.
fn loosened(r: f64) -> f64 {
    r * (1.0 + 1e-9) + 1e-12
}

/// Whether every directed edge of `triangles` appears once and its reverse once.
fn closed_and_oriented(triangles: &[[u32; 3]]) -> bool {
    let mut edges: Vec<(u32, u32)> =
        triangles.iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).collect();
    edges.sort_unstable();
    let unique = edges.windows(2).all(|w| w[0] != w[1]);
    unique && edges.iter().all(|&(a, b)| edges.binary_search(&(b, a)).is_ok())
}

impl std::fmt::Debug for ObjectCollider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectCollider").field("triangles", &self.mesh.num_triangles()).finish()
    }
}

/// The point of the object's surface nearest to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// The surface point (object frame, m).
    pub point: Point3<f64>,
    /// The outward unit normal of the triangle it lies on.
    pub normal: UnitVector3<f64>,
    /// Whether the query point is inside the object (by the pseudo-normals).
    pub query_inside: bool,
}

/// The coarse grid's node values: the lower bound from the nearest surface sample (less the
/// largest distance from a sample to the surface it stands for), and parry's inside test,
/// searching only as far as that sample (which lies on the surface).
impl GridOracle for ObjectCollider {
    type Hint = u32;

    fn bounds(&self, node: &Point3<f64>, hint: Option<u32>) -> (f64, f64, u32) {
        let (distance, sample) = self.nearest_sample(node, hint);
        ((distance - self.sample_gap).max(0.0), distance, sample)
    }

    fn inside(&self, node: &Point3<f64>, reach: f64) -> bool {
        self.contains_by_query(node, reach)
    }

    fn closed(&self) -> bool {
        self.closed
    }
}

impl ObjectCollider {
    /// Builds the collider of `mesh`, whose faces must point outward (as `io::load_mesh` leaves
    /// them by default): inside tests use the angle-weighted pseudo-normals.
    pub fn new(mesh: &Mesh) -> Result<Self> {
        let mut points = mesh.vertices().to_vec();
        let mut sample_gap = 0.0f64;
        points.extend((0..mesh.triangles().len()).map(|f| {
            let corners = mesh.corners(f);
            let centroid =
                Point3::from(corners.iter().map(|c| c.coords).sum::<Vector3<f64>>() / 3.0);
            for c in &corners {
                sample_gap = sample_gap.max((c - centroid).norm());
            }
            centroid
        }));
        let coordinates: Vec<[f64; 3]> = points.iter().map(|p| p.coords.into()).collect();
        let tree = ImmutableKdTree::new_from_slice(&coordinates).map_err(|e| {
            Error::InvalidParameter { name: "object mesh", detail: format!("cannot index it: {e}") }
        })?;
        let vertices = mesh.vertices().iter().map(to_vector).collect();
        let trimesh = TriMesh::with_flags(
            vertices,
            mesh.triangles().to_vec(),
            TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES,
        )
        .map_err(|e| Error::InvalidParameter {
            name: "object mesh",
            detail: format!("parry cannot build its collision mesh: {e}"),
        })?;
        let bounds = mesh.bounds();
        let (centre, radius) = (bounds.centre(), 0.5 * bounds.diagonal());
        let closed = closed_and_oriented(trimesh.indices());
        Ok(Self {
            mesh: trimesh,
            points,
            tree,
            sample_gap,
            centre,
            radius,
            grid: OnceLock::new(),
            exact_grid: OnceLock::new(),
            signed_grid: OnceLock::new(),
            closed,
        })
    }

    /// Whether the mesh (its duplicate vertices merged) is closed and consistently oriented:
    /// every edge is shared by exactly two triangles that run it in opposite directions. Then
    /// the inside tests give the signed distance to a closed surface, which is 1-Lipschitz, and
    /// searches may prune by it. Scans with holes are not.
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The centre of the object's bounding box (object frame, m).
    pub fn centre(&self) -> Point3<f64> {
        self.centre
    }

    /// The radius of the ball about [`centre`](Self::centre) that holds the object (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Whether `point` (object frame) is inside the object: by the pseudo-normals of the
    /// nearest surface feature, or, once the coarse grid exists, from a grid node that no surface
    /// separates from `point` (the same answer on a closed mesh, without a query).
    pub fn contains(&self, point: &Point3<f64>) -> bool {
        if let Some((bound, inside)) = self.grid.get().and_then(|g| g.nearest_node_bound(point))
            && bound > 0.0
        {
            return inside;
        }
        self.contains_by_query(point, f64::MAX)
    }

    /// [`contains`](Self::contains) by parry's inside test alone, its search bounded by `reach`
    /// (m), which must not be less than the distance to the surface (a hair more is allowed for
    /// rounding; should the bounded search still find nothing, the whole mesh is searched).
    fn contains_by_query(&self, point: &Point3<f64>, reach: f64) -> bool {
        let p = to_vector(point);
        measure(Operation::PointProjection, || {
            contains(&self.mesh, p, loosened(reach))
                .or_else(|| contains(&self.mesh, p, f64::MAX))
                .unwrap_or(false)
        })
    }

    /// The surface point nearest to `point`, its normal, and whether `point` is inside.
    pub fn nearest(&self, point: &Point3<f64>) -> SurfacePoint {
        let p = to_vector(point);
        let found = measure(Operation::PointProjection, || project(&self.mesh, p, f64::MAX));
        // No triangle answers only for a point that is not finite; parry then reports the
        // point itself on triangle 0.
        let (projection, triangle) =
            found.map_or((p, 0), |(projection, triangle, _)| (projection.point, triangle));
        self.surface_point(projection, triangle, found.is_some_and(|f| f.0.is_inside))
    }

    /// [`nearest`](Self::nearest), if the surface is within `max` (m) of `point`.
    pub fn nearest_within(&self, point: &Point3<f64>, max: f64) -> Option<SurfacePoint> {
        if self.known_farther(point, max) {
            return None;
        }
        let p = to_vector(point);
        let (projection, triangle, _) =
            measure(Operation::PointProjection, || project(&self.mesh, p, max))?;
        Some(self.surface_point(projection.point, triangle, projection.is_inside))
    }

    fn surface_point(&self, point: Vector, triangle: u32, query_inside: bool) -> SurfacePoint {
        let normal = self
            .mesh
            .triangle(triangle)
            .normal()
            .map(to_nalgebra)
            .and_then(|n| UnitVector3::try_new(n, 1e-12))
            .unwrap_or(Vector3::z_axis());
        SurfacePoint { point: to_point(point), normal, query_inside }
    }

    /// The distance (m) from `point` to the surface if it is at most `max`, and whether `point`
    /// is inside; `None` when the surface is farther than `max` (inside or out).
    pub fn distance_within(&self, point: &Point3<f64>, max: f64) -> Option<(f64, bool)> {
        if self.known_farther(point, max) {
            return None;
        }
        let p = to_vector(point);
        let (projection, ..) = measure(Operation::PointProjection, || project(&self.mesh, p, max))?;
        Some(((projection.point - p).length(), projection.is_inside))
    }

    /// Whether a grid of exact distances near the surface proves the surface farther than
    /// `max` (m) from `point`: then parry's query would find nothing, and it is skipped. (A
    /// margin of a nanometre covers rounding in the grid's bound.) Only once some caller has
    /// needed the coarse grid, as finger closing does (one-off queries do not pay for it).
    pub(crate) fn known_farther(&self, point: &Point3<f64>, max: f64) -> bool {
        if self.grid.get().is_none() {
            return false;
        }
        let farther =
            self.exact_grid().proves_farther(point, max + 1e-9, |p| self.node_distance(p));
        if farther {
            count(Operation::PointProjectionSkipped);
        }
        farther
    }

    /// The fine grid of exact distances, made (with no node computed) on first use.
    fn exact_grid(&self) -> &LazyGrid {
        self.exact_grid.get_or_init(|| self.fine_grid())
    }

    /// A grid of the exact grid's layout, no node computed.
    fn fine_grid(&self) -> LazyGrid {
        let aabb = self.mesh.local_aabb();
        LazyGrid::new(to_point(aabb.mins), to_point(aabb.maxs), GRID_MARGIN, |size| {
            (size.product() / EXACT_GRID_NODES).cbrt().max(EXACT_GRID_CELL)
        })
    }

    /// The signed distance (m, negative inside) from `point` to the surface and its gradient,
    /// interpolated trilinearly between exact signed distances at the nodes of the exact grid
    /// (4 mm apart, more for objects over about 60 cm across; each computed by one point query
    /// on first use): off by about the cell
    /// squared times the surface's curvature over 8 (0.1 mm at 5 mm from a 5 cm ball), up to
    /// about a millimetre near edges and corners, where the distance bends (median 0.04 mm
    /// within 1.5 cm of a cylinder's or a bottle's surface). `None` outside the grid, where a node of
    /// the point's cell is farther than 2 cm from the surface, or on a mesh that is not closed
    /// (no sign). Collision removal iterates on it and confirms its end with exact queries.
    pub(crate) fn interpolated_signed_distance(
        &self,
        point: &Point3<f64>,
    ) -> Option<(f64, Vector3<f64>)> {
        if !self.closed {
            return None;
        }
        let grid = self.signed_grid.get_or_init(|| self.fine_grid());
        let found = grid.interpolate(point, |node| self.signed_node_distance(node));
        if found.is_some() {
            count(Operation::Interpolation);
        }
        found
    }

    /// The signed distance (m) from a node to the surface where that is below [`EXACT_NODES`],
    /// else NaN (unknown).
    fn signed_node_distance(&self, point: &Point3<f64>) -> f64 {
        match self.near_node(point) {
            Ok((d, inside)) => {
                if inside {
                    -d
                } else {
                    d
                }
            }
            Err(_) => f64::NAN,
        }
    }

    /// A lower bound of the distance (m) from `point` to the surface, in constant time from a
    /// coarse grid (built on the first call: 15k to 35k nodes over the bounding box grown by
    /// 3 cm, a k-d tree query at each and an inside test where no neighbour gives the side,
    /// 0.05 to 0.2 s), or from the bounding box beyond it. It is loose (by up to a
    /// grid cell, about 1/48 of the box's diagonal) near the surface.
    pub fn distance_lower_bound(&self, point: &Point3<f64>) -> f64 {
        self.clearance(point).0
    }

    /// [`distance_lower_bound`](Self::distance_lower_bound) and, where it is positive, whether
    /// `point` is inside (where it is 0 the side is unknown and reported as outside).
    pub fn clearance(&self, point: &Point3<f64>) -> (f64, bool) {
        let grid = self.grid.get_or_init(|| self.build_grid());
        grid.nearest_node_bound(point).unwrap_or_else(|| (self.box_distance(point), false))
    }

    /// The distance (m) from `point` to the object's bounding box (0 inside it).
    pub(crate) fn box_distance(&self, point: &Point3<f64>) -> f64 {
        let aabb = self.mesh.local_aabb();
        let (lo, hi) = (to_point(aabb.mins), to_point(aabb.maxs));
        let outside = Vector3::from_fn(|k, _| (lo[k] - point[k]).max(point[k] - hi[k]).max(0.0));
        outside.norm()
    }

    /// The coarse grid over the bounding box grown by [`GRID_MARGIN`] (see [`GridOracle`]).
    fn build_grid(&self) -> DistanceGrid {
        let aabb = self.mesh.local_aabb();
        DistanceGrid::new(to_point(aabb.mins), to_point(aabb.maxs), GRID_MARGIN, self)
    }

    /// The distance (m) from a node of the exact grid to the surface where that is below
    /// [`EXACT_NODES`], else a lower bound of it: the coarse grid's where that reaches
    /// `EXACT_NODES` (no query), else `EXACT_NODES` itself when parry finds no surface within it.
    fn node_distance(&self, point: &Point3<f64>) -> f64 {
        self.near_node(point).map_or_else(|bound| bound, |(d, _)| d)
    }

    /// The distance (m) from a node of the fine grids to the surface and whether the node is
    /// inside, where the surface is nearer than [`EXACT_NODES`]; else a lower bound of the
    /// distance: the coarse grid's where that reaches `EXACT_NODES` (no query), else
    /// `EXACT_NODES` itself when parry finds no surface within it.
    fn near_node(&self, point: &Point3<f64>) -> Result<(f64, bool), f64> {
        if let Some((coarse, _)) = self.grid.get().and_then(|g| g.nearest_node_bound(point))
            && coarse >= EXACT_NODES
        {
            return Err(coarse);
        }
        let p = to_vector(point);
        measure(Operation::PointProjection, || project(&self.mesh, p, EXACT_NODES))
            .map(|(projection, ..)| ((projection.point - p).length(), projection.is_inside))
            .ok_or(EXACT_NODES)
    }

    /// The distance (m) from `point` to the nearest surface sample (one k-d tree query), an
    /// upper bound of its distance to the surface, and that sample. With `near`, a sample near
    /// `point`, the search looks only as far as that one: the same distance, sooner.
    fn nearest_sample(&self, point: &Point3<f64>, near: Option<u32>) -> (f64, u32) {
        let coordinates: [f64; 3] = point.coords.into();
        let within = near.and_then(|item| {
            let r = loosened((self.points[item as usize] - point).norm());
            let query = self.tree.query(&coordinates);
            let one = std::num::NonZeroUsize::MIN;
            let found = query.nearest_n::<SquaredEuclidean<f64>>(one).within(r * r).execute();
            found.first().map(|n| (n.distance, n.item))
        });
        let (squared, item) = within.unwrap_or_else(|| {
            let query = self.tree.query(&coordinates);
            let nearest = query.nearest_one::<SquaredEuclidean<f64>>().execute();
            (nearest.distance, nearest.item)
        });
        (squared.sqrt(), item)
    }

    /// Calls `visit` with every surface sample (vertices and triangle centroids) within
    /// `radius` (m) of `point`, and its number (samples are numbered from 0, vertices first),
    /// in no particular order.
    pub fn visit_surface_within(
        &self,
        point: &Point3<f64>,
        radius: f64,
        mut visit: impl FnMut(&Point3<f64>, u32),
    ) {
        self.tree
            .query(&point.coords.into())
            .within::<SquaredEuclidean<f64>>(radius * radius)
            .unsorted()
            .visit(|r| visit(&self.points[r.item as usize], r.item));
    }

    /// The object's pose in its own frame (the identity), for parry's pairwise queries.
    pub(crate) fn pose() -> Pose {
        Pose::IDENTITY
    }
}

#[cfg(test)]
mod tests {
    use parry3d_f64::query::PointQuery;

    use super::*;
    use crate::geometry::primitives;

    /// The grid as queried node by node: parry's inside test everywhere, no hints.
    struct Plain<'a>(&'a ObjectCollider);

    impl GridOracle for Plain<'_> {
        type Hint = ();

        fn bounds(&self, node: &Point3<f64>, _: Option<()>) -> (f64, f64, ()) {
            let coordinates: [f64; 3] = node.coords.into();
            let d = self
                .0
                .tree
                .query(&coordinates)
                .nearest_one::<SquaredEuclidean<f64>>()
                .execute()
                .distance
                .sqrt();
            ((d - self.0.sample_gap).max(0.0), d, ())
        }

        fn inside(&self, node: &Point3<f64>, _: f64) -> bool {
            self.0.mesh.contains_local_point(to_vector(node))
        }

        fn closed(&self) -> bool {
            false
        }
    }

    /// The coarse grid, with its hints, carried sides and bounded inside tests, equals the one
    /// queried node by node, on closed meshes (a sphere, a default bottle) and an open scan.
    #[test]
    fn the_coarse_grid_is_the_one_queried_node_by_node() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut meshes = vec![(primitives::icosphere(0.05, 3), true)];
        let bottle = root.join("datasets/default/bottle_00.ply");
        meshes.push((crate::io::load_mesh(&bottle, &Default::default()).unwrap(), true));
        let scan = root.join("../shared/objects/ycb/006_mustard_bottle/nontextured.ply");
        if let Ok(mesh) = crate::io::load_mesh(&scan, &Default::default()) {
            meshes.push((mesh, false));
        }
        for (mesh, closed) in &meshes {
            let object = ObjectCollider::new(mesh).unwrap();
            assert_eq!(object.is_closed(), *closed);
            let aabb = object.mesh.local_aabb();
            let (lo, hi) = (to_point(aabb.mins), to_point(aabb.maxs));
            let reference = DistanceGrid::new(lo, hi, GRID_MARGIN, &Plain(&object));
            let grid = object.build_grid();
            assert_eq!(grid.values(), reference.values());
            let inside = grid.values().iter().filter(|v| v.1).count();
            let outside = grid.values().iter().filter(|v| v.0 > 0.0 && !v.1).count();
            assert!(inside > 100 && outside > 1000, "{inside} inside, {outside} outside");
        }
    }

    /// Against parry's exact signed distance to the mesh, at points up to 1.5 cm off the
    /// surface of a cylinder (64 sides, so rims and edges bend the distance) and a default
    /// bottle: the interpolation is known nearly everywhere, errs by hundredths of a millimetre
    /// typically and by a millimetre at worst near edges, never by more than the distance to a
    /// node (1-Lipschitz), and its gradient points the exact way out but near the creases of
    /// the distance inside; an open scan gets none.
    #[test]
    fn interpolated_signed_distances_follow_the_exact_ones() {
        use rand::{RngExt, SeedableRng};

        use crate::geometry::{SampleSize, SamplingConfig, sample_surface};

        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let bottle = root.join("datasets/default/bottle_00.ply");
        let meshes = [
            primitives::cylinder(0.03, 0.1, 64),
            crate::io::load_mesh(&bottle, &Default::default()).unwrap(),
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for mesh in &meshes {
            let object = ObjectCollider::new(mesh).unwrap();
            let cell = object.exact_grid().layout().cell();
            let (mut errors, mut turned, mut unknown) = (Vec::new(), 0, 0);
            let config = SamplingConfig { size: SampleSize::Count(3000), seed: 4 };
            for surflet in sample_surface(mesh, &config).unwrap().surflets {
                // A surface point pushed off along a random direction.
                let v = surflet.point;
                let offset = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let p = v + offset.normalize() * rng.random_range(0.0..0.015);
                let found = object.mesh.project_local_point(to_vector(&p), false);
                let exact_offset = p - to_point(found.point);
                let exact = exact_offset.norm() * if found.is_inside { -1.0 } else { 1.0 };
                let Some((value, gradient)) = object.interpolated_signed_distance(&p) else {
                    unknown += 1;
                    continue;
                };
                let error = (value - exact).abs();
                assert!(error <= cell * 3f64.sqrt(), "{value} against {exact} at {p}");
                errors.push(error);
                if exact.abs() > 0.002 {
                    let out = exact_offset.normalize() * exact.signum();
                    if gradient.normalize().dot(&out) < 10f64.to_radians().cos() {
                        turned += 1;
                    }
                }
            }
            errors.sort_by(f64::total_cmp);
            let (median, p99) = (errors[errors.len() / 2], errors[errors.len() * 99 / 100]);
            assert!(unknown < 30, "{unknown} of 3000 unknown");
            // Measured: medians 0.04 mm, 99th percentiles 0.8 mm (cylinder) and 0.4 mm (bottle),
            // 103 and 37 gradients off (inside, near the creases of the distance).
            assert!(median < 1e-4 && p99 < 1.5e-3, "median {median}, 99 % {p99}");
            assert!(turned < 300, "{turned} gradients more than 10 degrees off");
        }
        let scan = root.join("../shared/objects/ycb/006_mustard_bottle/nontextured.ply");
        if let Ok(mesh) = crate::io::load_mesh(&scan, &Default::default()) {
            let object = ObjectCollider::new(&mesh).unwrap();
            assert!(object.interpolated_signed_distance(&mesh.vertices()[0]).is_none());
        }
    }
}
