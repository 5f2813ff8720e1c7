//! The hand's collision shapes as parry shapes, built once per hand: URDF primitives as they
//! are, meshes as their convex hulls (simplified to within [`HULL_TOLERANCE`]). Also the link
//! pairs that self-collision checks.

use std::path::Path;

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use super::convert::to_vector;
use super::hull::{HULL_TOLERANCE, simplified_hull};
use crate::error::{Error, Result};
use crate::hand::Hand;
use crate::hand::model::{CollisionGeometry, HandModel};
use crate::io::{LoadOptions, load_mesh};

/// One convex collision shape of a link.
#[derive(Clone)]
pub struct LinkShape {
    /// The link it belongs to.
    pub link: usize,
    /// The shape frame in the link frame (parry's conventions: cylinders along y).
    pub origin: Isometry3<f64>,
    /// The shape's centre in the link frame (m).
    pub centre: Point3<f64>,
    /// The radius of a ball about `centre` that holds the shape (m).
    pub radius: f64,
    /// Probe balls along the shape: their outer balls' union holds the shape, their inner balls
    /// lie inside it, so point queries at their centres bound the shape's distance to the
    /// object from below and above.
    pub probes: Vec<Probe>,
    /// Fewer, larger probes (spaced about a radius apart) for a quick lower bound far from the
    /// object; the same as `probes` for shapes other than capsules.
    pub coarse: Vec<Probe>,
    /// Whether the probes bound the distance within [`PROBE_ACCURACY`] times the shape's size
    /// (capsules and spheres), so that no exact shape query is needed.
    pub probes_exact: bool,
    /// For a box: its half extents (its frame is `origin`).
    pub half_extents: Option<Vector3<f64>>,
    /// The box the shape lies in, in the shape frame: its centre and half extents (m).
    pub(crate) bounding_box: (Point3<f64>, Vector3<f64>),
    pub(crate) shape: SharedShape,
}

/// How close, relative to its radius, the probes of a capsule bound its distance: the outer
/// radius exceeds the inner one by 3 %, 0.27 mm on a 9 mm finger.
pub const PROBE_ACCURACY: f64 = 0.031;

/// A probe of a link shape (link frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// The ball centre.
    pub centre: Point3<f64>,
    /// A radius whose ball lies inside the shape (0 where none is meaningful).
    pub inner: f64,
    /// A radius whose balls together (over all probes) hold the shape.
    pub outer: f64,
}

impl std::fmt::Debug for LinkShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkShape")
            .field("link", &self.link)
            .field("centre", &self.centre)
            .field("radius", &self.radius)
            .finish()
    }
}

/// A hand's collision shapes and the link pairs checked for self-collision. `Send + Sync`.
#[derive(Debug, Clone)]
pub struct HandShapes {
    /// Every convex shape, grouped by link in link order.
    pub shapes: Vec<LinkShape>,
    /// For each link, the range of its shapes in `shapes`.
    pub by_link: Vec<std::ops::Range<usize>>,
    /// Link pairs `(a, b)`, `a < b`, checked for self-collision: every pair of links with shapes
    /// that are not neighbours (one the nearest ancestor with shapes of the other) and not
    /// listed in the description's `self_collision_ignore`.
    pub self_pairs: Vec<(usize, usize)>,
}

impl HandShapes {
    /// Builds the shapes of `hand`; meshes are read (OBJ, STL, PLY) and replaced by their convex
    /// hulls, simplified so that no vertex lies more than [`HULL_TOLERANCE`] outside. Errors name
    /// the mesh file and the problem.
    pub fn new(hand: &Hand) -> Result<Self> {
        let model = &hand.model;
        let mut shapes = Vec::new();
        let mut by_link = Vec::with_capacity(model.links.len());
        let mut hulls = Hulls::default();
        for (link, collisions) in model.collisions.iter().enumerate() {
            let start = shapes.len();
            for c in collisions {
                let (shape, origin) = parry_shape(&c.geometry, &c.origin, &mut hulls)?;
                let aabb = shape.compute_local_aabb();
                let centre_local = aabb.center();
                let radius = aabb.half_extents().length();
                let centre = origin * Point3::new(centre_local.x, centre_local.y, centre_local.z);
                let probes_exact = matches!(
                    c.geometry,
                    CollisionGeometry::Capsule { .. } | CollisionGeometry::Sphere { .. }
                );
                let place = |probes: Option<Vec<Probe>>| -> Vec<Probe> {
                    probes
                        .unwrap_or_else(|| {
                            let centre =
                                Point3::new(centre_local.x, centre_local.y, centre_local.z);
                            vec![Probe { centre, inner: 0.0, outer: radius }]
                        })
                        .into_iter()
                        .map(|p| Probe { centre: c.origin * p.centre, ..p })
                        .collect()
                };
                let probes = place(self::probes(&c.geometry, 0.25));
                let coarse = place(self::probes(&c.geometry, 1.0));
                let half_extents = match c.geometry {
                    CollisionGeometry::Box { half_extents } => Some(half_extents),
                    _ => None,
                };
                let half = aabb.half_extents();
                let bounding_box = (
                    Point3::new(centre_local.x, centre_local.y, centre_local.z),
                    Vector3::new(half.x, half.y, half.z),
                );
                shapes.push(LinkShape {
                    link,
                    origin,
                    centre,
                    radius,
                    probes,
                    coarse,
                    probes_exact,
                    half_extents,
                    bounding_box,
                    shape,
                });
            }
            by_link.push(start..shapes.len());
        }
        let self_pairs = self_collision_pairs(model, &by_link, &hand.self_collision_ignore);
        Ok(Self { shapes, by_link, self_pairs })
    }

    /// The shapes of link `link`.
    pub fn of_link(&self, link: usize) -> &[LinkShape] {
        &self.shapes[self.by_link[link].clone()]
    }
}

#[cfg(test)]
impl LinkShape {
    /// `shape` alone on link 0, its frame the link's, for unit tests of shape queries (no
    /// probes, bounds from parry's AABB).
    pub(crate) fn for_test(shape: SharedShape) -> Self {
        let aabb = shape.compute_local_aabb();
        let (centre, half) = (
            super::convert::to_point(aabb.center()),
            super::convert::to_nalgebra(aabb.half_extents()),
        );
        Self {
            link: 0,
            origin: Isometry3::identity(),
            centre,
            radius: half.norm(),
            probes: Vec::new(),
            coarse: Vec::new(),
            probes_exact: false,
            half_extents: None,
            bounding_box: (centre, half),
            shape,
        }
    }
}

/// A parry shape for one URDF geometry and its frame in the link frame; mesh hulls come from
/// (and go into) `hulls`.
fn parry_shape(
    geometry: &CollisionGeometry,
    origin: &Isometry3<f64>,
    hulls: &mut Hulls,
) -> Result<(SharedShape, Isometry3<f64>)> {
    Ok(match geometry {
        CollisionGeometry::Box { half_extents } => {
            (SharedShape::cuboid(half_extents.x, half_extents.y, half_extents.z), *origin)
        }
        CollisionGeometry::Capsule { radius, half_length } => {
            (SharedShape::capsule_z(*half_length, *radius), *origin)
        }
        CollisionGeometry::Cylinder { radius, half_length } => {
            // URDF cylinders run along z, parry's along y.
            let y_to_z =
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (SharedShape::cylinder(*half_length, *radius), origin * y_to_z)
        }
        CollisionGeometry::Sphere { radius } => (SharedShape::ball(*radius), *origin),
        CollisionGeometry::Mesh { path, scale, .. } => (hulls.get(path, scale)?, *origin),
    })
}

/// The probes of a primitive, in the URDF shape frame, spaced at most `spacing` times the radius
/// along a capsule; `None` for meshes (one ball about the hull's centre serves).
fn probes(geometry: &CollisionGeometry, spacing: f64) -> Option<Vec<Probe>> {
    // `n` points spaced evenly over [-h, h] (the centre alone for n = 1).
    let spaced = |h: f64, n: usize| {
        (0..n).map(move |i| if n == 1 { 0.0 } else { -h + 2.0 * h * i as f64 / (n - 1) as f64 })
    };
    Some(match *geometry {
        CollisionGeometry::Sphere { radius } => {
            vec![Probe { centre: Point3::origin(), inner: radius, outer: radius }]
        }
        CollisionGeometry::Capsule { radius, half_length } => {
            // Spaced at most radius / 4, outer = radius * sqrt(1 + 1/64), for the fine probes.
            let n = (2.0 * half_length / (spacing * radius)).ceil() as usize + 1;
            let gap = 2.0 * half_length / (n - 1).max(1) as f64;
            let outer = radius.hypot(0.5 * gap);
            spaced(half_length, n)
                .map(|z| Probe { centre: Point3::new(0.0, 0.0, z), inner: radius, outer })
                .collect()
        }
        CollisionGeometry::Cylinder { radius, half_length } => {
            let n = (2.0 * half_length / radius).ceil() as usize + 1;
            let gap = 2.0 * half_length / (n - 1).max(1) as f64;
            let outer = radius.hypot(0.5 * gap);
            spaced(half_length, n)
                .map(|z| Probe { centre: Point3::new(0.0, 0.0, z), inner: 0.0, outer })
                .collect()
        }
        CollisionGeometry::Box { half_extents: h } => {
            // Cells about as thick as the box's thinnest side.
            let side = 2.0 * h.min();
            let n = h.map(|e| ((2.0 * e / side).round() as usize).max(1));
            let cell = Vector3::from_fn(|k, _| 2.0 * h[k] / n[k] as f64);
            let outer = 0.5 * cell.norm();
            let mut balls = Vec::new();
            for i in 0..n.x {
                for j in 0..n.y {
                    for k in 0..n.z {
                        let at = Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                        let centre = Point3::from(at.component_mul(&cell) - h);
                        balls.push(Probe { centre, inner: 0.0, outer });
                    }
                }
            }
            balls
        }
        CollisionGeometry::Mesh { .. } => return None,
    })
}

/// The hulls of the mesh files built so far, by file and scale: fingers often share a fingertip
/// mesh (the LEAP hand's three fingers one `white_tip.obj`).
#[derive(Default)]
struct Hulls(Vec<(std::path::PathBuf, Vector3<f64>, SharedShape)>);

impl Hulls {
    /// The hull of `path`'s vertices scaled by `scale`, built on first use.
    fn get(&mut self, path: &Path, scale: &Vector3<f64>) -> Result<SharedShape> {
        if let Some((_, _, hull)) = self.0.iter().find(|(p, s, _)| p == path && s == scale) {
            return Ok(hull.clone());
        }
        let hull = convex_hull(path, scale)?;
        self.0.push((path.into(), *scale, hull.clone()));
        Ok(hull)
    }
}

/// The convex hull of a mesh file's vertices, scaled per axis, simplified to within
/// [`HULL_TOLERANCE`].
fn convex_hull(path: &Path, scale: &Vector3<f64>) -> Result<SharedShape> {
    let mesh = load_mesh(path, &LoadOptions::default())?;
    let points: Vec<_> = mesh
        .vertices()
        .iter()
        .map(|v| to_vector(&Point3::from(v.coords.component_mul(scale))))
        .collect();
    let hull = simplified_hull(&points, HULL_TOLERANCE).ok_or_else(|| Error::InvalidFile {
        path: path.into(),
        kind: "collision mesh",
        detail: "its convex hull is degenerate (all vertices on a plane or a line)".into(),
    })?;
    tracing::debug!(
        "{}: convex hull of {} vertices kept {}, every vertex within {:.3} mm",
        path.display(),
        hull.vertices.1,
        hull.vertices.0,
        hull.error * 1e3
    );
    Ok(hull.shape)
}

/// Link pairs for self-collision (see [`HandShapes::self_pairs`]).
fn self_collision_pairs(
    model: &HandModel,
    by_link: &[std::ops::Range<usize>],
    ignore: &[(usize, usize)],
) -> Vec<(usize, usize)> {
    let n = model.links.len();
    let mut parent = vec![None; n];
    for joint in &model.joints {
        parent[joint.child] = Some(joint.parent);
    }
    // The nearest ancestor that has shapes: links without shapes (knuckles, mounts) in between
    // do not separate neighbours.
    let shape_parent = |mut link: usize| {
        while let Some(p) = parent[link] {
            if !by_link[p].is_empty() {
                return Some(p);
            }
            link = p;
        }
        None
    };
    let mut pairs = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let adjacent = shape_parent(a) == Some(b) || shape_parent(b) == Some(a);
            let listed = ignore.contains(&(a, b)) || ignore.contains(&(b, a));
            if !by_link[a].is_empty() && !by_link[b].is_empty() && !adjacent && !listed {
                pairs.push((a, b));
            }
        }
    }
    pairs
}
