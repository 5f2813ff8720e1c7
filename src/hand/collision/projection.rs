//! The nearest point of the object's triangle mesh to a query point: parry's own BVH search
//! with squared distances, the hot loop of every probe and grid query.

use parry3d_f64::math::Vector;
use parry3d_f64::query::{PointProjection, PointQueryWithLocation};
use parry3d_f64::shape::{TriMesh, TrianglePointLocation};

/// The projection of `point` onto `mesh` (mesh frame, m) if the surface is within `max` (m):
/// the projection, the triangle it lies on and where on it. It is the answer of parry's
/// `mesh.project_local_point_and_get_location_with_max_dist(point, false, max)`, `is_inside`
/// by the pseudo-normals included, from the same BVH search over the same boxes and triangles
/// in the same order, with the same triangle projections; only the costs it compares are the
/// squares of parry's. parry takes a square root for every box it visits, about 80 per query
/// here, which was a tenth of a candidate's time.
///
/// Squaring a triangle's distance keeps every comparison between triangles, ties included (the
/// square of a distance is computed from parry's rounded distance, and squaring is strictly
/// increasing on these floats). A box's squared distance is compared with the best triangle's
/// squared distance, where parry compares their square roots: the two can disagree only where
/// the box lies as far as the best triangle to within rounding, and a triangle in that box
/// would then not be nearer to within rounding. The test below and a check of every query of
/// `datasets/generate.toml` (2.2 million) found the answers equal.
pub(crate) fn project(
    mesh: &TriMesh,
    point: Vector,
    max: f64,
) -> Option<(PointProjection, u32, TrianglePointLocation)> {
    search(mesh, point, max, false)
}

/// Whether `point` (mesh frame) is inside `mesh` by the pseudo-normals, if the surface is within
/// `max` (m) of it: parry's `mesh.contains_local_point(point)` where the surface lies nearer
/// than `max`, by the search of [`project`] bounded by `max`; `None` where it lies farther.
/// (parry searches the whole mesh; a bound that a surface point gives saves most of it.)
pub(crate) fn contains(mesh: &TriMesh, point: Vector, max: f64) -> Option<bool> {
    search(mesh, point, max, true).map(|(projection, ..)| projection.is_inside)
}

/// [`project`], with parry's `solid` flag: with it a point in a triangle's plane inside the
/// triangle projects onto itself, as parry's inside test asks.
fn search(
    mesh: &TriMesh,
    point: Vector,
    max: f64,
    solid: bool,
) -> Option<(PointProjection, u32, TrianglePointLocation)> {
    let (id, (_, (mut projection, location))) = mesh.bvh().find_best(
        max * max,
        |node, _| {
            let aabb = node.aabb();
            (aabb.mins - point).max(point - aabb.maxs).max(Vector::ZERO).length_squared()
        },
        |triangle, _| {
            let found = mesh.triangle(triangle).project_local_point_and_get_location(point, solid);
            let distance = (found.0.point - point).length();
            Some((distance * distance, found))
        },
    )?;
    projection.subshape = id;
    // The side by the pseudo-normal of the feature the point projects onto, as parry's
    // oriented meshes decide it.
    if let Some(pseudo_normals) = mesh.pseudo_normals_if_oriented() {
        let pseudo_normal = match location {
            TrianglePointLocation::OnFace(..) | TrianglePointLocation::OnSolid => {
                Some(mesh.triangle(id).scaled_normal())
            }
            TrianglePointLocation::OnEdge(i, _) => {
                pseudo_normals.edges_pseudo_normal.get(id as usize).map(|n| n[i as usize])
            }
            TrianglePointLocation::OnVertex(i) => {
                let vertex = mesh.indices()[id as usize][i as usize];
                pseudo_normals.vertices_pseudo_normal.get(vertex as usize).copied()
            }
        };
        if let Some(pseudo_normal) = pseudo_normal {
            projection.is_inside = (point - projection.point).dot(pseudo_normal) <= 0.0;
        }
    }
    Some((projection, id, location))
}

#[cfg(test)]
mod tests {
    use parry3d_f64::query::PointQuery;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::geometry::{Mesh, primitives};
    use crate::hand::ObjectCollider;

    /// Bit for bit parry's answer, inside and out, near and far, with and without a bound, on
    /// a sphere and (where ../shared has it) the YCB mustard bottle's scan.
    #[test]
    fn the_projection_is_parrys_bit_for_bit() {
        let mut meshes: Vec<Mesh> = vec![primitives::icosphere(0.05, 4)];
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let ycb = root.join("../shared/objects/ycb/006_mustard_bottle/nontextured.ply");
        if let Ok(mesh) = crate::io::load_mesh(&ycb, &Default::default()) {
            meshes.push(mesh);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for mesh in &meshes {
            let object = ObjectCollider::new(mesh).unwrap();
            let bounds = mesh.bounds();
            let (mut found, mut inside) = (0, 0);
            for i in 0..4000 {
                let point = Vector::from_array(std::array::from_fn(|k| {
                    rng.random_range(bounds.min[k] - 0.03..bounds.max[k] + 0.03)
                }));
                let max = [f64::MAX, f64::INFINITY, 0.002, 0.01, 0.03][i % 5];
                let ours = project(&object.mesh, point, max);
                let parrys = object
                    .mesh
                    .project_local_point_and_get_location_with_max_dist(point, false, max);
                match (ours, parrys) {
                    (None, None) => {}
                    (Some((p, id, location)), Some((q, (qid, qlocation)))) => {
                        let ours = (p.point, p.is_inside, p.subshape, id, format!("{location:?}"));
                        let theirs =
                            (q.point, q.is_inside, q.subshape, qid, format!("{qlocation:?}"));
                        assert_eq!(ours, theirs, "at {point:?} within {max}");
                        found += 1;
                        inside += usize::from(p.is_inside);
                    }
                    (ours, parrys) => panic!("at {point:?} within {max}: {ours:?} vs {parrys:?}"),
                }
                let inside = contains(&object.mesh, point, f64::MAX);
                assert_eq!(inside, Some(object.mesh.contains_local_point(point)), "at {point:?}");
            }
            assert!(found > 1000 && inside > 100, "{found} found, {inside} inside");
        }
    }
}
