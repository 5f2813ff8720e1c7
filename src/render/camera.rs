//! The fixed three-quarter orthographic camera.

use nalgebra::{Point3, Rotation3, Unit, Vector3};

use crate::geometry::Aabb;

/// An orthographic camera looking at a box from the front-right-above, fit so that the box's
/// bounding sphere fills the viewport.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    rotation: Rotation3<f64>,
    centre: Point3<f64>,
    /// Pixels per metre.
    scale: f64,
    /// Viewport centre (pixels).
    pixel_centre: (f64, f64),
}

impl Camera {
    /// A camera looking at `bounds` along the fixed three-quarter direction, filling a viewport of
    /// `width x height` pixels whose top-left corner is at `(x0, y0)`.
    pub fn fit(bounds: &Aabb, (x0, y0): (usize, usize), (width, height): (usize, usize)) -> Self {
        // Looking from (+x, -y, +z) towards the centre, z up on screen.
        let back = Unit::new_normalize(Vector3::new(1.0, -1.3, 0.8));
        let right = Unit::new_normalize(Vector3::z().cross(&back));
        let up = back.cross(&right);
        let rotation =
            Rotation3::from_basis_unchecked(&[right.into_inner(), up, back.into_inner()])
                .transpose();
        let radius = 0.5 * bounds.diagonal().max(1e-9);
        let scale = 0.5 * width.min(height) as f64 / radius * 0.95;
        let pixel_centre = (x0 as f64 + 0.5 * width as f64, y0 as f64 + 0.5 * height as f64);
        Self { rotation, centre: bounds.centre(), scale, pixel_centre }
    }

    /// Screen position (pixels, y down) and depth (m, larger is nearer) of a point.
    pub fn project(&self, p: &Point3<f64>) -> (f64, f64, f64) {
        let v = self.rotation * (p - self.centre);
        (self.pixel_centre.0 + v.x * self.scale, self.pixel_centre.1 - v.y * self.scale, v.z)
    }

    /// The unit direction from the scene towards the camera.
    pub fn towards_viewer(&self) -> Vector3<f64> {
        self.rotation.inverse() * Vector3::z()
    }
}
