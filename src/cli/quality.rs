//! `warpgrasp quality --object MESH --contacts CONTACTS.json`: force closure, epsilon, volume.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::contact_quality::QualityRequest;
use warpgrasp::io::Units;
use warpgrasp::quality::QualityConfig;

use super::Output;

/// Arguments of `warpgrasp quality`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The object's mesh (.obj, .stl, .ply): gives the centre of mass and torque scale.
    #[arg(long)]
    object: PathBuf,
    /// Contacts as JSON: [{"point": [x, y, z], "normal": [x, y, z]}, ...], object frame,
    /// metres (after --units), outward normals.
    #[arg(long)]
    contacts: PathBuf,
    /// Coulomb friction coefficient.
    #[arg(long, default_value_t = QualityConfig::default().friction)]
    mu: f64,
    /// Edges of each linearised friction cone.
    #[arg(long, default_value_t = QualityConfig::default().cone_edges)]
    edges: usize,
    /// Skip the volume and compute epsilon by the fast subset search.
    #[arg(long)]
    epsilon_only: bool,
    /// Length unit of the mesh and the contact points: m, cm, mm or in.
    #[arg(long, default_value = "m")]
    units: Units,
}

/// Prints the quality of the contact set.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let request = QualityRequest {
        object: args.object,
        contacts: args.contacts,
        config: QualityConfig {
            friction: args.mu,
            cone_edges: args.edges,
            measures: QualityRequest::measures(args.epsilon_only),
        },
        units: args.units,
    };
    let report = request.run()?;
    if output.json {
        outln!("{}", serde_json::to_value(&report)?);
    } else {
        outln!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}
