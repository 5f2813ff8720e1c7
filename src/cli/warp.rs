//! `warpgrasp warp --source MESH --target MESH --contacts CONTACTS.json`: align the objects, then
//! warp each source contact onto the target.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::align::{AlignSeeds, align};
use warpgrasp::geometry::{SamplingConfig, SurfletCloud, sample_surface};
use warpgrasp::io::{LoadOptions, Units, load_mesh};
use warpgrasp::warp::{WarpConfig, load_source_contacts, warp_contacts};

use super::Output;

/// Arguments of `warpgrasp warp`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The source mesh (the contacts are on it).
    #[arg(long)]
    source: PathBuf,
    /// The target mesh.
    #[arg(long)]
    target: PathBuf,
    /// Source contacts as JSON: [{"point": [x, y, z], "normal": [x, y, z], "link": "...",
    /// "weight": 1.0}, ...] in the source object frame (link and weight optional).
    #[arg(long)]
    contacts: PathBuf,
    /// Seed of the surflet sampling and the alignment.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Length unit of the meshes and the contact points: m, cm, mm or in.
    #[arg(long, default_value = "m")]
    units: Units,
}

/// Prints every contact's alternatives and the best variants.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let options = LoadOptions { units: args.units, ..Default::default() };
    // The seeds `generate` uses for the same run seed.
    let seeds = AlignSeeds::new(args.seed);
    let cloud = |path: &PathBuf, seed: u64| -> anyhow::Result<SurfletCloud> {
        let mesh = load_mesh(path, &options)?;
        Ok(SurfletCloud::new(
            sample_surface(&mesh, &SamplingConfig { seed, ..Default::default() })?.surflets,
        ))
    };
    let (source, target) = (cloud(&args.source, seeds.source)?, cloud(&args.target, seeds.target)?);
    let mut contacts = load_source_contacts(&args.contacts)?;
    for c in &mut contacts {
        c.point.coords *= args.units.metres_per_unit();
    }
    let alignment = align(&source, &target, &seeds.config())?;
    let result =
        warp_contacts(&source, &target, &alignment.transform, &contacts, &WarpConfig::default())?;
    if output.json {
        outln!("{}", serde_json::json!({ "overlap": alignment.overlap, "warp": result }));
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{} -> {} (overlap {:.3})",
        args.source.display(),
        args.target.display(),
        alignment.overlap
    );
    for c in &result.contacts {
        let link = c.link.as_deref().unwrap_or("-");
        outln!("  contact {} ({link}, weight {}):", c.source_index, c.weight);
        for (k, a) in c.alternatives.iter().enumerate() {
            outln!(
                "    {k}: ({:.4}, {:.4}, {:.4}) m  D {:.3} = position {:.1} mm, angle {:.1} deg, shape {:.2} mm; alphas {:?}",
                a.point.x,
                a.point.y,
                a.point.z,
                a.distance,
                a.position_distance * 1e3,
                a.angle.to_degrees(),
                a.shape_distance * 1e3,
                a.alphas.iter().map(|x| (x * 1000.0).round() / 1000.0).collect::<Vec<_>>()
            );
        }
    }
    outln!(
        "  variants: {} (best total D {:.3})",
        result.variants.len(),
        result.variants.first().map_or(0.0, |v| v.total_distance)
    );
    outln!(
        "  {} candidates, {} assignments begun ({:.0} % skipped), {} solved to the end, {:.1} ms",
        result.stats.candidates,
        result.stats.assignments,
        100.0 * result.stats.skipped_fraction,
        result.stats.completed,
        result.stats.time_us as f64 / 1e3
    );
    Ok(ExitCode::SUCCESS)
}
