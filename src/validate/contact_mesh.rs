//! The physics test's contact mesh: the object's triangle mesh simplified within a distance
//! bound, since rapier's contact manifolds cost a convex test per triangle near each link (on
//! the default set's 21k-triangle bottle a held grasp took 1.2 s exact, 0.16 s simplified).
//!
//! meshoptimizer's quadric edge collapse (the only use of meshopt) removes as many triangles as
//! it can while its error estimate stays within a target. The estimate is no bound (0.87 mm
//! measured on that bottle at a 0.5 mm target), so [`contact_mesh`] measures the result
//! ([`deviation`]: every vertex, edge midpoint and face centre of each surface projected onto
//! the other with parry) and tightens the target until the measured distance is within the
//! tolerance.

use nalgebra::Point3;
use rapier3d_f64::math::Vector;
use rapier3d_f64::parry::query::PointQuery;
use rapier3d_f64::parry::shape::TriMesh;

use crate::geometry::Mesh;

/// Tries of a tighter target before the exact mesh is kept.
const TRIES: usize = 6;

/// `mesh` simplified so that its surface lies within `tolerance` (m) of the exact one, measured
/// by [`deviation`]; the mesh itself if `tolerance` is 0, nothing could be removed, or no target
/// met the bound (or left a valid mesh) within a few tries. The kept vertices are original ones,
/// so the simplified surface passes through the exact one's vertices.
pub fn contact_mesh(mesh: &Mesh, tolerance: f64) -> Mesh {
    if tolerance.is_nan() || tolerance <= 0.0 {
        return mesh.clone();
    }
    // The exact surface, built once for every try's measurement.
    let Some(exact) = surface(mesh) else { return mesh.clone() };
    let mut target = tolerance;
    for _ in 0..TRIES {
        let Some(coarse) = collapse(mesh, target) else { return mesh.clone() };
        let Some(simplified) = surface(&coarse) else { return mesh.clone() };
        let measured = farthest(mesh, &simplified).max(farthest(&coarse, &exact));
        if measured <= tolerance {
            return coarse;
        }
        // The estimate undershot by measured / target: aim that much lower, with a margin.
        target *= 0.8 * tolerance / measured;
    }
    mesh.clone()
}

/// meshoptimizer's simplification of `mesh` at error target `target` (m, absolute); `None`
/// when it removes nothing or leaves no valid mesh.
fn collapse(mesh: &Mesh, target: f64) -> Option<Mesh> {
    // Positions relative to the box centre, so that f32 keeps micrometres on a metre-sized object.
    let centre = mesh.bounds().centre();
    let positions: Vec<[f32; 3]> = mesh
        .vertices()
        .iter()
        .map(|p| {
            let d = p - centre;
            [d.x as f32, d.y as f32, d.z as f32]
        })
        .collect();
    let indices: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
    let kept = meshopt::simplify_decoder(
        &indices,
        &positions,
        0,
        target as f32,
        meshopt::SimplifyOptions::ErrorAbsolute,
        None,
    );
    if kept.len() >= indices.len() {
        return None;
    }
    // The kept vertices, renumbered in their original order.
    let mut used = vec![false; mesh.vertices().len()];
    kept.iter().for_each(|&i| used[i as usize] = true);
    let mut renumbered = vec![u32::MAX; used.len()];
    let mut vertices = Vec::new();
    for (i, _) in used.iter().enumerate().filter(|(_, used)| **used) {
        renumbered[i] = vertices.len() as u32;
        vertices.push(mesh.vertices()[i]);
    }
    let triangles =
        kept.chunks_exact(3).map(|t| [t[0], t[1], t[2]].map(|i| renumbered[i as usize])).collect();
    Mesh::new(vertices, triangles).ok()
}

/// The symmetric distance between the surfaces of `a` and `b` (m), measured at every vertex,
/// edge midpoint and face centre of each against the other's surface (infinite if parry refuses
/// either as a triangle mesh).
pub fn deviation(a: &Mesh, b: &Mesh) -> f64 {
    match (surface(a), surface(b)) {
        (Some(sa), Some(sb)) => farthest(a, &sb).max(farthest(b, &sa)),
        _ => f64::INFINITY,
    }
}

/// `mesh` as a parry triangle mesh, for distance queries; `None` if parry refuses it.
fn surface(mesh: &Mesh) -> Option<TriMesh> {
    TriMesh::new(mesh.vertices().iter().map(vector).collect(), mesh.triangles().to_vec()).ok()
}

fn vector(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// The largest distance from a vertex, edge midpoint or face centre of `from` to `surface`.
fn farthest(from: &Mesh, surface: &TriMesh) -> f64 {
    let distance = |p: Point3<f64>| surface.distance_to_local_point(vector(&p), false);
    let mut farthest = from.vertices().iter().map(|&p| distance(p)).fold(0.0, f64::max);
    for f in 0..from.triangles().len() {
        let [a, b, c] = from.corners(f);
        let mid = |p: &Point3<f64>, q: &Point3<f64>| Point3::from((p.coords + q.coords) / 2.0);
        let centre = Point3::from((a.coords + b.coords + c.coords) / 3.0);
        for p in [mid(&a, &b), mid(&b, &c), mid(&c, &a), centre] {
            farthest = farthest.max(distance(p));
        }
    }
    farthest
}
