//! The 4-D surflet-pair feature (Wahl et al.; Drost et al.'s point-pair feature) and its
//! quantisation into hash keys.

use super::config::AlignConfig;
use crate::geometry::Surflet;

/// The rotation- and translation-invariant feature of an ordered surflet pair:
/// `(|d|, angle(n1, d), angle(n2, d), angle(n1, n2))` with `d = p2 - p1` (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairFeature {
    /// Distance between the points (m).
    pub distance: f64,
    /// Angle between the first normal and `d` (rad).
    pub angle1: f64,
    /// Angle between the second normal and `d` (rad).
    pub angle2: f64,
    /// Angle between the normals (rad).
    pub normals: f64,
}

impl PairFeature {
    /// The feature of the ordered pair `(a, b)`, or `None` for coincident points.
    pub fn new(a: &Surflet, b: &Surflet) -> Option<Self> {
        let d = b.point - a.point;
        let distance = d.norm();
        if distance <= f64::EPSILON {
            return None;
        }
        let d = d / distance;
        let angle = |x: f64| x.clamp(-1.0, 1.0).acos();
        Some(Self {
            distance,
            angle1: angle(a.normal.dot(&d)),
            angle2: angle(b.normal.dot(&d)),
            normals: angle(a.normal.dot(&b.normal)),
        })
    }

    /// The hash key of the feature's cell for bins of `distance_bin` (m) and `angle_bin` (rad).
    pub fn key(&self, distance_bin: f64, angle_bin: f64) -> u64 {
        let cell = |v: f64, bin: f64| (v / bin) as u64 & 0xffff;
        cell(self.distance, distance_bin)
            | cell(self.angle1, angle_bin) << 16
            | cell(self.angle2, angle_bin) << 32
            | cell(self.normals, angle_bin) << 48
    }
}

/// The bin widths of a config for an object of `diameter` (m).
pub(super) fn bins(config: &AlignConfig, diameter: f64) -> (f64, f64) {
    (config.distance_bin * diameter, config.angle_bin)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, UnitVector3, Vector3};

    use super::*;

    #[test]
    fn the_feature_is_invariant_to_rigid_motion() {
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
        let (f, g) =
            (PairFeature::new(&a, &b).unwrap(), PairFeature::new(&moved(&a), &moved(&b)).unwrap());
        assert!((f.distance - g.distance).abs() < 1e-12);
        assert!((f.angle1 - g.angle1).abs() < 1e-12 && (f.angle2 - g.angle2).abs() < 1e-12);
        assert!((f.normals - g.normals).abs() < 1e-12);
        assert_eq!(f.key(0.01, 0.2), g.key(0.01, 0.2));
        assert!((f.distance - (0.01f64 + 0.09 + 0.01).sqrt()).abs() < 1e-12);
    }
}
