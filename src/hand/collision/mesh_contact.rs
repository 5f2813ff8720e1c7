//! The contact between one link shape and the object mesh: parry's query, with the triangles
//! the shape's bounding box provably cannot reach skipped before their GJK.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::query::{Contact, DefaultQueryDispatcher, QueryDispatcher};

use super::convert::{to_point, to_pose};
use super::object::ObjectCollider;
use super::shapes::LinkShape;

/// How far beyond `prediction` (m) a triangle must provably be before it is skipped: far more
/// than GJK's error, far less than anything that matters.
const SKIP_MARGIN: f64 = 1e-6;

/// The closest (or deepest) contact of `shape`, placed at `frame` (shape frame to object frame),
/// with the object, if they are within `prediction` (m) of each other: what parry's
/// `contact(frame, shape, identity, mesh, prediction)` returns, bit for bit. parry runs GJK on
/// every triangle overlapping the shape's bounding box in the object frame, hundreds for a palm
/// on a dense mesh, though only a few are within `prediction` of it; triangles that a separating
/// axis of the box the shape lies in, in its own frame (one of the box's faces, or the triangle's
/// plane), shows farther than that are skipped, since parry would find no contact with them.
/// For a box that box is the shape itself; for a convex mesh (the LEAP hand's links), whose
/// every GJK step scans the hull's vertices, it is the hull's own bounding box. The rest go
/// through parry's own per-triangle query, in parry's order, with parry's rule for the best.
pub(crate) fn shape_mesh_contact(
    shape: &LinkShape,
    frame: &Isometry3<f64>,
    object: &ObjectCollider,
    prediction: f64,
) -> Option<Contact> {
    crate::profile::measure(crate::profile::Operation::ContactQuery, || {
        mesh_contact(shape, frame, object, prediction)
    })
}

fn mesh_contact(
    shape: &LinkShape,
    frame: &Isometry3<f64>,
    object: &ObjectCollider,
    prediction: f64,
) -> Option<Contact> {
    let pose = to_pose(frame);
    let (box_centre, half_extents) = shape.bounding_box;
    // parry's path for a shape against a composite shape: the query runs in the mesh's frame
    // (pose21) over the triangles the loosened box overlaps, and the result is flipped and
    // taken back to the object frame.
    let pos12 = pose.inv_mul(&ObjectCollider::pose());
    let pose21 = pos12.inverse();
    let aabb = shape.shape.compute_aabb(&pose21).loosened(prediction);
    let reach = prediction + SKIP_MARGIN;
    let mut best: Option<Contact> = None;
    for id in object.mesh.bvh().intersect_aabb(&aabb) {
        let triangle = object.mesh.triangle(id);
        // The corners relative to the box's centre, in the shape frame.
        let corners = [triangle.a, triangle.b, triangle.c]
            .map(|v| frame.inverse_transform_point(&to_point(v)) - box_centre.coords);
        if box_separated(&half_extents, &corners, reach) {
            continue;
        }
        if let Ok(Some(mut found)) =
            DefaultQueryDispatcher.contact(&pose21, &triangle, shape.shape.as_ref(), prediction)
            && best.is_none_or(|b| found.dist < b.dist)
        {
            found.subshape1 = id;
            best = Some(found);
        }
    }
    let mut found = best?.flipped();
    found.transform_by_mut(&pose, &ObjectCollider::pose());
    Some(found)
}

/// Whether the triangle `corners` (box frame, m) is farther than `reach` (m) from the box of
/// `half_extents` centred at the origin along one of the box's axes or the triangle's normal.
fn box_separated(half_extents: &Vector3<f64>, corners: &[Point3<f64>; 3], reach: f64) -> bool {
    for k in 0..3 {
        let (lo, hi) = corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c[k]), hi.max(c[k])));
        if lo > half_extents[k] + reach || hi < -half_extents[k] - reach {
            return true;
        }
    }
    let normal = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
    let length = normal.norm();
    if length == 0.0 {
        return false;
    }
    let normal = normal / length;
    let offset = normal.dot(&corners[0].coords).abs();
    let support = half_extents.component_mul(&normal).abs().sum();
    offset - support > reach
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use parry3d_f64::query::contact;

    use super::*;
    use crate::geometry::{Mesh, primitives};
    use crate::hand::LinkShape;

    /// Against parry's own query: the DLR/HIT hand's palm box and a finger capsule, and (where
    /// ../shared has them) a LEAP hand's convex mesh link, at random poses about a sphere and
    /// the YCB mustard bottle, many of them touching.
    #[test]
    fn a_shape_contact_is_parrys_bit_for_bit() {
        let (hand, shapes) = crate::hand::collision::dlr_hand();
        let palm = shapes.of_link(hand.palm)[0].clone();
        assert!(palm.half_extents.is_some(), "the palm is a box");
        let finger = hand.model.link("index_medial").expect("the DLR hand's index");
        let capsule = shapes.of_link(finger)[0].clone();
        let mut tested: Vec<(&str, LinkShape)> = vec![("palm", palm), ("capsule", capsule)];
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        if let Ok(leap) = crate::hand::load_hand_description(
            root.join("datasets/hands/leap/leap_hand_right.toml"),
        ) {
            let leap_shapes = crate::hand::HandShapes::new(&leap).unwrap();
            let tip = leap.model.link("fingertip").expect("the LEAP index fingertip");
            tested.push(("leap fingertip", leap_shapes.of_link(tip)[0].clone()));
        }
        let mut meshes: Vec<Mesh> = vec![primitives::icosphere(0.05, 4)];
        let ycb = root.join("../shared/objects/ycb/006_mustard_bottle/nontextured.ply");
        if let Ok(mesh) = crate::io::load_mesh(&ycb, &Default::default()) {
            meshes.push(mesh);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for (name, shape) in &tested {
            let (mut touching, mut skipped_some) = (0, 0);
            for mesh in &meshes {
                let object = ObjectCollider::new(mesh).unwrap();
                let bounds = mesh.bounds();
                for _ in 0..300 {
                    let centre = Vector3::from_fn(|k, _| {
                        rng.random_range(bounds.min[k] - 0.02..bounds.max[k] + 0.02)
                    });
                    let rotation = UnitQuaternion::from_euler_angles(
                        rng.random_range(-3.0..3.0),
                        rng.random_range(-3.0..3.0),
                        rng.random_range(-3.0..3.0),
                    );
                    let frame = Isometry3::from_parts(Translation3::from(centre), rotation);
                    let prediction = [0.0, 0.001, 0.004][rng.random_range(0..3)];
                    let ours = shape_mesh_contact(shape, &frame, &object, prediction);
                    let parrys = contact(
                        &to_pose(&frame),
                        shape.shape.as_ref(),
                        &ObjectCollider::pose(),
                        &object.mesh,
                        prediction,
                    )
                    .unwrap();
                    assert_eq!(ours, parrys, "{name} at {frame} within {prediction}");
                    if ours.is_some() {
                        touching += 1;
                        let aabb = shape.shape.compute_aabb(&to_pose(&frame)).loosened(prediction);
                        let overlapping = object.mesh.bvh().intersect_aabb(&aabb).count();
                        let (c, h) = shape.bounding_box;
                        let kept = object
                            .mesh
                            .bvh()
                            .intersect_aabb(&aabb)
                            .filter(|&id| {
                                let t = object.mesh.triangle(id);
                                let corners = [t.a, t.b, t.c].map(|v| {
                                    frame.inverse_transform_point(&to_point(v)) - c.coords
                                });
                                !box_separated(&h, &corners, prediction + SKIP_MARGIN)
                            })
                            .count();
                        if kept < overlapping {
                            skipped_some += 1;
                        }
                    }
                }
            }
            assert!(touching >= 30, "{name}: only {touching} poses touch");
            assert!(skipped_some * 2 >= touching, "{name}: {skipped_some} of {touching} skip");
        }
    }

    #[test]
    fn separating_axes_show_only_true_gaps() {
        let h = Vector3::new(0.01, 0.02, 0.03);
        let tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
            [Point3::from(a), Point3::from(b), Point3::from(c)]
        };
        // 1 mm beyond the +x face, parallel to it: separated for a reach below 1 mm only.
        let beyond = tri([0.011, 0.0, 0.0], [0.011, 0.01, 0.0], [0.011, 0.0, 0.01]);
        assert!(box_separated(&h, &beyond, 0.0009));
        assert!(!box_separated(&h, &beyond, 0.0011));
        // A tilted triangle beyond a box edge, separated only along its own normal: its plane
        // x + y = 0.0317 lies 1.2 mm (0.0017 / sqrt 2) beyond the box's edge x + y = 0.03.
        let s = 0.0317;
        let tilted = tri([s, 0.0, -0.01], [0.0, s, -0.01], [s / 2.0, s / 2.0, 0.01]);
        let gap = (s - 0.03) / 2f64.sqrt();
        assert!(box_separated(&h, &tilted, gap - 1e-6));
        assert!(!box_separated(&h, &tilted, gap + 1e-6));
        // A triangle through the box is never separated.
        let through = tri([-0.05, 0.0, 0.0], [0.05, 0.001, 0.0], [0.0, 0.0, 0.001]);
        assert!(!box_separated(&h, &through, 0.0));
    }
}
