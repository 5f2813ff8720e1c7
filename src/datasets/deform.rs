//! Smooth space deformations that turn a category template into an instance: stretches, radial
//! scaling with cross-section shaping, hinges, local scaling and offsets, and global bend, taper
//! and twist. Each is a diffeomorphism for the bounded parameter ranges the categories use
//! (the derivative of every blend is bounded so that no fold can occur), so a closed, outward
//! template stays closed, outward and free of self-intersections.

use nalgebra::{Point3, Rotation3, Unit, Vector3};

/// 0 below `-width`, `x` above `width`, a quadratic blend between: a smooth `max(0, x)` whose
/// slope stays in [0, 1].
fn ramp(x: f64, width: f64) -> f64 {
    if x <= -width {
        0.0
    } else if x >= width {
        x
    } else {
        (x + width).powi(2) / (4.0 * width)
    }
}

/// Smoothstep from 0 at `a` to 1 at `b`.
pub fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Stretches coordinate `axis` by `factor` beyond `from` (towards `+` when `positive`, else
/// towards `-`), blended over `width` (m): everything past `from` moves with it.
pub fn stretch(
    p: Point3<f64>,
    axis: usize,
    from: f64,
    factor: f64,
    positive: bool,
    width: f64,
) -> Point3<f64> {
    let mut q = p;
    let sign = if positive { 1.0 } else { -1.0 };
    let beyond = sign * (p[axis] - from);
    q[axis] += sign * (factor - 1.0) * ramp(beyond, width);
    q
}

/// Scales the distance from the line `origin + t axis` by `scale_u` along `u` (made
/// perpendicular to the axis) and `scale_v` along `axis x u`, and shapes the cross-section towards a rounded square (`squareness` 0 keeps
/// it round, 1 gives a superellipse of exponent 4), for axial positions between `t0` and `t1`
/// (blended over `width`) and radii below `reach` (blended over at least `width`, more where the
/// scaling is strong, so that the map never folds).
#[allow(clippy::too_many_arguments)]
pub fn radial(
    p: Point3<f64>,
    origin: Point3<f64>,
    axis: Unit<Vector3<f64>>,
    u: Unit<Vector3<f64>>,
    (t0, t1): (f64, f64),
    (scale_u, scale_v, squareness): (f64, f64, f64),
    reach: f64,
    width: f64,
) -> Point3<f64> {
    let d = p - origin;
    let t = d.dot(&axis);
    // Make u perpendicular to the axis.
    let u = Unit::new_normalize(u.into_inner() - axis.into_inner() * u.dot(&axis));
    let v = axis.cross(&u);
    let (x, y) = (d.dot(&u), d.dot(&v));
    let r = (x * x + y * y).sqrt();
    // The radial fall-off must be wide enough that r -> r (1 + w(r) (s - 1)) stays increasing:
    // with a smoothstep over [reach, reach + W], |r w'| <= 1.5 (reach + W) / W, so W of three
    // times reach x (largest relative change) keeps the slope positive.
    let n = 2.0 + 2.0 * squareness;
    let corner = 2f64.powf(0.5 - 1.0 / n);
    let change = [scale_u, scale_v, scale_u * corner, scale_v * corner]
        .iter()
        .map(|s| (s - 1.0).abs())
        .fold(0.0, f64::max);
    let radial_width = width.max(3.0 * reach * change);
    let w = smoothstep(t0 - width, t0, t)
        * (1.0 - smoothstep(t1, t1 + width, t))
        * (1.0 - smoothstep(reach, reach + radial_width, r));
    if w == 0.0 || r == 0.0 {
        return p;
    }
    // Superellipse of exponent n through the same inscribed circle: radius factor
    // (|cos|^n + |sin|^n)^(-1/n), n from 2 (circle) to 4.
    let (c, s) = (x / r, y / r);
    let shape = (c.abs().powf(n) + s.abs().powf(n)).powf(-1.0 / n);
    let factor = 1.0 + w * (shape - 1.0);
    let (x2, y2) =
        (x * (1.0 + w * (scale_u - 1.0)) * factor, y * (1.0 + w * (scale_v - 1.0)) * factor);
    origin + axis.into_inner() * t + u.into_inner() * x2 + v * y2
}

/// Rotates the points on the far side of the plane through `pivot` with normal `side` about the
/// line through `pivot` along `hinge` by `angle` (rad), ramping in over `width` (m).
pub fn hinge(
    p: Point3<f64>,
    pivot: Point3<f64>,
    hinge: Unit<Vector3<f64>>,
    side: Unit<Vector3<f64>>,
    angle: f64,
    width: f64,
) -> Point3<f64> {
    let s = (p - pivot).dot(&side);
    let w = smoothstep(0.0, width, s);
    if w == 0.0 {
        return p;
    }
    pivot + Rotation3::from_axis_angle(&hinge, angle * w) * (p - pivot)
}

/// Scales about `centre` by `factor` within `radius`, fading out by `2 radius` (factor in
/// (0.5, 1.5) keeps it a diffeomorphism).
pub fn local_scale(p: Point3<f64>, centre: Point3<f64>, radius: f64, factor: f64) -> Point3<f64> {
    let d = p - centre;
    let w = 1.0 - smoothstep(radius, 2.0 * radius, d.norm());
    centre + d * (1.0 + w * (factor - 1.0))
}

/// Moves points within `radius` of `centre` by `offset`, fading out by `2 radius`
/// (`|offset| < radius / 2` keeps it a diffeomorphism).
pub fn local_offset(
    p: Point3<f64>,
    centre: Point3<f64>,
    radius: f64,
    offset: Vector3<f64>,
) -> Point3<f64> {
    let w = 1.0 - smoothstep(radius, 2.0 * radius, (p - centre).norm());
    p + offset * w
}

/// A global smooth deformation along coordinate `axis` about the point `centre`: bend (curvature
/// 1/m, towards coordinate `towards`), taper (relative radius change per metre) and twist
/// (rad per metre).
pub fn bend_taper_twist(
    p: Point3<f64>,
    centre: Point3<f64>,
    (axis, towards): (usize, usize),
    (curvature, taper, twist): (f64, f64, f64),
) -> Point3<f64> {
    let other = 3 - axis - towards;
    let d = p - centre;
    let t = d[axis];
    // Taper and twist the cross-section.
    let scale = 1.0 + taper * t;
    let (a, b) = (d[towards] * scale, d[other] * scale);
    let angle = twist * t;
    let (a, b) = (a * angle.cos() - b * angle.sin(), a * angle.sin() + b * angle.cos());
    // Bend: the axis becomes an arc of radius 1 / curvature.
    let mut q = Vector3::zeros();
    if curvature.abs() < 1e-12 {
        q[axis] = t;
        q[towards] = a;
    } else {
        let radius = 1.0 / curvature;
        let phi = t * curvature;
        q[axis] = (radius - a) * phi.sin();
        q[towards] = radius - (radius - a) * phi.cos();
    }
    q[other] = b;
    centre + q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretch_moves_only_the_far_side_and_keeps_order() {
        let near = stretch(Point3::new(0.0, 0.0, -0.1), 2, 0.0, 1.5, true, 0.01);
        assert_eq!(near, Point3::new(0.0, 0.0, -0.1));
        let far = stretch(Point3::new(0.0, 0.0, 0.2), 2, 0.0, 1.5, true, 0.01);
        assert!((far.z - 0.3).abs() < 1e-12);
        let mut last = f64::NEG_INFINITY;
        for i in 0..200 {
            let z = -0.05 + i as f64 * 0.0005;
            let moved = stretch(Point3::new(0.0, 0.0, z), 2, 0.0, 1.5, true, 0.01).z;
            assert!(moved > last);
            last = moved;
        }
    }

    #[test]
    fn radial_with_unit_scales_and_no_squareness_is_the_identity() {
        let p = Point3::new(0.01, 0.02, 0.05);
        let q = radial(
            p,
            Point3::origin(),
            Vector3::z_axis(),
            Vector3::x_axis(),
            (0.0, 0.1),
            (1.0, 1.0, 0.0),
            0.1,
            0.01,
        );
        assert!((p - q).norm() < 1e-15);
        let q = radial(
            p,
            Point3::origin(),
            Vector3::z_axis(),
            Vector3::x_axis(),
            (0.0, 0.1),
            (2.0, 1.0, 0.0),
            0.1,
            0.01,
        );
        assert!((q.x - 0.02).abs() < 1e-12 && (q.y - 0.02).abs() < 1e-12);
    }

    #[test]
    fn zero_bend_taper_twist_is_the_identity_and_bending_keeps_axis_length() {
        let c = Point3::new(0.0, 0.0, 0.0);
        let p = Point3::new(0.01, 0.02, 0.1);
        assert!((bend_taper_twist(p, c, (2, 0), (0.0, 0.0, 0.0)) - p).norm() < 1e-15);
        // A point on the axis keeps its arc length along the bent axis.
        let q = bend_taper_twist(Point3::new(0.0, 0.0, 0.1), c, (2, 0), (2.0, 0.0, 0.0));
        let chord = (q - c).norm();
        let expected = 2.0 * (1.0 / 2.0) * (0.1f64 * 2.0 / 2.0).sin();
        assert!((chord - expected).abs() < 1e-12);
    }
}
