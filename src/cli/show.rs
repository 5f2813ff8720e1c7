//! `warpgrasp show DB --select ... --out FILE.glb|FILE.png`: one grasp of a database as a glTF
//! scene or a picture, or (`--sheet`) a contact sheet of source grasps and their transfers in
//! the layout of the paper's Fig. 5.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, bail};
use warpgrasp::eval::{grasp_sheet, load_object};
use warpgrasp::hand::{HandShapes, load_hand_description};
use warpgrasp::output::{StoredRow, read_rows};
use warpgrasp::pipeline::{load_manifest, read_catalogue};
use warpgrasp::render::{Marker, grasp_scene, write_glb};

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
        Some(grasp_sheet(&catalogue, &hand, &shapes, &chosen, (width, height))?)
    } else {
        let row = pick(&chosen, args.candidate)?;
        let object = load_object(&catalogue, &catalogue.target(&row.target_object)?.mesh)?;
        let pose = row.pose();
        let hand_part =
            (!row.joints.is_empty()).then_some((&hand, &shapes, &pose, &row.joints[..]));
        let scene = grasp_scene(
            &object,
            hand_part,
            &Marker::list(&row.warped_links, &row.warped_points, &row.warped_normals),
            &Marker::list(&row.contact_links, &row.contact_points, &row.contact_normals),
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
