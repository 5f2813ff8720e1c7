//! Category templates, meshed once per process and shared.

use std::sync::OnceLock;

use nalgebra::Point3;

use super::categories::CATEGORIES;
use super::category::Category;
use super::sdf::smooth_union;
use super::surface_nets::surface_nets;
use crate::geometry::Mesh;

/// Grid offsets (fractions of a cell) tried in turn for a watertight template.
const GRID_OFFSETS: [f64; 5] = [0.3718, 0.1234, 0.618, 0.2071, 0.4142];

/// A category's template mesh (canonical parameters and pose) with each vertex's part.
#[derive(Debug)]
pub struct Template {
    /// The closed template mesh (m).
    pub mesh: Mesh,
    /// Each vertex's part, an index into [`Category::parts`]: the part whose distance is
    /// smallest there.
    pub parts: Vec<u8>,
}

/// The template of `category`, built on first use.
pub fn template(category: &Category) -> &'static Template {
    static TEMPLATES: [OnceLock<Template>; CATEGORIES.len()] =
        [const { OnceLock::new() }; CATEGORIES.len()];
    let index = CATEGORIES.iter().position(|c| c.name == category.name).expect("a known category");
    TEMPLATES[index].get_or_init(|| build(category))
}

fn build(category: &Category) -> Template {
    let n = category.parts.len();
    let distance = |p: &Point3<f64>| {
        let mut d = vec![0.0; n];
        (category.template)(p, &mut d);
        d.iter().copied().reduce(|a, b| smooth_union(a, b, category.blend)).expect("a part")
    };
    // Naive surface nets can leave a non-manifold edge where a cell holds two sheets of the
    // surface; moving the grid by a fraction of a cell resolves it. The first offset that gives
    // a watertight mesh wins, so the template is the same on every run.
    let mut mesh = surface_nets(distance, &category.bounds, category.cell, GRID_OFFSETS[0]);
    for &offset in &GRID_OFFSETS[1..] {
        if mesh.topology().is_watertight() {
            break;
        }
        mesh = surface_nets(distance, &category.bounds, category.cell, offset);
    }
    let mut d = vec![0.0; n];
    let parts = mesh
        .vertices()
        .iter()
        .map(|p| {
            (category.template)(p, &mut d);
            (0..n).min_by(|&a, &b| d[a].total_cmp(&d[b])).expect("a part") as u8
        })
        .collect();
    Template { mesh, parts }
}
