//! `warpgrasp quality --object MESH --contacts CONTACTS.json`: force closure, epsilon, volume.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::io::{LoadOptions, Units, load_contacts, load_mesh};
use warpgrasp::quality::{QualityConfig, QualityEvaluator, QualityMeasures, WrenchFrame};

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
    let measures = if args.epsilon_only {
        QualityMeasures::Epsilon
    } else {
        QualityMeasures::EpsilonAndVolume
    };
    let config = QualityConfig { friction: args.mu, cone_edges: args.edges, measures };
    config.validate()?;
    let mesh = load_mesh(&args.object, &LoadOptions { units: args.units, ..Default::default() })?;
    let scale = args.units.metres_per_unit();
    let mut contacts = load_contacts(&args.contacts)?;
    for c in &mut contacts {
        c.point.coords *= scale;
    }
    let frame = WrenchFrame::of(&mesh.mass_properties());
    let quality = QualityEvaluator::new(frame, config).evaluate(&contacts);
    if output.json {
        let report = serde_json::json!({
            "object": args.object,
            "contacts_file": args.contacts,
            "friction": config.friction,
            "cone_edges": config.cone_edges,
            "quality": quality,
        });
        outln!("{report}");
    } else {
        let value = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        outln!("{} on {}", args.contacts.display(), args.object.display());
        outln!("  contacts       {}", quality.contacts);
        outln!("  friction       mu = {}, {} cone edges", config.friction, config.cone_edges);
        outln!(
            "  force closure  {} (LP margin {:.3e})",
            if quality.fc { "yes" } else { "no" },
            quality.fc_margin
        );
        outln!(
            "  status         {}",
            serde_json::to_value(quality.status)?.as_str().unwrap_or("?")
        );
        outln!("  epsilon        {}", value(quality.epsilon));
        outln!("  volume         {}", value(quality.volume));
        if let Some(message) = &quality.message {
            outln!("  message        {message}");
        }
    }
    Ok(ExitCode::SUCCESS)
}
