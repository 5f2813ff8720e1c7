//! Z-buffered triangle rasterisation with flat Lambert shading.

use super::camera::Camera;
use super::image::{Image, Rgb};
use crate::geometry::Mesh;

/// Draws `mesh` into `image` through `camera`, face `f` in colour `colour(f)`, shaded by the
/// angle between its normal and a light from the camera's upper left. Back faces are skipped
/// (the mesh must be outward wound).
pub fn draw_mesh(image: &mut Image, mesh: &Mesh, camera: &Camera, colour: impl Fn(usize) -> Rgb) {
    let viewer = camera.towards_viewer();
    let light = (viewer + camera_up_left(camera)).normalize();
    let projected: Vec<(f64, f64, f64)> =
        mesh.vertices().iter().map(|p| camera.project(p)).collect();
    for (f, t) in mesh.triangles().iter().enumerate() {
        let n = mesh.scaled_normal(f);
        let norm = n.norm();
        if norm == 0.0 || n.dot(&viewer) <= 0.0 {
            continue;
        }
        let lambert = 0.25 + 0.75 * (n.dot(&light) / norm).max(0.0);
        let base = colour(f);
        let shaded = base.map(|c| (f64::from(c) * lambert).round().min(255.0) as u8);
        let [a, b, c] = t.map(|i| projected[i as usize]);
        fill_triangle(image, [a, b, c], shaded);
    }
}

/// A direction towards the upper left of the view, for the light.
fn camera_up_left(camera: &Camera) -> nalgebra::Vector3<f64> {
    let (x0, y0, _) = camera.project(&nalgebra::Point3::origin());
    let unit = |v: nalgebra::Vector3<f64>| {
        let (x, y, _) = camera.project(&(nalgebra::Point3::origin() + v));
        (x - x0, y - y0)
    };
    // Combine the world axes by how far they move up-left on screen.
    let mut d = nalgebra::Vector3::zeros();
    for axis in [nalgebra::Vector3::x(), nalgebra::Vector3::y(), nalgebra::Vector3::z()] {
        let (dx, dy) = unit(axis);
        d += axis * (-dx - dy);
    }
    if d.norm() > 0.0 { d.normalize() * 0.6 } else { d }
}

/// Fills a screen triangle, interpolating depth, with a top-left style edge test.
fn fill_triangle(image: &mut Image, [a, b, c]: [(f64, f64, f64); 3], colour: Rgb) {
    let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    if area.abs() < 1e-12 {
        return;
    }
    let min_x = a.0.min(b.0).min(c.0).floor().max(0.0) as usize;
    let max_x = (a.0.max(b.0).max(c.0).ceil() as usize).min(image.width.saturating_sub(1));
    let min_y = a.1.min(b.1).min(c.1).floor().max(0.0) as usize;
    let max_y = (a.1.max(b.1).max(c.1).ceil() as usize).min(image.height.saturating_sub(1));
    for y in min_y..=max_y {
        for x in min_x..=max_x {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let w0 = ((b.0 - px) * (c.1 - py) - (b.1 - py) * (c.0 - px)) / area;
            let w1 = ((c.0 - px) * (a.1 - py) - (c.1 - py) * (a.0 - px)) / area;
            let w2 = 1.0 - w0 - w1;
            if w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0 {
                image.plot(x, y, w0 * a.2 + w1 * b.2 + w2 * c.2, colour);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::primitives;

    #[test]
    fn a_cube_covers_the_centre_and_leaves_the_corners_as_background() {
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        let mut image = Image::new(64, 64, [255, 255, 255]);
        let camera = Camera::fit(&cube.bounds(), (0, 0), (64, 64));
        draw_mesh(&mut image, &cube, &camera, |_| [200, 0, 0]);
        let centre = image.get(32, 32);
        assert!(centre[0] > 0 && centre[1] == 0 && centre[2] == 0, "{centre:?}");
        assert_eq!(image.get(0, 0), [255, 255, 255]);
        // Three faces are visible from the three-quarter view, with three different shades.
        let mut shades: Vec<u8> = (0..64 * 64)
            .map(|i| image.get(i % 64, i / 64))
            .filter(|p| p[1] == 0)
            .map(|p| p[0])
            .collect();
        shades.sort_unstable();
        shades.dedup();
        assert_eq!(shades.len(), 3, "{shades:?}");
    }
}
