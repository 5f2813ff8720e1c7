//! `warpgrasp align SOURCE_MESH TARGET_MESH`: the rigid transform that best overlays the source
//! on the target (surflet-pair pose clustering).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use warpgrasp::align::{AlignSeeds, align};
use warpgrasp::geometry::{SamplingConfig, SurfletCloud, sample_surface};
use warpgrasp::io::{LoadOptions, Units, load_mesh};

use super::Output;

/// Arguments of `warpgrasp align`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The source mesh.
    source: PathBuf,
    /// The target mesh.
    target: PathBuf,
    /// Seed of the surflet sampling and of the alignment.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Length unit of both meshes: m, cm, mm or in.
    #[arg(long, default_value = "m")]
    units: Units,
    /// Skip the point-to-plane refinement (the paper's method exactly).
    #[arg(long)]
    no_refine: bool,
}

/// Aligns the meshes and prints the transform, the overlap and the counts.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let options = LoadOptions { units: args.units, ..Default::default() };
    let start = Instant::now();
    // The seeds `generate` uses for the same run seed.
    let seeds = AlignSeeds::new(args.seed);
    let cloud = |path: &PathBuf, seed: u64| -> anyhow::Result<SurfletCloud> {
        let mesh = load_mesh(path, &options)?;
        let samples = sample_surface(&mesh, &SamplingConfig { seed, ..Default::default() })?;
        Ok(SurfletCloud::new(samples.surflets))
    };
    let (source, target) = (cloud(&args.source, seeds.source)?, cloud(&args.target, seeds.target)?);
    let mut config = seeds.config();
    if args.no_refine {
        config.refine_iterations = 0;
    }
    let alignment = align(&source, &target, &config)?;
    let seconds = start.elapsed().as_secs_f64();
    let t = alignment.transform;
    let (q, v) = (t.rotation.into_inner(), t.translation.vector);
    if output.json {
        let matrix: Vec<Vec<f64>> =
            (0..4).map(|r| (0..4).map(|c| t.to_homogeneous()[(r, c)]).collect()).collect();
        outln!(
            "{}",
            serde_json::json!({
                "source": args.source, "target": args.target,
                "matrix": matrix, "rotation_wxyz": [q.w, q.i, q.j, q.k], "translation": [v.x, v.y, v.z],
                "overlap": alignment.overlap,
                "source_surflets": source.len(), "target_surflets": target.len(),
                "stats": alignment.stats,
                "modes": alignment.modes.iter().take(10).collect::<Vec<_>>(),
                "seconds": seconds,
            })
        );
        return Ok(ExitCode::SUCCESS);
    }
    outln!("{} -> {}", args.source.display(), args.target.display());
    let m = t.to_homogeneous();
    for r in 0..4 {
        let row: Vec<String> = (0..4).map(|c| format!("{:10.6}", m[(r, c)])).collect();
        outln!("  {}", row.join(" "));
    }
    outln!("  rotation       wxyz ({:.6}, {:.6}, {:.6}, {:.6})", q.w, q.i, q.j, q.k);
    outln!("  translation    ({:.6}, {:.6}, {:.6}) m", v.x, v.y, v.z);
    outln!(
        "  overlap        {:.4} (eq. 1 over {} source surflets, normalised)",
        alignment.overlap,
        config.overlap_points.min(source.len())
    );
    let s = &alignment.stats;
    outln!(
        "  pose samples   {} from {} source and {} target pairs",
        s.pose_samples,
        s.source_pairs,
        s.target_pairs
    );
    outln!("  modes          {} ({} scored)", s.modes, s.scored_modes);
    outln!(
        "  time           {:.3} s in all ({:.1} ms pose samples, {:.1} ms mean shift, {:.1} ms overlap)",
        seconds,
        s.pose_time_us as f64 / 1e3,
        s.mean_shift_time_us as f64 / 1e3,
        s.overlap_time_us as f64 / 1e3
    );
    Ok(ExitCode::SUCCESS)
}
