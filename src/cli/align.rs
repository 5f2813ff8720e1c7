//! `warpgrasp align SOURCE_MESH TARGET_MESH`: the rigid transform that best overlays the source
//! on the target (surflet-pair pose clustering).

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::align::AlignRequest;
use warpgrasp::io::Units;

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
    let request = AlignRequest {
        source: args.source,
        target: args.target,
        seed: args.seed,
        units: args.units,
        refine: !args.no_refine,
    };
    let report = request.run()?;
    if output.json {
        outln!("{}", serde_json::to_string(&report)?);
    } else {
        outln!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}
