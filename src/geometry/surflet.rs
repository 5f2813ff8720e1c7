//! Surflets (oriented surface points) and the paper's surflet distance, eq. 2.

use nalgebra::{Point3, UnitVector3};
use serde::{Deserialize, Serialize};

/// The paper's patch radius r (m): the neighbourhood around a contact compared during warping.
pub const PAPER_PATCH_RADIUS: f64 = 0.013;

/// How many surflets the paper's patch of radius [`PAPER_PATCH_RADIUS`] holds.
pub const PAPER_PATCH_POINTS: usize = 100;

/// The default sampling density (surflets per square metre), about 188,349 m^-2: a disc of radius
/// [`PAPER_PATCH_RADIUS`] then holds [`PAPER_PATCH_POINTS`] surflets on average, as in the paper.
pub const PAPER_DENSITY: f64 =
    PAPER_PATCH_POINTS as f64 / (std::f64::consts::PI * PAPER_PATCH_RADIUS * PAPER_PATCH_RADIUS);

/// A surface point with its unit outward normal, in the object frame (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Surflet {
    /// The point on the surface (m).
    pub point: Point3<f64>,
    /// The unit outward surface normal at `point`.
    pub normal: UnitVector3<f64>,
}

impl Surflet {
    /// A surflet from a point and a unit normal.
    pub fn new(point: Point3<f64>, normal: UnitVector3<f64>) -> Self {
        Self { point, normal }
    }

    /// The surflet distance (eq. 2) from `self` to `other`; see [`surflet_distance`].
    #[inline]
    pub fn distance(&self, other: &Surflet) -> f64 {
        surflet_distance(self, other)
    }
}

/// The paper's surflet distance, eq. 2:
///
/// `d = |p1 - p2| / 4 + theta / 100 + |p1 - p2| * theta`, with `theta = acos(n1 . n2)` in radians
/// and positions in metres. It is symmetric and zero only for equal surflets, but not a metric
/// (no triangle inequality). Its first term bounds it from below, `d >= |p1 - p2| / 4`, which is
/// what makes exact nearest-neighbour search with a Euclidean k-d tree possible
/// ([`crate::geometry::SurfletCloud::nearest_surflet`]).
#[inline]
pub fn surflet_distance(a: &Surflet, b: &Surflet) -> f64 {
    let euclidean = (a.point - b.point).norm();
    let theta = a.normal.dot(&b.normal).clamp(-1.0, 1.0).acos();
    0.25 * euclidean + 0.01 * theta + euclidean * theta
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use nalgebra::Vector3;

    use super::*;

    fn surflet(p: [f64; 3], n: [f64; 3]) -> Surflet {
        Surflet::new(Point3::from(p), UnitVector3::new_normalize(Vector3::from(n)))
    }

    #[test]
    fn distance_matches_eq_2_on_hand_computed_cases() {
        let a = surflet([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        // Same normal, 0.4 m apart: only the position term, 0.4 / 4.
        assert!((a.distance(&surflet([0.4, 0.0, 0.0], [0.0, 0.0, 1.0])) - 0.1).abs() < 1e-15);
        // Same point, normals at right angles: only the angle term, (pi/2) / 100.
        let b = surflet([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert!((a.distance(&b) - PI / 200.0).abs() < 1e-15);
        // Both: 2 m apart, opposite normals: 2/4 + pi/100 + 2 pi.
        let c = surflet([0.0, 2.0, 0.0], [0.0, 0.0, -1.0]);
        assert!((a.distance(&c) - (0.5 + PI / 100.0 + 2.0 * PI)).abs() < 1e-12);
        assert_eq!(a.distance(&c), c.distance(&a));
        assert_eq!(a.distance(&a), 0.0);
    }

    #[test]
    fn paper_density_puts_100_points_in_a_patch() {
        let in_patch = PAPER_DENSITY * PI * PAPER_PATCH_RADIUS.powi(2);
        assert!((in_patch - 100.0).abs() < 1e-9);
        assert!((PAPER_DENSITY - 188_349.0).abs() < 1.0, "{PAPER_DENSITY}");
    }
}
