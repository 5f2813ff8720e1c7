//! The contact of a link with the object: the surface point nearest to the link and the outward
//! normal there.

use nalgebra::{Point3, UnitVector3};
use parry3d_f64::query::contact;

use super::convert::{to_point, to_pose};
use super::object::ObjectCollider;
use super::shapes::HandShapes;
use crate::hand::Kinematics;

/// Where a link meets the object (object frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// The object's surface point (m).
    pub surface: Point3<f64>,
    /// The object's outward unit normal there.
    pub normal: UnitVector3<f64>,
    /// The gap (m), 0 when touching or penetrating.
    pub distance: f64,
    /// The link's own point nearest to the surface (m).
    pub link_point: Point3<f64>,
}

/// The contact of link `link` with the object, if one of its shapes is within `distance` (m) of
/// it, as of the last `kinematics.update`. Of several shapes the closest wins.
pub fn surface_contact(
    shapes: &HandShapes,
    kinematics: &Kinematics,
    object: &ObjectCollider,
    link: usize,
    distance: f64,
) -> Option<SurfaceContact> {
    let mut best: Option<SurfaceContact> = None;
    for shape in shapes.of_link(link) {
        let link_pose = kinematics.link_pose(link);
        let pose = to_pose(&(link_pose * shape.origin));
        let Ok(Some(found)) =
            contact(&pose, shape.shape.as_ref(), &ObjectCollider::pose(), &object.mesh, distance)
        else {
            continue;
        };
        if best.is_some_and(|b| b.distance <= found.dist.max(0.0)) {
            continue;
        }
        let surface = to_point(found.point2);
        // The outward normal of the triangle under the contact point: parry's normal2 points
        // towards the link, which is inward where the link penetrates.
        let normal = object.nearest(&surface).normal;
        best = Some(SurfaceContact {
            surface,
            normal,
            distance: found.dist.max(0.0),
            link_point: to_point(found.point1),
        });
    }
    best
}
