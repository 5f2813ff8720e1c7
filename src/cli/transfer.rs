//! `warpgrasp transfer`: one source grasp onto one target object (align, warp, replan, select,
//! validate), or the naive baseline with `--naive`, by the library's
//! `pipeline::TransferRequest`: the rows `generate` writes for the same grasp, target and method.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::io::Units;
use warpgrasp::pipeline::{Parameters, TransferRequest, ValidateMode};
use warpgrasp::replan::{Method, Pregrasp, Selection};

use super::Output;

/// Arguments of `warpgrasp transfer`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand description (.toml); defaults to the one the grasp file names.
    #[arg(long)]
    hand: Option<PathBuf>,
    /// The source object's mesh.
    #[arg(long)]
    source: PathBuf,
    /// The source grasp (GRASP.toml: hand pose in the source frame, joints, weights).
    #[arg(long)]
    grasp: PathBuf,
    /// The target object's mesh.
    #[arg(long)]
    target: PathBuf,
    /// Part labels of the target mesh (JSON sidecar: a part per vertex; see the README): the
    /// rows' keys_ok then says whether the key contacts lie on their parts.
    #[arg(long)]
    target_parts: Option<PathBuf>,
    /// Run the paper's naive baseline (only the hand pose is transferred) instead.
    #[arg(long)]
    naive: bool,
    /// Replan at most this many contact variants (best total D first).
    #[arg(long, default_value_t = 8)]
    variants: usize,
    /// Pose samples per variant (h_p).
    #[arg(long, default_value_t = 100)]
    pose_samples: usize,
    /// The share of the pose samples closed, those nearest the warped contacts by f_c (the
    /// rest are skipped rows); 1 closes every one.
    #[arg(long, default_value_t = Parameters::default().sample_share, value_parser = share)]
    sample_share: f64,
    /// Realignments per variant (h_r).
    #[arg(long, default_value_t = 9)]
    realignments: usize,
    /// Seed of sampling, alignment and replanning.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// How candidates are scored for the selection: reference (f_g, eq. 9) or contacts (the
    /// warped contacts' distances to the links' contacts, capped at 20 mm).
    #[arg(long, default_value = "contacts")]
    selection: Selection,
    /// How the fingers get from the open hand to closing: preshaped (towards the optimised
    /// joints until they touch), open or optimised.
    #[arg(long, default_value = "preshaped")]
    pregrasp: Pregrasp,
    /// Length unit of the meshes.
    #[arg(long, default_value = "m")]
    units: Units,
    /// The objects' category: with one of the dataset's categories, the judge labels the rows
    /// where both meshes are dataset instances (empty by default).
    #[arg(long)]
    category: Option<String>,
    /// Which candidates the physics simulation validates: selected, fc or none.
    #[arg(long, default_value = "selected")]
    validate: ValidateMode,
    /// Write every candidate to this Parquet file (the database schema; see the README), with
    /// the metadata `show` needs to draw it.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// A share in (0, 1], as `--sample-share` takes it.
fn share(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(share) if share > 0.0 && share <= 1.0 => Ok(share),
        _ => Err(format!("{text:?} is not a share in (0, 1]")),
    }
}

/// Runs the transfer and prints its report: exit status 0 with a valid grasp, 3 without one
/// (2 is a bad command line).
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let request = TransferRequest {
        hand: args.hand,
        source: args.source,
        grasp: args.grasp,
        target: args.target,
        target_parts: args.target_parts,
        category: args.category.unwrap_or_default(),
        method: if args.naive { Method::Naive } else { Method::Warped },
        seed: args.seed,
        parameters: Parameters {
            variants: args.variants,
            pose_samples: args.pose_samples,
            sample_share: args.sample_share,
            realignments: args.realignments,
            selection: args.selection,
            pregrasp: args.pregrasp,
            validate: args.validate,
            units: args.units,
            ..Parameters::default()
        },
    };
    let report = request.run(args.out.as_deref())?;
    if output.json {
        outln!("{}", serde_json::to_string(&report)?);
    } else {
        outln!("{report}");
    }
    Ok(if report.best().is_some() { ExitCode::SUCCESS } else { ExitCode::from(3) })
}
