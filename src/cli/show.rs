//! `warpgrasp show DB --select ... --out FILE.glb|FILE.png`: one grasp of a database as a glTF
//! scene or a picture, or (`--sheet`) a contact sheet of source grasps and their transfers in
//! the layout of the paper's Fig. 5.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context as _, bail};
use warpgrasp::eval::{grasp_sheet, load_object};
use warpgrasp::hand::{HandShapes, load_hand_description};
use warpgrasp::output::{RowFilter, StoredRow, pick_grasp, read_rows};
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
    let filter = RowFilter::parse(&args.select)?;
    let (width, height) = parse_size(&args.size)?;
    let chosen: Vec<&StoredRow> = rows.iter().filter(|r| filter.matches(r)).collect();
    if chosen.is_empty() {
        bail!("no row matches --select {:?}", args.select);
    }
    let image = if args.sheet {
        Some(grasp_sheet(&catalogue, &hand, &shapes, &chosen, (width, height))?)
    } else {
        let row = pick_grasp(&chosen, args.candidate)?;
        let object = load_object(&catalogue, &catalogue.target(&row.key.pair.target_object)?.mesh)?;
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

fn parse_size(size: &str) -> anyhow::Result<(usize, usize)> {
    let (w, h) = size.split_once('x').context("--size is WIDTHxHEIGHT, e.g. 800x600")?;
    let (w, h): (usize, usize) = (w.parse()?, h.parse()?);
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        bail!("--size {size}: each side must be 16 to 8192 pixels");
    }
    Ok((w, h))
}
