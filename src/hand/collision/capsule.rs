//! A closed-form separation test for pairs of capsules (and balls), so that self-collision
//! checks run parry's GJK only on pairs that may touch.

use nalgebra::{Isometry3, Point3};

use super::convert::to_point;
use super::shapes::LinkShape;

/// How far beyond touching (m) two capsules must provably be before parry's query is skipped:
/// far more than rounding, far less than anything that matters.
const APART_MARGIN: f64 = 1e-6;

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

/// Whether shapes `a` and `b`, placed at `frame_a` and `frame_b`, are both capsules or balls and
/// provably apart: their axes farther apart than the radii plus a micrometre. parry's contact
/// query with no prediction finds nothing for such a pair.
pub(crate) fn capsules_apart(
    a: &LinkShape,
    frame_a: &Isometry3<f64>,
    b: &LinkShape,
    frame_b: &Isometry3<f64>,
) -> bool {
    match (axis(a, frame_a), axis(b, frame_b)) {
        (Some((p1, q1, r1)), Some((p2, q2, r2))) => {
            segment_distance(&p1, &q1, &p2, &q2) > r1 + r2 + APART_MARGIN
        }
        _ => false,
    }
}

/// The distance (m) between the segments `p1 q1` and `p2 q2` (Ericson, Real-Time Collision
/// Detection, 5.1.9: the closest parameters, clamped to the segments).
pub(crate) fn segment_distance(
    p1: &Point3<f64>,
    q1: &Point3<f64>,
    p2: &Point3<f64>,
    q2: &Point3<f64>,
) -> f64 {
    const TINY: f64 = 1e-18;
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (s, t) = if a <= TINY && e <= TINY {
        (0.0, 0.0)
    } else if a <= TINY {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= TINY {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denominator = a * e - b * b;
            let s = if denominator > 0.0 {
                ((b * f - c * e) / denominator).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) / e;
            if t < 0.0 {
                ((-c / a).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) / a).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm()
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

    /// Against parry: over random configurations of the DLR/HIT hand, no pair of its
    /// self-collision shapes called apart has a contact by parry's query.
    #[test]
    fn capsules_called_apart_have_no_parry_contact() {
        use parry3d_f64::query::contact;

        use crate::hand::Kinematics;
        use crate::hand::collision::convert::to_pose;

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
                        let found = contact(
                            &to_pose(&frame_a),
                            sa.shape.as_ref(),
                            &to_pose(&frame_b),
                            sb.shape.as_ref(),
                            0.0,
                        )
                        .unwrap();
                        touching += usize::from(found.is_some());
                        if capsules_apart(sa, &frame_a, sb, &frame_b) {
                            apart += 1;
                            assert!(found.is_none(), "{a} and {b} called apart: {found:?}");
                        }
                    }
                }
            }
        }
        assert!(touching > 0, "no configuration self-collides");
        assert!(apart * 2 > pairs, "only {apart} of {pairs} pairs called apart");
    }
}
