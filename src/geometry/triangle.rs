//! The closest point on a triangle.

use nalgebra::Point3;

/// The point of triangle `(a, b, c)` closest to `p`, and its barycentric coordinates (they sum to
/// 1 and are all >= 0). Ericson, Real-Time Collision Detection, 5.1.5.
pub fn closest_point_on_triangle(
    p: &Point3<f64>,
    [a, b, c]: [&Point3<f64>; 3],
) -> (Point3<f64>, [f64; 3]) {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_dense_search_over_the_triangle() {
        let (a, b, c) =
            (Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.2, 0.0), Point3::new(0.3, 0.9, 0.4));
        for p in [
            Point3::new(0.4, 0.3, 0.5),
            Point3::new(-1.0, -1.0, 0.0),
            Point3::new(2.0, 0.1, -0.3),
            Point3::new(0.2, 2.0, 1.0),
            Point3::new(0.7, 0.7, -0.5),
        ] {
            let (q, w) = closest_point_on_triangle(&p, [&a, &b, &c]);
            let from_weights = Point3::from(a.coords * w[0] + b.coords * w[1] + c.coords * w[2]);
            assert!((q - from_weights).norm() < 1e-12);
            let n = 400;
            let best = (0..=n)
                .flat_map(|i| (0..=n - i).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                    (a + (b - a) * u + (c - a) * v - p).norm()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((q - p).norm() <= best + 1e-12 && (q - p).norm() > best - 5e-3, "{p}");
        }
    }
}
