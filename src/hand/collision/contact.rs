//! The contact of a link with the object: the surface point nearest to the link and the outward
//! normal there.

use nalgebra::{Point3, UnitVector3};

use super::convert::to_point;
use super::mesh_contact::shape_mesh_contact;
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
    let link_pose = kinematics.link_pose(link);
    for shape in shapes.of_link(link) {
        if shape.probes_exact {
            // The probe nearest the surface, within the probes' accuracy: parry's contact query
            // would run GJK on every triangle near the shape's bounding box.
            for probe in &shape.probes {
                let c = link_pose * probe.centre;
                let Some(surface) = object.nearest_within(&c, probe.inner + distance) else {
                    continue;
                };
                let offset = c - surface.point;
                let gap =
                    if surface.query_inside { 0.0 } else { (offset.norm() - probe.inner).max(0.0) };
                if best.is_some_and(|b| b.distance <= gap) {
                    continue;
                }
                let towards = UnitVector3::try_new(-offset, 1e-12)
                    .map_or(-surface.normal.into_inner(), |d| d.into_inner());
                best = Some(SurfaceContact {
                    surface: surface.point,
                    normal: surface.normal,
                    distance: gap,
                    link_point: c + towards * probe.inner,
                });
            }
            continue;
        }
        // The outer balls of the coarse probes hold the shape: when the surface is farther than
        // `distance` from each of them, parry's query would find nothing.
        if shape
            .coarse
            .iter()
            .all(|p| object.known_farther(&(link_pose * p.centre), p.outer + distance))
        {
            continue;
        }
        let Some(found) = shape_mesh_contact(shape, &(link_pose * shape.origin), object, distance)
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
