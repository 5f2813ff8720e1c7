//! `warpgrasp warp --source MESH --target MESH --contacts CONTACTS.json`: align the objects, then
//! warp each source contact onto the target.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::align::AlignRequest;
use warpgrasp::io::Units;
use warpgrasp::warp::WarpRequest;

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
    let request = WarpRequest {
        align: AlignRequest {
            source: args.source,
            target: args.target,
            seed: args.seed,
            units: args.units,
            refine: true,
        },
        contacts: args.contacts,
    };
    let report = request.run()?;
    if output.json {
        outln!("{}", serde_json::to_string(&report)?);
    } else {
        outln!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}
