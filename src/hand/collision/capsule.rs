//! Closed-form queries between pairs of capsules (and balls), so that self-collision checks
//! need parry's GJK/EPA only for other shapes: a capsule is a segment grown by its radius, so
//! two capsules overlap by the radii minus the distance of their axes (parry's segment closest
//! points), along the line joining the axes' closest points.

use nalgebra::{Isometry3, Point3, UnitVector3};
use parry3d_f64::query::closest_points::closest_points_segment_segment_with_locations_nD;
use parry3d_f64::shape::SegmentPointLocation;

use super::convert::{to_point, to_vector};
use super::shapes::LinkShape;

/// Axes closer than this (m) are treated as crossing: the way out is then not the line between
/// their closest points, and parry's query decides.
const CROSSING: f64 = 1e-9;

/// The axis segment (object frame) and radius of a capsule or ball shape placed at `frame`
/// (shape frame to object frame); `None` for other shapes.
fn axis(shape: &LinkShape, frame: &Isometry3<f64>) -> Option<(Point3<f64>, Point3<f64>, f64)> {
    let s = shape.shape.as_ref();
    if let Some(c) = s.as_capsule() {
        Some((frame * to_point(c.segment.a), frame * to_point(c.segment.b), c.radius))
    } else {
        s.as_ball().map(|b| (frame * Point3::origin(), frame * Point3::origin(), b.radius))
    }
}

/// The contact of two capsules or balls (object frame, m), as parry's contact query with no
/// prediction reports it: the deepest points of each, the outward normal of the first, and the
/// signed distance (negative when they overlap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CapsuleContact {
    /// The point of the first shape deepest in the second.
    pub point1: Point3<f64>,
    /// The point of the second shape deepest in the first.
    pub point2: Point3<f64>,
    /// The first shape's outward normal at `point1`, towards the second.
    pub normal1: UnitVector3<f64>,
    /// The distance between the shapes (m): negative by the depth of their overlap.
    pub dist: f64,
}

/// What the closed form says of a pair of shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CapsulePair {
    /// Both are capsules or balls, farther apart than touching.
    Apart,
    /// Both are capsules or balls, touching or overlapping.
    Contact(CapsuleContact),
    /// Not both capsules or balls, or their axes cross: ask parry.
    Unknown,
}

/// The contact of shapes `a` and `b`, placed at `frame_a` and `frame_b` (shape frame to object
/// frame), in closed form where both are capsules or balls whose axes do not cross.
pub(crate) fn capsule_contact(
    a: &LinkShape,
    frame_a: &Isometry3<f64>,
    b: &LinkShape,
    frame_b: &Isometry3<f64>,
) -> CapsulePair {
    let (Some((p1, q1, r1)), Some((p2, q2, r2))) = (axis(a, frame_a), axis(b, frame_b)) else {
        return CapsulePair::Unknown;
    };
    let (c1, c2) = closest_points(&p1, &q1, &p2, &q2);
    let gap = c2 - c1;
    let d = gap.norm();
    if d > r1 + r2 {
        return CapsulePair::Apart;
    }
    if d < CROSSING {
        return CapsulePair::Unknown;
    }
    let normal1 = UnitVector3::new_unchecked(gap / d);
    CapsulePair::Contact(CapsuleContact {
        point1: c1 + normal1.into_inner() * r1,
        point2: c2 - normal1.into_inner() * r2,
        normal1,
        dist: d - r1 - r2,
    })
}

/// The signed distance (m) between two capsules or balls placed at `frame_a` and `frame_b`
/// (shape frame to object frame): their axes' distance minus their radii, negative by the depth
/// of their overlap; `None` unless both are capsules or balls.
pub(crate) fn capsule_distance(
    a: &LinkShape,
    frame_a: &Isometry3<f64>,
    b: &LinkShape,
    frame_b: &Isometry3<f64>,
) -> Option<f64> {
    let ((p1, q1, r1), (p2, q2, r2)) = (axis(a, frame_a)?, axis(b, frame_b)?);
    let (c1, c2) = closest_points(&p1, &q1, &p2, &q2);
    Some((c2 - c1).norm() - r1 - r2)
}

/// The distance (m) between the segments `p1 q1` and `p2 q2`.
#[cfg(test)]
fn segment_distance(p1: &Point3<f64>, q1: &Point3<f64>, p2: &Point3<f64>, q2: &Point3<f64>) -> f64 {
    let (c1, c2) = closest_points(p1, q1, p2, q2);
    (c1 - c2).norm()
}

/// The closest points of the segments `p1 q1` and `p2 q2`: where parry's closed form (Ericson,
/// Real-Time Collision Detection, 5.1.9: the closest parameters, clamped to the segments) puts
/// them on each, as `p + s (q - p)`. Axes parallel to within rounding (about 1e-5 rad for
/// fingers) take parry's `s = 0`, one closest pair of many at the same distance.
fn closest_points(
    p1: &Point3<f64>,
    q1: &Point3<f64>,
    p2: &Point3<f64>,
    q2: &Point3<f64>,
) -> (Point3<f64>, Point3<f64>) {
    let [a1, b1, a2, b2] = [p1, q1, p2, q2].map(to_vector);
    let (s, t) = closest_points_segment_segment_with_locations_nD((&a1, &b1), (&a2, &b2));
    let along = |location: SegmentPointLocation| match location {
        SegmentPointLocation::OnVertex(i) => f64::from(i),
        SegmentPointLocation::OnEdge([_, s]) => s,
    };
    (p1 + (q1 - p1) * along(s), p2 + (q2 - p2) * along(t))
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn segment_distances_match_dense_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let point = |rng: &mut ChaCha8Rng| {
            Point3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        };
        for case in 0..200 {
            let (p1, mut q1, p2, q2) =
                (point(&mut rng), point(&mut rng), point(&mut rng), point(&mut rng));
            if case % 10 == 0 {
                q1 = p1; // a point against a segment
            }
            let exact = segment_distance(&p1, &q1, &p2, &q2);
            let n = 400;
            let mut sampled = f64::INFINITY;
            for i in 0..=n {
                let x = p1 + (q1 - p1) * (i as f64 / n as f64);
                for j in 0..=n {
                    let y = p2 + (q2 - p2) * (j as f64 / n as f64);
                    sampled = sampled.min((x - y).norm());
                }
            }
            // Sampling never beats the true minimum and comes within half a step on each.
            let slack = 0.5 * ((q1 - p1).norm() + (q2 - p2).norm()) / n as f64;
            assert!(exact <= sampled + 1e-12, "case {case}: {exact} > {sampled}");
            assert!(exact >= sampled - slack - 1e-12, "case {case}: {exact} < {sampled} - {slack}");
        }
        // Parallel segments, side by side and end to end.
        let o = Point3::origin();
        let x = Point3::new(1.0, 0.0, 0.0);
        let up = |p: Point3<f64>| p + nalgebra::Vector3::new(0.0, 0.5, 0.0);
        assert!((segment_distance(&o, &x, &up(o), &up(x)) - 0.5).abs() < 1e-15);
        let beyond = |p: Point3<f64>| p + nalgebra::Vector3::new(3.0, 0.0, 0.0);
        assert!((segment_distance(&o, &x, &beyond(o), &beyond(x)) - 2.0).abs() < 1e-15);
    }

    /// Against parry: over random configurations of the DLR/HIT hand, every pair of its
    /// self-collision capsules called apart has no contact by parry's GJK/EPA query, and every
    /// contact is at least as deep as parry's (EPA's depth is a lower bound) and separates the
    /// pair when b moves by it along the normal.
    #[test]
    fn capsule_contacts_agree_with_parry() {
        use parry3d_f64::query::contact;

        use crate::hand::Kinematics;
        use crate::hand::collision::convert::{to_nalgebra, to_pose};

        let (hand, shapes) = crate::hand::collision::dlr_hand();
        let model = &hand.model;
        let mut kinematics = Kinematics::new(model);
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let (mut apart, mut touching, mut pairs) = (0, 0, 0);
        for _ in 0..300 {
            let q: Vec<f64> = (0..model.dof())
                .map(|d| {
                    let (lo, hi) = model.joints[model.dofs[d]].limits;
                    rng.random_range(lo..=hi)
                })
                .collect();
            kinematics.update(model, &Isometry3::identity(), &q);
            for &(a, b) in &shapes.self_pairs {
                for sa in shapes.of_link(a) {
                    let frame_a = kinematics.link_pose(a) * sa.origin;
                    for sb in shapes.of_link(b) {
                        let frame_b = kinematics.link_pose(b) * sb.origin;
                        pairs += 1;
                        let parry_contact = |frame_b: &Isometry3<f64>| {
                            let (pose_a, pose_b) = (to_pose(&frame_a), to_pose(frame_b));
                            contact(&pose_a, sa.shape.as_ref(), &pose_b, sb.shape.as_ref(), 0.0)
                                .unwrap()
                        };
                        let found = parry_contact(&frame_b);
                        match capsule_contact(sa, &frame_a, sb, &frame_b) {
                            CapsulePair::Apart => {
                                apart += 1;
                                assert!(found.is_none(), "{a} and {b} called apart: {found:?}");
                            }
                            CapsulePair::Contact(c) => {
                                touching += 1;
                                let found = found.expect("parry finds the contact too");
                                // EPA's depth is a lower bound (its polytope grows inside the
                                // Minkowski difference), within a few micrometres here.
                                assert!(c.dist <= found.dist + 1e-12, "{c:?} {found:?}");
                                assert!(c.dist > found.dist - 1e-5, "{c:?} {found:?}");
                                let normal = to_nalgebra(found.normal1);
                                assert!(c.normal1.dot(&normal) > 0.999, "{c:?} {found:?}");
                                // Moving b along the normal by just under the depth leaves
                                // them just touching; by just over, parry finds them apart.
                                let moved = |by: f64| {
                                    let out = c.normal1.into_inner() * (by - c.dist);
                                    let t = (frame_b.translation.vector + out).into();
                                    Isometry3::from_parts(t, frame_b.rotation)
                                };
                                let CapsulePair::Contact(t) =
                                    capsule_contact(sa, &frame_a, sb, &moved(-1e-7))
                                else {
                                    panic!("moved by less than the depth they should touch");
                                };
                                assert!((t.dist + 1e-7).abs() < 1e-12, "{t:?}");
                                assert!(parry_contact(&moved(1e-6)).is_none(), "{c:?}");
                            }
                            CapsulePair::Unknown => {}
                        }
                    }
                }
            }
        }
        assert!(touching > 20, "only {touching} of {pairs} pairs touch");
        assert!(apart * 2 > pairs, "only {apart} of {pairs} pairs called apart");
    }

    /// Two capsules of radius 1 cm whose axes cross at right angles 1.5 cm apart overlap by
    /// 5 mm along the line between the axes; a ball against a capsule's end cap likewise.
    #[test]
    fn crossing_capsules_overlap_by_the_radii_minus_the_axis_distance() {
        use parry3d_f64::shape::{Ball, Capsule, SharedShape};

        let capsule = |a: [f64; 3], b: [f64; 3], r: f64| {
            let (a, b) = (a.into(), b.into());
            LinkShape::for_test(SharedShape::new(Capsule::new(a, b, r)))
        };
        let x = capsule([-0.05, 0.0, 0.0], [0.05, 0.0, 0.0], 0.01);
        let y = capsule([0.0, -0.05, 0.015], [0.0, 0.05, 0.015], 0.01);
        let id = Isometry3::identity();
        let CapsulePair::Contact(c) = capsule_contact(&x, &id, &y, &id) else {
            panic!("they overlap");
        };
        assert!((c.dist + 0.005).abs() < 1e-15, "{c:?}");
        assert!((c.normal1.into_inner() - nalgebra::Vector3::z()).norm() < 1e-15);
        assert!((c.point1 - Point3::new(0.0, 0.0, 0.01)).norm() < 1e-15);
        assert!((c.point2 - Point3::new(0.0, 0.0, 0.005)).norm() < 1e-15);
        // Moved 6 mm further apart they do not touch.
        let up = Isometry3::translation(0.0, 0.0, 0.006);
        assert_eq!(capsule_contact(&x, &id, &y, &up), CapsulePair::Apart);
        // A ball of 5 mm 1.2 cm beyond the end cap at x = 5 cm: 3 mm overlap along x.
        let ball = LinkShape::for_test(SharedShape::new(Ball::new(0.005)));
        let at = Isometry3::translation(0.062, 0.0, 0.0);
        let CapsulePair::Contact(c) = capsule_contact(&x, &id, &ball, &at) else {
            panic!("they overlap");
        };
        assert!((c.dist + 0.003).abs() < 1e-15, "{c:?}");
        assert!((c.point1 - Point3::new(0.06, 0.0, 0.0)).norm() < 1e-15);
        // Crossing axes are left to parry.
        let z = capsule([0.0, 0.0, -0.05], [0.0, 0.0, 0.05], 0.01);
        assert_eq!(capsule_contact(&x, &id, &z, &id), CapsulePair::Unknown);
    }
}
