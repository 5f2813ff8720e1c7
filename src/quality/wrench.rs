//! Contacts to primitive wrenches (see the module conventions in `quality`).

use std::f64::consts::TAU;

use nalgebra::{Point3, Vector3, Vector6};

use super::config::QualityConfig;
use super::contact::Contact;
use crate::geometry::MassProperties;

/// A wrench `(force, scaled torque)`, dimensionless, in the object frame.
pub type Wrench = Vector6<f64>;

/// Where torques are taken and how they are scaled: the object's centre of mass and
/// `1 / max radius`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchFrame {
    /// The torque reference point (m, object frame): the centre of mass.
    pub centre: Point3<f64>,
    /// Torque scale lambda (1/m): the inverse of the largest distance from `centre` to the
    /// surface.
    pub torque_scale: f64,
}

impl WrenchFrame {
    /// The frame of an object: its centre of mass and inverse maximum radius.
    pub fn of(mass: &MassProperties) -> Self {
        Self { centre: mass.centre_of_mass, torque_scale: 1.0 / mass.max_radius }
    }
}

/// Appends the `config.cone_edges` primitive wrenches of each contact to `out`, contact by
/// contact, edge by edge. Contacts must be valid ([`Contact::is_valid`]).
pub fn primitive_wrenches(
    contacts: &[Contact],
    frame: &WrenchFrame,
    config: &QualityConfig,
    out: &mut Vec<Wrench>,
) {
    let m = config.cone_edges;
    let mu = config.friction;
    let unit = 1.0 / (1.0 + mu * mu).sqrt();
    out.reserve(contacts.len() * m);
    for contact in contacts {
        let n = contact.normal.normalize();
        let arm = (contact.point - frame.centre) * frame.torque_scale;
        let (t1, t2) = tangent_basis(&n, &arm);
        for j in 0..m {
            let phi = TAU * j as f64 / m as f64;
            let f = (-n + (t1 * phi.cos() + t2 * phi.sin()) * mu) * unit;
            let tau = arm.cross(&f);
            out.push(Wrench::new(f.x, f.y, f.z, tau.x, tau.y, tau.z));
        }
    }
}

/// An orthonormal tangent basis `(t1, t2)` of a unit normal, with `t1 x t2 = n`.
///
/// `t1` points along the tangential part of the lever arm `p - c`, so the pyramid turns with the
/// object and the quality is invariant to rigid motions of object and contacts. Where the arm is
/// (nearly) parallel to the normal, as everywhere on a sphere about its centre, the normal force
/// has no torque and there is no such direction; `t1` then comes from the world axis least
/// aligned with `n`, and the quality depends slightly on the pyramid's turn about the normal.
fn tangent_basis(n: &Vector3<f64>, arm: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let tangential = arm - n * arm.dot(n);
    if tangential.norm() > 1e-6 * arm.norm() && tangential.norm() > 1e-12 {
        let t1 = tangential.normalize();
        (t1, n.cross(&t1))
    } else {
        any_tangent_basis(n)
    }
}

/// An orthonormal tangent basis `(t1, t2)` of a unit normal, with `t1 x t2 = n`, `t1` from the
/// world axis least aligned with `n`.
pub(crate) fn any_tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = n.abs();
    let axis = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = axis.cross(n).normalize();
    (t1, n.cross(&t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_contact_on_top_of_a_unit_sphere_by_hand() {
        // Contact at (0, 0, 1) with normal +z, centre at the origin, radius 1, mu = 1, 4 edges.
        // Edge forces are (-z + t) / sqrt(2) for t in the tangent directions; their torques are
        // z x f = z x t / sqrt(2), perpendicular to both.
        let frame = WrenchFrame { centre: Point3::origin(), torque_scale: 1.0 };
        let config = QualityConfig { friction: 1.0, cone_edges: 4, ..Default::default() };
        let contact = Contact::new(Point3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 2.0));
        let mut w = Vec::new();
        primitive_wrenches(&[contact], &frame, &config, &mut w);
        assert_eq!(w.len(), 4);
        let s = 0.5f64.sqrt();
        let mut sum = Wrench::zeros();
        for wrench in &w {
            let (f, tau) = (wrench.fixed_rows::<3>(0), wrench.fixed_rows::<3>(3));
            assert!((f.norm() - 1.0).abs() < 1e-15, "edges are unit forces");
            assert!((f.z + s).abs() < 1e-15, "normal component is -1/sqrt(1+mu^2)");
            assert!(tau.z.abs() < 1e-15 && (tau.norm() - s).abs() < 1e-15);
            assert!(f.dot(&tau).abs() < 1e-15);
            sum += wrench;
        }
        // Opposite edges cancel in the tangent plane: the sum is 4 pushes of -z / sqrt(2).
        assert!((sum - Wrench::new(0.0, 0.0, -4.0 * s, 0.0, 0.0, 0.0)).norm() < 1e-14);
    }

    #[test]
    fn tangent_bases_are_orthonormal_and_right_handed() {
        let arms = [Vector3::zeros(), Vector3::new(0.3, 0.2, -0.1)];
        for n in [Vector3::x(), -Vector3::y(), Vector3::new(0.3, -0.4, 0.866).normalize()] {
            for arm in &arms {
                let (t1, t2) = tangent_basis(&n, arm);
                assert!(
                    t1.dot(&n).abs() < 1e-15
                        && t2.dot(&n).abs() < 1e-15
                        && t1.dot(&t2).abs() < 1e-15
                );
                assert!((t1.cross(&t2) - n).norm() < 1e-15);
            }
        }
    }
}
