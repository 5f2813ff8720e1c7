//! `warpgrasp dataset`: list the procedural categories and generate instances with ground truth.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use warpgrasp::datasets::{CATEGORIES, DatasetManifest, DatasetSet, category, load_dataset_folder};
use warpgrasp::geometry::Mesh;
use warpgrasp::render::{contact_sheet, palette};

use super::Output;

/// Arguments of `warpgrasp dataset`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// List the categories with their parts and parameter ranges.
    List,
    /// Write instances (binary PLY with part and canonical-position vertex properties, plus a
    /// JSON sidecar each) for one category, or for every set of a manifest.
    Generate(GenerateArgs),
    /// Render a contact sheet PNG of a dataset folder: one row per category, instances in their
    /// canonical pose, coloured by part.
    Sheet(SheetArgs),
}

#[derive(Debug, clap::Args)]
struct SheetArgs {
    /// A folder of instances (PLY with JSON sidecars), e.g. datasets/default.
    dir: PathBuf,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    /// Tile size in pixels.
    #[arg(long, default_value_t = 200)]
    tile: usize,
}

#[derive(Debug, clap::Args)]
struct GenerateArgs {
    /// The category (see `warpgrasp dataset list`).
    #[arg(long, required_unless_present = "manifest", conflicts_with = "manifest")]
    category: Option<String>,
    /// How many instances.
    #[arg(long, default_value_t = 1)]
    count: u32,
    /// The set's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Put before every file name (`--prefix dev_` writes `dev_bottle_00.ply`).
    #[arg(long, default_value = "", conflicts_with = "manifest")]
    prefix: String,
    /// A dataset manifest (TOML, `[[set]]` tables with category, count, seed and an optional
    /// prefix), for example
    /// datasets/default.toml.
    #[arg(long)]
    manifest: Option<PathBuf>,
    /// The output folder (created if missing).
    #[arg(long)]
    out: PathBuf,
}

/// Runs the dataset verb.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    match args.command {
        Command::List => list(output),
        Command::Generate(args) => generate(args, output),
        Command::Sheet(args) => sheet(args, output),
    }
}

fn list(output: Output) -> anyhow::Result<ExitCode> {
    if output.json {
        let categories: Vec<_> = CATEGORIES
            .iter()
            .map(|c| {
                serde_json::json!({
                    "name": c.name, "parts": c.parts, "parameters": c.parameters,
                    "size_m": [c.size.0, c.size.1],
                })
            })
            .collect();
        outln!("{}", serde_json::to_string(&categories)?);
        return Ok(ExitCode::SUCCESS);
    }
    for c in &CATEGORIES {
        outln!(
            "{} (largest extent {}-{} m): parts {}",
            c.name,
            c.size.0,
            c.size.1,
            c.parts.join(", ")
        );
        for p in c.parameters {
            outln!("  {:20} {:>7} .. {:<7} {}", p.name, p.min, p.max, p.doc);
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn generate(args: GenerateArgs, output: Output) -> anyhow::Result<ExitCode> {
    let manifest = match (&args.manifest, &args.category) {
        (Some(path), _) => DatasetManifest::load(path)?,
        (None, Some(name)) => {
            category(name)?;
            DatasetManifest {
                set: vec![DatasetSet {
                    category: name.clone(),
                    count: args.count,
                    seed: args.seed,
                    prefix: args.prefix,
                }],
            }
        }
        (None, None) => bail!("give --category or --manifest"),
    };
    let written = manifest.write(&args.out)?;
    if output.json {
        outln!("{}", serde_json::json!({ "out": args.out, "files": written }));
    } else {
        outln!("wrote {} instances to {}", written.len(), args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn sheet(args: SheetArgs, output: Output) -> anyhow::Result<ExitCode> {
    let (rows, instances) = load_dataset_folder(&args.dir)?;
    let grid: Vec<Vec<&Mesh>> = rows.iter().map(|row| row.meshes.iter().collect()).collect();
    let image = contact_sheet(&grid, args.tile, |mesh, f| {
        let part = mesh.attribute("part").map_or(0.0, |p| p[mesh.triangles()[f][0] as usize]);
        palette(part as usize)
    });
    image.write_png(&args.out)?;
    if output.json {
        outln!(
            "{}",
            serde_json::json!({ "out": args.out, "instances": instances, "rows": rows.len() })
        );
    } else {
        outln!("wrote {} ({instances} instances in {} rows)", args.out.display(), rows.len());
    }
    Ok(ExitCode::SUCCESS)
}
