//! Mass properties of a mesh taken as a uniform solid (or, when it does not enclose one, as a
//! uniform shell).

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use super::bounds::Aabb;
use super::soup::Soup;

/// How [`MassProperties::centre_of_mass`] was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MassModel {
    /// The mesh has no holes (no boundary edges): the centroid of the enclosed solid of uniform
    /// density. A few non-manifold edges, common in scans, do not prevent this.
    Solid,
    /// The mesh has holes: the area-weighted centroid of the surface.
    Shell,
}

/// Geometric mass properties in the object frame (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassProperties {
    /// Surface area (m^2).
    pub area: f64,
    /// Signed enclosed volume (m^3), positive for outward winding. Exact for a closed mesh; for
    /// one with holes it is the volume of the surface closed through the bounding box centre, only
    /// an estimate.
    pub volume: f64,
    /// Centre of mass (m), by [`MassProperties::model`].
    pub centre_of_mass: Point3<f64>,
    /// Whether the centre of mass is that of a solid or of a shell.
    pub model: MassModel,
    /// The largest distance from the centre of mass to the surface (m), which is reached at a
    /// vertex. The grasp-quality torque scale is its inverse.
    pub max_radius: f64,
    /// The bounding box.
    pub bounds: Aabb,
}

impl MassProperties {
    /// Computes the properties of `mesh`, which has `boundary_edges` (use
    /// [`Mesh::mass_properties`](super::Mesh::mass_properties)).
    pub(super) fn of(mesh: Soup<'_>, boundary_edges: usize) -> Self {
        let bounds = mesh.bounds();
        // Integrate about the box centre rather than the origin, so that a mesh far from the
        // origin does not lose precision to cancellation.
        let origin = bounds.centre();
        let (mut area, mut six_volume) = (0.0, 0.0);
        let (mut solid_moment, mut shell_moment) = (Vector3::zeros(), Vector3::zeros());
        for f in 0..mesh.triangles().len() {
            let [a, b, c] = mesh.corners(f).map(|p| p - origin);
            let v = a.dot(&b.cross(&c));
            let da = 0.5 * (b - a).cross(&(c - a)).norm();
            let sum = a + b + c;
            six_volume += v;
            area += da;
            solid_moment += sum * (v / 4.0);
            shell_moment += sum * (da / 3.0);
        }
        let (model, offset) = if boundary_edges == 0 && six_volume > 0.0 {
            (MassModel::Solid, solid_moment / six_volume)
        } else {
            (MassModel::Shell, shell_moment / area)
        };
        let centre_of_mass = origin + offset;
        let max_radius =
            mesh.vertices().iter().map(|p| (p - centre_of_mass).norm()).fold(0.0, f64::max);
        Self { area, volume: six_volume / 6.0, centre_of_mass, model, max_radius, bounds }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::geometry::{Mesh, primitives};

    #[test]
    fn box_far_from_the_origin_has_the_analytic_values() {
        let offset = Vector3::new(1.0e4, -2.0e4, 3.0e3);
        let cube = primitives::cuboid([0.1, 0.2, 0.3]);
        let moved: Vec<_> = cube.vertices().iter().map(|p| p + offset).collect();
        let mesh = Mesh::new(moved, cube.triangles().to_vec()).unwrap();
        let m = mesh.mass_properties();
        assert!((m.area - 2.0 * (0.02 + 0.03 + 0.06)).abs() < 1e-9);
        assert!((m.volume - 0.006).abs() < 1e-9);
        assert_eq!(m.model, MassModel::Solid);
        assert!((m.centre_of_mass - Point3::from(offset)).norm() < 1e-9);
        let half_diagonal = 0.5 * (0.01f64 + 0.04 + 0.09).sqrt();
        assert!((m.max_radius - half_diagonal).abs() < 1e-9);
    }

    #[test]
    fn fine_icosphere_converges_to_the_sphere() {
        let m = primitives::icosphere(2.0, 5).mass_properties();
        assert!((m.area / (16.0 * PI) - 1.0).abs() < 2e-3, "{}", m.area);
        assert!((m.volume / (32.0 / 3.0 * PI) - 1.0).abs() < 3e-3, "{}", m.volume);
        assert!(m.centre_of_mass.coords.norm() < 1e-12);
        assert!((m.max_radius - 2.0).abs() < 1e-12);
    }

    #[test]
    fn half_open_box_uses_the_shell_centroid() {
        // A unit cube without its top: five unit squares, shell centroid at z = (4 * 0.5 + 0) / 5
        // above the bottom face, i.e. z = -0.5 + 0.4 about the centre.
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        let triangles: Vec<_> = cube
            .triangles()
            .iter()
            .copied()
            .filter(|t| t.iter().any(|&i| cube.vertices()[i as usize].z < 0.0))
            .collect();
        assert_eq!(triangles.len(), 10);
        let m = Mesh::new(cube.vertices().to_vec(), triangles).unwrap().mass_properties();
        assert_eq!(m.model, MassModel::Shell);
        assert!((m.centre_of_mass - Point3::new(0.0, 0.0, -0.1)).norm() < 1e-12);
        assert!((m.area - 5.0).abs() < 1e-12);
    }
}
