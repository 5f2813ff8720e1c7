//! `warpgrasp inspect MESH...`: load meshes and summarise them.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::geometry::PAPER_DENSITY;
use warpgrasp::inspect::MeshReport;
use warpgrasp::io::{LoadOptions, Units};

use super::{Output, report};

/// Arguments of `warpgrasp inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh files (.obj, .stl, .ply). Each is reported on its own; a bad file does not stop the
    /// others.
    #[arg(required = true)]
    meshes: Vec<PathBuf>,
    /// Length unit of the files' coordinates: m, cm, mm or in.
    #[arg(long, default_value = "m")]
    units: Units,
    /// Surflet density for the surflet count, per square metre (default: the paper's, 100
    /// surflets in a 13 mm patch).
    #[arg(long, default_value_t = PAPER_DENSITY)]
    density: f64,
}

/// Prints one report per mesh (JSON: one object per line). Fails if any mesh failed.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let options = LoadOptions { units: args.units, ..LoadOptions::default() };
    let mut failed = 0;
    for (i, path) in args.meshes.iter().enumerate() {
        match MeshReport::new(path, &options, args.density) {
            Ok(summary) if output.json => outln!("{}", serde_json::to_string(&summary)?),
            Ok(summary) => {
                if i > 0 {
                    outln!();
                }
                outln!("{summary}");
            }
            Err(error) => {
                failed += 1;
                if output.json {
                    let line = serde_json::json!({ "path": path, "error": error.to_string() });
                    outln!("{line}");
                }
                report(&error.into());
            }
        }
    }
    if failed > 0 {
        anyhow::bail!("{failed} of {} meshes could not be inspected", args.meshes.len());
    }
    Ok(ExitCode::SUCCESS)
}
