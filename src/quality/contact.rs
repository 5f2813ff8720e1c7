//! A point contact on the object surface.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::geometry::Surflet;

/// A point contact in the object frame: where the finger touches (m) and the object's outward
/// surface normal there. The normal need not be exactly unit length (it is normalised when
/// wrenches are built), but it must be finite and non-zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// The contact point on the object surface (m, object frame).
    pub point: Point3<f64>,
    /// The object's outward surface normal at `point`.
    pub normal: Vector3<f64>,
}

impl Contact {
    /// A contact from a point and an outward normal.
    pub fn new(point: Point3<f64>, normal: Vector3<f64>) -> Self {
        Self { point, normal }
    }

    /// Whether the point is finite and the normal finite and of non-zero length.
    pub fn is_valid(&self) -> bool {
        let n = self.normal.norm();
        self.point.iter().all(|c| c.is_finite()) && n.is_finite() && n > 1e-12
    }
}

impl From<Surflet> for Contact {
    /// A contact at a surflet: its point and outward normal.
    fn from(s: Surflet) -> Self {
        Self { point: s.point, normal: s.normal.into_inner() }
    }
}
