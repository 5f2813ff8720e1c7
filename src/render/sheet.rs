//! Contact sheets: many meshes in a grid of tiles, one row per group.

use super::camera::Camera;
use super::image::{Image, Rgb};
use super::raster::draw_mesh;
use crate::geometry::Mesh;

/// Background of sheets.
const BACKGROUND: Rgb = [250, 250, 250];

/// Renders `rows` of meshes as a grid of `tile x tile` pixel tiles (each mesh fit to its own
/// tile), face `f` of mesh `m` coloured `colour(m, f)`.
pub fn contact_sheet(
    rows: &[Vec<&Mesh>],
    tile: usize,
    colour: impl Fn(&Mesh, usize) -> Rgb,
) -> Image {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0).max(1);
    let mut image = Image::new(columns * tile, rows.len().max(1) * tile, BACKGROUND);
    for (r, row) in rows.iter().enumerate() {
        for (c, mesh) in row.iter().enumerate() {
            let camera = Camera::fit(&mesh.bounds(), (c * tile, r * tile), (tile, tile));
            draw_mesh(&mut image, mesh, &camera, |f| colour(mesh, f));
        }
    }
    image
}
