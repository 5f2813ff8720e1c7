//! `warpgrasp show DB --select ... --out FILE.glb|FILE.png`: one grasp of a database as a glTF
//! scene or a picture, or (`--sheet`) a contact sheet of source grasps and their transfers in
//! the layout of the paper's Fig. 5.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, bail};
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, UnitVector3, Vector3};
use warpgrasp::geometry::Mesh;
use warpgrasp::hand::{ClosingConfig, Hand, HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::{LoadOptions, load_mesh};
use warpgrasp::output::{StoredRow, read_rows};
use warpgrasp::pipeline::{Catalogue, load_manifest, read_catalogue};
use warpgrasp::render::{Image, Marker, frame, grasp_scene, write_glb};
use warpgrasp::replan::{Method, Status, load_source_grasp};

use super::Output;

/// Arguments of `warpgrasp show`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The database (an output folder or a part file).
    db: PathBuf,
    /// Which grasp: comma-separated `key=value` with keys `source_grasp` (SOURCE/GRASP or
    /// GRASP), `target`, `method` (default warped) and `category`. With `--sheet`, a filter.
    #[arg(long, default_value = "")]
    select: String,
    /// The candidate's index among its (grasp, target, method) rows, in stage and sample order
    /// (default: the selected grasp).
    #[arg(long)]
    candidate: Option<usize>,
    /// The manifest the database was generated from, for its objects (default: the objects its
    /// metadata names).
    #[arg(long)]
    manifest: Option<PathBuf>,
    /// The output: `.glb` (glTF 2.0 binary) or `.png`.
    #[arg(long)]
    out: PathBuf,
    /// Picture size in pixels, WIDTHxHEIGHT (per tile with `--sheet`).
    #[arg(long, default_value = "800x600")]
    size: String,
    /// A contact sheet: each source grasp at the left, its transfers to the right.
    #[arg(long)]
    sheet: bool,
}

/// Colours of the sheet's marks: a failed transfer, a non-functional one.
const FAILED: [u8; 3] = [240, 150, 30];
const NOT_FUNCTIONAL: [u8; 3] = [220, 30, 30];

/// Writes the picture or the scene.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let rows = read_rows(&args.db)?;
    let catalogue = match &args.manifest {
        Some(m) => load_manifest(m)?.catalogue(),
        None => read_catalogue(&args.db)?,
    };
    let hand = load_hand_description(&catalogue.hand)?;
    let shapes = HandShapes::new(&hand)?;
    let filters = parse_select(&args.select)?;
    let (width, height) = parse_size(&args.size)?;
    let chosen: Vec<&StoredRow> = rows.iter().filter(|r| matches(r, &filters)).collect();
    if chosen.is_empty() {
        bail!("no row matches --select {:?}", args.select);
    }
    let image = if args.sheet {
        Some(sheet(&catalogue, &hand, &shapes, &chosen, (width, height))?)
    } else {
        let row = pick(&chosen, args.candidate)?;
        let object = target_mesh(&catalogue, &row.target_object)?;
        let pose = pose_of(row);
        let hand_part =
            (!row.joints.is_empty()).then_some((&hand, &shapes, &pose, &row.joints[..]));
        let scene = grasp_scene(
            &object,
            hand_part,
            &markers(&row.warped_links, &row.warped_points, &row.warped_normals),
            &markers(&row.contact_links, &row.contact_points, &row.contact_normals),
        );
        if is_glb(&args.out) {
            write_glb(&scene, &args.out)?;
            None
        } else {
            Some(scene.render(width, height, [255, 255, 255]))
        }
    };
    if let Some(image) = image {
        image.write_png(&args.out)?;
    }
    if !output.quiet {
        outln!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn is_glb(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb"))
}

fn parse_select(select: &str) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = vec![("method".to_string(), "warped".to_string())];
    for item in select.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (key, value) = item
            .split_once('=')
            .with_context(|| format!("--select item {item:?} is not key=value"))?;
        if !["source_grasp", "target", "method", "category"].contains(&key) {
            bail!("--select key {key:?}: use source_grasp, target, method or category");
        }
        out.retain(|(k, _)| k != key);
        out.push((key.to_string(), value.to_string()));
    }
    Ok(out)
}

fn parse_size(size: &str) -> anyhow::Result<(usize, usize)> {
    let (w, h) = size.split_once('x').context("--size is WIDTHxHEIGHT, e.g. 800x600")?;
    let (w, h): (usize, usize) = (w.parse()?, h.parse()?);
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        bail!("--size {size}: each side must be 16 to 8192 pixels");
    }
    Ok((w, h))
}

fn matches(row: &StoredRow, filters: &[(String, String)]) -> bool {
    filters.iter().all(|(key, value)| match key.as_str() {
        "source_grasp" => match value.split_once('/') {
            Some((object, grasp)) => row.source_object == object && row.source_grasp == grasp,
            None => row.source_grasp == *value,
        },
        "target" => row.target_object == *value,
        "method" => row.method.name() == value,
        "category" => row.category == *value,
        _ => false,
    })
}

/// The one (grasp, target, method) group's selected row, or its `candidate`-th row.
fn pick<'a>(rows: &[&'a StoredRow], candidate: Option<usize>) -> anyhow::Result<&'a StoredRow> {
    let key = |r: &StoredRow| {
        format!("source_grasp={}/{},target={}", r.source_object, r.source_grasp, r.target_object)
    };
    let mut groups: Vec<String> = rows.iter().map(|r| key(r)).collect();
    groups.dedup();
    if groups.len() > 1 {
        bail!(
            "--select matches {} transfers; narrow it to one of:\n  {}",
            groups.len(),
            groups.join("\n  ")
        );
    }
    match candidate {
        Some(i) => rows.get(i).copied().with_context(|| {
            format!("--candidate {i}: the transfer has {} candidates", rows.len())
        }),
        None => rows
            .iter()
            .copied()
            .find(|r| r.selected)
            .context("the transfer has no selected (valid) grasp; pick one with --candidate"),
    }
}

fn target_mesh(catalogue: &Catalogue, name: &str) -> anyhow::Result<Mesh> {
    load(catalogue, &catalogue.target(name)?.mesh)
}

/// A mesh of the catalogue, in its units.
fn load(catalogue: &Catalogue, mesh: &Path) -> anyhow::Result<Mesh> {
    Ok(load_mesh(mesh, &LoadOptions { units: catalogue.units, ..Default::default() })?)
}

fn pose_of(row: &StoredRow) -> Isometry3<f64> {
    let [x, y, z, w, i, j, k] = row.hand_pose;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
    )
}

fn markers(links: &[String], points: &[[f64; 3]], normals: &[[f64; 3]]) -> Vec<Marker> {
    links
        .iter()
        .zip(points)
        .enumerate()
        .map(|(i, (link, p))| Marker {
            link: link.clone(),
            point: Point3::from(*p),
            normal: normals.get(i).and_then(|n| UnitVector3::try_new(Vector3::from(*n), 1e-9)),
        })
        .collect()
}

/// Writes one contact sheet per category of `rows` (warped method) into `dir` as
/// `sheet-CATEGORY.png`, tiles of `tile` pixels; returns the files.
pub(super) fn write_sheets(
    catalogue: &Catalogue,
    rows: &[StoredRow],
    dir: &Path,
    tile: (usize, usize),
) -> anyhow::Result<Vec<PathBuf>> {
    let hand = load_hand_description(&catalogue.hand)?;
    let shapes = HandShapes::new(&hand)?;
    let mut categories: Vec<&str> = rows.iter().map(|r| r.category.as_str()).collect();
    categories.sort_unstable();
    categories.dedup();
    let mut written = Vec::new();
    for category in categories {
        let chosen: Vec<&StoredRow> =
            rows.iter().filter(|r| r.category == category && r.method == Method::Warped).collect();
        if chosen.is_empty() {
            continue;
        }
        let path = dir.join(format!("sheet-{category}.png"));
        sheet(catalogue, &hand, &shapes, &chosen, tile)?.write_png(&path)?;
        written.push(path);
    }
    Ok(written)
}

/// One row per source grasp: the source grasp on its object, then each target's selected grasp
/// (no hand and an orange frame where the transfer failed, a red frame where the judge found
/// it not functional).
fn sheet(
    catalogue: &Catalogue,
    hand: &Hand,
    shapes: &HandShapes,
    rows: &[&StoredRow],
    tile: (usize, usize),
) -> anyhow::Result<Image> {
    let mut grasps: Vec<(String, String)> =
        rows.iter().map(|r| (r.source_object.clone(), r.source_grasp.clone())).collect();
    grasps.sort();
    grasps.dedup();
    let mut grid: Vec<Vec<Cell>> = Vec::new();
    for (source_object, grasp_name) in &grasps {
        let source = catalogue.source(source_object)?;
        let file = &source
            .grasps
            .iter()
            .find(|g| &g.0 == grasp_name)
            .with_context(|| format!("source {source_object:?} has no grasp {grasp_name:?}"))?
            .1;
        let mesh = load(catalogue, &source.mesh)?;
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
                &r.source_object == source_object && &r.source_grasp == grasp_name && r.selected
            })
            .collect();
        targets.sort_by(|a, b| a.target_object.cmp(&b.target_object));
        let mut names: Vec<&str> = rows
            .iter()
            .filter(|r| &r.source_object == source_object && &r.source_grasp == grasp_name)
            .map(|r| r.target_object.as_str())
            .collect();
        names.sort_unstable();
        names.dedup();
        for name in names {
            let mesh = target_mesh(catalogue, name)?;
            match targets.iter().find(|r| r.target_object == name && r.status == Status::Ok) {
                Some(r) => {
                    let mark = (r.functional == Some(false)).then_some(NOT_FUNCTIONAL);
                    let m = markers(&r.contact_links, &r.contact_points, &r.contact_normals);
                    let grasp = Some((pose_of(r), r.joints.clone()));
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
