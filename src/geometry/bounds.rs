//! Axis-aligned bounding boxes.

use nalgebra::{Point3, Vector3};
use serde::Serialize;

/// An axis-aligned box in the object frame, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Aabb {
    /// The corner with the smallest coordinates.
    pub min: Point3<f64>,
    /// The corner with the largest coordinates.
    pub max: Point3<f64>,
}

impl Aabb {
    /// The smallest box holding every point, or `None` for no points.
    pub fn from_points<'a>(points: impl IntoIterator<Item = &'a Point3<f64>>) -> Option<Self> {
        let mut points = points.into_iter();
        let first = *points.next()?;
        Some(points.fold(Self { min: first, max: first }, |b, p| Self {
            min: b.min.inf(p),
            max: b.max.sup(p),
        }))
    }

    /// Edge lengths along x, y and z (m).
    pub fn size(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// The box's centre.
    pub fn centre(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Length of the main diagonal (m): a scale for tolerances.
    pub fn diagonal(&self) -> f64 {
        self.size().norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_of_points_has_their_extremes() {
        let points = [Point3::new(1.0, -2.0, 0.5), Point3::new(-1.0, 3.0, 0.0)];
        let b = Aabb::from_points(&points).unwrap();
        assert_eq!(b.min, Point3::new(-1.0, -2.0, 0.0));
        assert_eq!(b.max, Point3::new(1.0, 3.0, 0.5));
        assert_eq!(b.centre(), Point3::new(0.0, 0.5, 0.25));
        assert!(Aabb::from_points(&[]).is_none());
    }
}
