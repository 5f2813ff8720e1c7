//! Signed distance primitives and their smooth union: the shapes category templates are built
//! from. Distances are in metres, negative inside.

use nalgebra::{Point3, Vector3};

/// A signed distance: negative inside, positive outside (m). For the rounded primitives it is
/// exact; after a smooth union it is a bound that is exact away from the blends.
pub type Distance = f64;

/// A capsule (sphere-swept segment) from `a` to `b` with radius `r`.
pub fn capsule(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>, r: f64) -> Distance {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm() - r
}

/// A cone with rounded ends: spheres of radius `ra` at `a` and `rb` at `b`, and their tangent
/// cone between.
pub fn round_cone(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>, ra: f64, rb: f64) -> Distance {
    // Inigo Quilez's exact round-cone distance.
    let ba = b - a;
    let l2 = ba.norm_squared();
    let rr = ra - rb;
    let a2 = l2 - rr * rr;
    let il2 = 1.0 / l2;
    let pa = p - a;
    let y = pa.dot(&ba);
    let z = y - l2;
    let x2 = (pa * l2 - ba * y).norm_squared();
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() * il2 - rb;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() * il2 - ra;
    }
    ((x2 * a2 * il2).sqrt() + y * rr) * il2 - ra
}

/// An axis-aligned box centred at `c` with half extents `h`, its edges rounded by `r` (the
/// rounding is inside the half extents).
pub fn rounded_box(p: &Point3<f64>, c: &Point3<f64>, h: &Vector3<f64>, r: f64) -> Distance {
    let q = (p - c).abs() - h + Vector3::repeat(r);
    q.sup(&Vector3::zeros()).norm() + q.max().min(0.0) - r
}

/// A capped cylinder along z: centre `c`, radius `radius`, half height `half`, edges rounded by
/// `r`.
pub fn rounded_cylinder(
    p: &Point3<f64>,
    c: &Point3<f64>,
    radius: f64,
    half: f64,
    r: f64,
) -> Distance {
    let d = p - c;
    let q = [(d.x * d.x + d.y * d.y).sqrt() - radius + r, d.z.abs() - half + r];
    let outside = (q[0].max(0.0).powi(2) + q[1].max(0.0).powi(2)).sqrt();
    outside + q[0].max(q[1]).min(0.0) - r
}

/// A torus: centre `c`, ring in the plane spanned by unit vectors `u` and `v`, ring radius
/// `major`, tube radius `minor`.
pub fn torus(
    p: &Point3<f64>,
    c: &Point3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    major: f64,
    minor: f64,
) -> Distance {
    let d = p - c;
    let (x, y) = (d.dot(u), d.dot(v));
    let axial = d - u * x - v * y;
    let ring = (x * x + y * y).sqrt() - major;
    (ring * ring + axial.norm_squared()).sqrt() - minor
}

/// The smooth union of two distances with blend radius `k` (m), polynomial smooth minimum.
pub fn smooth_union(a: Distance, b: Distance, k: f64) -> Distance {
    let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
    b + (a - b) * h - k * h * (1.0 - h)
}

/// `a` with `b` removed (sharp).
pub fn subtract(a: Distance, b: Distance) -> Distance {
    a.max(-b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_zero_on_their_surface_and_signed() {
        let o = Point3::origin();
        let a = Point3::new(0.0, 0.0, -1.0);
        let b = Point3::new(0.0, 0.0, 1.0);
        assert!((capsule(&Point3::new(0.5, 0.0, 0.3), &a, &b, 0.5)).abs() < 1e-15);
        assert!(capsule(&o, &a, &b, 0.5) < 0.0);
        assert!((round_cone(&Point3::new(0.0, 0.0, 1.3), &a, &b, 0.5, 0.3)).abs() < 1e-12);
        assert!((round_cone(&Point3::new(0.0, 0.0, -1.5), &a, &b, 0.5, 0.3)).abs() < 1e-12);
        let h = Vector3::new(1.0, 2.0, 3.0);
        assert!((rounded_box(&Point3::new(1.0, 0.0, 0.0), &o, &h, 0.1)).abs() < 1e-15);
        assert!((rounded_box(&Point3::new(2.0, 0.0, 0.0), &o, &h, 0.1) - 1.0).abs() < 1e-15);
        assert!((rounded_cylinder(&Point3::new(0.0, 0.7, 0.0), &o, 0.7, 1.0, 0.1)).abs() < 1e-15);
        assert!((rounded_cylinder(&Point3::new(0.0, 0.0, 1.0), &o, 0.7, 1.0, 0.1)).abs() < 1e-15);
        let (u, v) = (Vector3::x(), Vector3::y());
        assert!((torus(&Point3::new(1.2, 0.0, 0.0), &o, &u, &v, 1.0, 0.2)).abs() < 1e-15);
        assert!((torus(&Point3::new(0.0, 1.0, 0.2), &o, &u, &v, 1.0, 0.2)).abs() < 1e-15);
        assert!(smooth_union(0.3, 0.3, 0.1) < 0.3);
        assert_eq!(smooth_union(0.0, 5.0, 0.1), 0.0);
    }
}
