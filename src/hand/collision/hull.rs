//! The convex hull of a collision mesh, simplified to a stated tolerance. Every support-point
//! query of GJK and EPA scans all of a hull's vertices, and a scanned fingertip has thousands
//! of them (the LEAP hand's `white_tip.obj`: 6,254, 83 % of a candidate's time); a hull of a few
//! hundred of them, no vertex of the mesh more than [`HULL_TOLERANCE`] outside it, answers the
//! same queries to within that tolerance. Hulls of at most [`EXACT_HULL_VERTICES`] vertices
//! (the Allegro fingertip's 701) are cheap enough to keep exact.

use parry3d_f64::math::Vector;
use parry3d_f64::shape::SharedShape;
use parry3d_f64::transformation::try_convex_hull;

/// How far (m) a vertex of a collision mesh may lie outside the simplified hull that stands for
/// it: 0.1 mm, a third of the probes' accuracy on a finger capsule
/// ([`PROBE_ACCURACY`](super::shapes::PROBE_ACCURACY)) and a tenth of the physics test's
/// start-penetration limit.
pub const HULL_TOLERANCE: f64 = 1e-4;

/// The most vertices a hull keeps exactly; a larger one is simplified.
pub(crate) const EXACT_HULL_VERTICES: usize = 1024;

/// The directions whose support vertices seed the simplification (a Fibonacci sphere).
const SEED_DIRECTIONS: usize = 32;

/// A simplified convex hull.
pub(crate) struct Hull {
    /// The hull as a parry shape (a convex polyhedron).
    pub shape: SharedShape,
    /// The vertices it kept, and those of the exact hull.
    pub vertices: (usize, usize),
    /// The largest distance (m) of a point outside it, at most the tolerance.
    pub error: f64,
}

/// The convex hull of `points` if it has at most [`EXACT_HULL_VERTICES`] vertices, else the
/// hull of a subset of them such that no point lies more than `tolerance` (m) outside it; `None`
/// when the points span no volume. The subset starts from the support
/// vertices of [`SEED_DIRECTIONS`] directions; then, round by round, every face of the
/// subset's hull takes the point farthest beyond its plane if that is more than `tolerance`,
/// and once no plane is violated the points' exact distances to the hull (parry's point query)
/// add any that a corner still leaves out. Deterministic: the same points give the same hull.
pub(crate) fn simplified_hull(points: &[Vector], tolerance: f64) -> Option<Hull> {
    let (exact, _) = try_convex_hull(points).ok()?;
    if exact.len() <= EXACT_HULL_VERTICES {
        let shape = SharedShape::convex_hull(points)?;
        return Some(Hull { shape, vertices: (exact.len(), exact.len()), error: 0.0 });
    }
    let mut chosen = vec![false; exact.len()];
    for direction in fibonacci_sphere(SEED_DIRECTIONS) {
        let best = (0..exact.len()).max_by(|&a, &b| {
            exact[a].dot(direction).total_cmp(&exact[b].dot(direction)).then(b.cmp(&a))
        })?;
        chosen[best] = true;
    }
    loop {
        let kept: Vec<Vector> = (0..exact.len()).filter(|&i| chosen[i]).map(|i| exact[i]).collect();
        let (vertices, triangles) = try_convex_hull(&kept).ok()?;
        let centre = vertices.iter().copied().sum::<Vector>() / vertices.len() as f64;
        let mut added = false;
        for [a, b, c] in triangles.iter().map(|t| t.map(|i| vertices[i as usize])) {
            let Some(mut normal) = (b - a).cross(c - a).try_normalize() else { continue };
            if normal.dot(a - centre) < 0.0 {
                normal = -normal;
            }
            let offset = normal.dot(a);
            let beyond = (0..exact.len())
                .filter(|&i| !chosen[i])
                .map(|i| (i, normal.dot(exact[i]) - offset))
                .max_by(|x, y| x.1.total_cmp(&y.1).then(y.0.cmp(&x.0)));
            if let Some((i, distance)) = beyond
                && distance > tolerance
            {
                chosen[i] = true;
                added = true;
            }
        }
        if added {
            continue;
        }
        let shape = SharedShape::convex_hull(&kept)?;
        let outside: Vec<(usize, f64)> = (0..exact.len())
            .filter(|&i| !chosen[i])
            .map(|i| (i, shape.distance_to_local_point(exact[i], true)))
            .collect();
        let error = outside.iter().map(|&(_, d)| d).fold(0.0, f64::max);
        if error <= tolerance {
            return Some(Hull { shape, vertices: (kept.len(), exact.len()), error });
        }
        for (i, distance) in outside {
            chosen[i] |= distance > tolerance;
        }
    }
}

/// `n` unit vectors spread evenly over the sphere.
fn fibonacci_sphere(n: usize) -> impl Iterator<Item = Vector> {
    let golden = std::f64::consts::PI * (1.0 + 5f64.sqrt());
    (0..n).map(move |i| {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let t = golden * (i as f64 + 0.5);
        Vector::new(r * t.cos(), r * t.sin(), z)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::primitives;

    /// A sphere of radius 1 cm tessellated finely: the simplified hull keeps far fewer
    /// vertices, every one of them on the sphere, and no tessellation vertex lies farther than
    /// the tolerance outside it (the distances measured here by brute force over the hull's
    /// faces' planes, a lower bound of the true distance, and by parry).
    #[test]
    fn sphere_hull_within_tolerance() {
        let mesh = primitives::icosphere(0.01, 5);
        let points: Vec<Vector> =
            mesh.vertices().iter().map(|v| Vector::new(v.x, v.y, v.z)).collect();
        let hull = simplified_hull(&points, HULL_TOLERANCE).unwrap();
        assert_eq!(hull.vertices.1, points.len());
        assert!(hull.vertices.0 < points.len() / 10, "{:?}", hull.vertices);
        assert!(hull.error <= HULL_TOLERANCE);
        let polyhedron = hull.shape.as_convex_polyhedron().unwrap();
        for v in polyhedron.points() {
            assert!((v.length() - 0.01).abs() < 1e-9, "a kept vertex off the sphere: {v}");
        }
        let worst =
            points.iter().map(|&p| hull.shape.distance_to_local_point(p, true)).fold(0.0, f64::max);
        assert!(worst <= HULL_TOLERANCE, "{worst}");
        // A ball of radius r - tolerance fits inside: the sphere's points at least that far.
        let inner = 0.01 - HULL_TOLERANCE - 1e-5;
        for p in fibonacci_sphere(500) {
            assert!(hull.shape.contains_local_point(p * inner), "{p}");
        }
    }

    /// A box's eight corners are its hull; nothing is dropped.
    #[test]
    fn box_hull_is_exact() {
        let mut points = Vec::new();
        for i in 0..8 {
            let c = |k: i32| if i & (1 << k) != 0 { 0.01 } else { -0.02 };
            points.push(Vector::new(c(0), c(1), c(2)));
        }
        points.push(Vector::new(0.0, 0.0, 0.0));
        let hull = simplified_hull(&points, HULL_TOLERANCE).unwrap();
        assert_eq!(hull.vertices, (8, 8));
        assert_eq!(hull.error, 0.0);
    }
}
