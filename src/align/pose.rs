//! The rigid transform that maps one surflet pair onto another.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::geometry::Surflet;

/// The rigid motion taking the ordered pair `(a1, a2)` onto `(b1, b2)`: each pair defines a frame
/// (origin at the pair's midpoint, x along `p2 - p1`, y along the part of `n1 + n2` orthogonal to
/// x, z = x x y), and the motion maps the first frame onto the second. `None` when a frame is
/// degenerate (coincident points, or both normals parallel to the pair's axis).
pub fn pair_transform(a: (&Surflet, &Surflet), b: (&Surflet, &Surflet)) -> Option<Isometry3<f64>> {
    let (ra, ca) = frame(a)?;
    let (rb, cb) = frame(b)?;
    let rotation = rb * ra.transpose();
    let rotation =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
    let translation = cb - rotation * ca;
    Some(Isometry3::from_parts(Translation3::from(translation), rotation))
}

/// The frame of a pair: rotation columns (x, y, z) and origin.
fn frame((s1, s2): (&Surflet, &Surflet)) -> Option<(Matrix3<f64>, Vector3<f64>)> {
    let x = s2.point - s1.point;
    let length = x.norm();
    if length <= f64::EPSILON {
        return None;
    }
    let x = x / length;
    let n = s1.normal.into_inner() + s2.normal.into_inner();
    let y = n - x * n.dot(&x);
    let y = if y.norm() > 1e-6 {
        y.normalize()
    } else {
        (s1.normal.into_inner() - x * s1.normal.dot(&x)).try_normalize(1e-6)?
    };
    let z = x.cross(&y);
    Some((Matrix3::from_columns(&[x, y, z]), (s1.point.coords + s2.point.coords) * 0.5))
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, UnitVector3};

    use super::*;

    #[test]
    fn the_transform_of_a_moved_pair_is_the_motion() {
        let a = Surflet::new(
            Point3::new(0.1, 0.0, 0.0),
            UnitVector3::new_normalize(Vector3::new(1.0, 0.2, 0.0)),
        );
        let b = Surflet::new(
            Point3::new(0.0, 0.3, 0.1),
            UnitVector3::new_normalize(Vector3::new(-0.3, 1.0, 0.5)),
        );
        let m = Isometry3::from_parts(
            Translation3::new(1.0, -2.0, 0.5),
            UnitQuaternion::from_euler_angles(0.4, 1.0, -2.0),
        );
        let moved = |s: &Surflet| Surflet::new(m * s.point, m.rotation * s.normal);
        let found = pair_transform((&a, &b), (&moved(&a), &moved(&b))).unwrap();
        assert!((found.translation.vector - m.translation.vector).norm() < 1e-12);
        assert!(found.rotation.angle_to(&m.rotation) < 1e-9);
    }
}
