//! Contact sheets of a database's transfers, in the layout of the paper's Fig. 5: each source
//! grasp at the left of a dashed line, the selected grasp of each of its transfers to the right,
//! framed where the transfer failed or is not functional (`warpgrasp show --sheet`, and the
//! pictures of `warpgrasp eval`'s report).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, UnitVector3};

use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::hand::{ClosingConfig, Hand, HandShapes, ObjectCollider, load_hand_description};
use crate::io::{LoadOptions, load_mesh};
use crate::output::StoredRow;
use crate::pipeline::Catalogue;
use crate::render::{Image, Marker, frame, grasp_scene};
use crate::replan::{Method, Status, load_source_grasp};

/// Colours of the sheet's marks: a failed transfer, a non-functional one.
const FAILED: [u8; 3] = [240, 150, 30];
const NOT_FUNCTIONAL: [u8; 3] = [220, 30, 30];

/// A mesh of `catalogue`, in its units.
pub fn load_object(catalogue: &Catalogue, mesh: &Path) -> Result<Mesh> {
    load_mesh(mesh, &LoadOptions { units: catalogue.units, ..Default::default() })
}

fn target_mesh(catalogue: &Catalogue, name: &str) -> Result<Mesh> {
    load_object(catalogue, &catalogue.target(name)?.mesh)
}

/// Writes one contact sheet per category of `rows` (warped method) into `dir` as
/// `sheet-CATEGORY.png`, tiles of `tile` pixels; returns the files.
pub fn write_sheets(
    catalogue: &Catalogue,
    rows: &[StoredRow],
    dir: &Path,
    tile: (usize, usize),
) -> Result<Vec<PathBuf>> {
    let hand = load_hand_description(&catalogue.hand)?;
    let shapes = HandShapes::new(&hand)?;
    let mut categories: Vec<&str> = rows.iter().map(|r| r.key.pair.category.as_str()).collect();
    categories.sort_unstable();
    categories.dedup();
    let mut written = Vec::new();
    for category in categories {
        let chosen: Vec<&StoredRow> = rows
            .iter()
            .filter(|r| r.key.pair.category == category && r.key.method == Method::Warped)
            .collect();
        if chosen.is_empty() {
            continue;
        }
        let path = dir.join(format!("sheet-{category}.png"));
        grasp_sheet(catalogue, &hand, &shapes, &chosen, tile)?.write_png(&path)?;
        written.push(path);
    }
    Ok(written)
}

/// The contact sheet of `rows` (the paper's Fig. 5), tiles of `tile` pixels: one line per source
/// grasp, the source grasp on its object, then each target's selected grasp (no hand and an
/// orange frame where the transfer failed, a red frame where the judge found it not
/// functional).
pub fn grasp_sheet(
    catalogue: &Catalogue,
    hand: &Hand,
    shapes: &HandShapes,
    rows: &[&StoredRow],
    tile: (usize, usize),
) -> Result<Image> {
    let mut grasps: Vec<(String, String)> = rows
        .iter()
        .map(|r| (r.key.pair.source_object.clone(), r.key.pair.source_grasp.clone()))
        .collect();
    grasps.sort();
    grasps.dedup();
    let mut grid: Vec<Vec<Cell>> = Vec::new();
    for (source_object, grasp_name) in &grasps {
        let source = catalogue.source(source_object)?;
        let file = &source
            .grasps
            .iter()
            .find(|g| &g.0 == grasp_name)
            .ok_or_else(|| Error::InvalidParameter {
                name: "source grasp",
                detail: format!("source {source_object:?} has no grasp {grasp_name:?}"),
            })?
            .1;
        let mesh = load_object(catalogue, &source.mesh)?;
        let collider = ObjectCollider::new(&mesh)?;
        let grasp = load_source_grasp(file)?;
        let (q, contacts) = grasp.contacts(hand, shapes, &collider, &ClosingConfig::default())?;
        let source_markers = contacts
            .iter()
            .map(|c| Marker {
                link: c.link.clone().unwrap_or_default(),
                point: c.point,
                normal: UnitVector3::try_new(c.normal, 1e-9),
            })
            .collect();
        let mut cells =
            vec![Cell { mesh, grasp: Some((grasp.pose, q)), contacts: source_markers, mark: None }];
        let mut targets: Vec<&&StoredRow> = rows
            .iter()
            .filter(|r| {
                &r.key.pair.source_object == source_object
                    && &r.key.pair.source_grasp == grasp_name
                    && r.selected
            })
            .collect();
        targets.sort_by(|a, b| a.key.pair.target_object.cmp(&b.key.pair.target_object));
        let mut names: Vec<&str> = rows
            .iter()
            .filter(|r| {
                &r.key.pair.source_object == source_object && &r.key.pair.source_grasp == grasp_name
            })
            .map(|r| r.key.pair.target_object.as_str())
            .collect();
        names.sort_unstable();
        names.dedup();
        for name in names {
            let mesh = target_mesh(catalogue, name)?;
            match targets
                .iter()
                .find(|r| r.key.pair.target_object == name && r.status == Status::Ok)
            {
                Some(r) => {
                    let mark = (r.functional == Some(false)).then_some(NOT_FUNCTIONAL);
                    let m = Marker::list(&r.contact_links, &r.contact_points, &r.contact_normals);
                    let grasp = Some((r.pose(), r.joints.clone()));
                    cells.push(Cell { mesh, grasp, contacts: m, mark });
                }
                None => {
                    cells.push(Cell { mesh, grasp: None, contacts: Vec::new(), mark: Some(FAILED) })
                }
            }
        }
        grid.push(cells);
    }
    let (w, h) = tile;
    let columns = grid.iter().map(Vec::len).max().unwrap_or(1);
    let mut image = Image::new(columns * w, grid.len() * h, [255, 255, 255]);
    for (r, cells) in grid.iter().enumerate() {
        for (c, cell) in cells.iter().enumerate() {
            let hand_part = cell.grasp.as_ref().map(|(pose, q)| (hand, shapes, pose, &q[..]));
            let scene = grasp_scene(&cell.mesh, hand_part, &[], &cell.contacts);
            scene.draw(&mut image, (c * w, r * h), (w, h));
            if let Some(colour) = cell.mark {
                frame(&mut image, (c * w, r * h), (w, h), colour, 4);
            }
        }
        // The dashed line of Fig. 5 between the source and its transfers.
        for y in (r * h..(r + 1) * h).step_by(8) {
            for x in w.saturating_sub(1)..(w + 1).min(image.width) {
                for dy in 0..4.min(image.height - y) {
                    image.set(x, y + dy, [90, 90, 90]);
                }
            }
        }
    }
    Ok(image)
}

/// One tile of a sheet.
struct Cell {
    mesh: Mesh,
    grasp: Option<(Isometry3<f64>, Vec<f64>)>,
    contacts: Vec<Marker>,
    mark: Option<[u8; 3]>,
}
