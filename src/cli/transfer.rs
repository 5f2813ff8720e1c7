//! `warpgrasp transfer`: one source grasp onto one target object (align, warp, replan, select,
//! validate), or the naive baseline with `--naive`, by the library's `pipeline::transfer_one`:
//! the rows `generate` writes for the same grasp, target and method.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context as _, bail};
use warpgrasp::hand::load_hand_description;
use warpgrasp::io::Units;
use warpgrasp::output::write_candidates;
use warpgrasp::pipeline::{
    GenerateManifest, Parameters, Shard, SourceObject, TargetObject, Unit, ValidateMode,
    run_metadata, transfer_one,
};
use warpgrasp::replan::{Method, Pregrasp, Selection, Stage, Status, load_source_grasp};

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

/// Runs the transfer and prints the best grasp, per-stage counts and timings.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let clock = Instant::now();
    let grasp = load_source_grasp(&args.grasp)?;
    let hand = args.hand.clone().or(grasp.hand).with_context(|| {
        format!("{}: names no hand; give --hand HAND.toml", args.grasp.display())
    })?;
    let stem = |p: &Path| p.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
    let resolve = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
    let category = args.category.clone().unwrap_or_default();
    let source = SourceObject {
        name: stem(&args.source),
        category: category.clone(),
        mesh: resolve(&args.source),
        grasps: vec![(stem(&args.grasp), args.grasp.clone())],
    };
    let target = TargetObject {
        name: stem(&args.target),
        category: category.clone(),
        mesh: resolve(&args.target),
        parts: args.target_parts.as_deref().map(resolve),
    };
    let method = if args.naive { Method::Naive } else { Method::Warped };
    let parameters = Parameters {
        variants: args.variants,
        pose_samples: args.pose_samples,
        realignments: args.realignments,
        naive: args.naive,
        selection: args.selection,
        pregrasp: args.pregrasp,
        validate: args.validate,
        units: args.units,
        ..Parameters::default()
    };
    let manifest = GenerateManifest::single(hand, source, target, args.seed, parameters);
    let unit = Unit { category, source: 0, grasp: 0, target: 0, method };
    let transfer = transfer_one(&manifest, &unit)?;
    if let [row] = &transfer.rows[..]
        && row.candidate.status == Status::Failed
    {
        bail!("{}", row.message.as_deref().unwrap_or("the transfer failed"));
    }
    if let Some(out) = &args.out {
        let hand = load_hand_description(&manifest.hand)?;
        write_candidates(out, &transfer.rows, &run_metadata(&manifest, &hand, Shard::ALL))?;
    }
    let best = transfer.rows.iter().position(|r| r.selected);
    // Found a valid grasp: 0; ran but found none: 3 (2 is a bad command line).
    let status = if best.is_some() { ExitCode::SUCCESS } else { ExitCode::from(3) };
    let total_ms = clock.elapsed().as_secs_f64() * 1e3;
    let name = |variant: u32| match method {
        Method::Naive => "naive".to_string(),
        Method::Warped => format!("variant {variant}"),
    };
    let of_run = |variant: u32| transfer.rows.iter().filter(move |r| r.ids.variant == variant);
    let overlap = transfer.rows[0].overlap;
    if output.json {
        let runs: Vec<_> = transfer
            .runs
            .iter()
            .map(|run| {
                let candidates: Vec<_> = of_run(run.variant).map(|r| &r.candidate).collect();
                let best = of_run(run.variant).position(|r| r.selected);
                serde_json::json!({
                    "name": name(run.variant),
                    "replan": {
                        "reach": run.reach,
                        "candidates": candidates,
                        "best": best,
                        "times": run.times,
                    },
                })
            })
            .collect();
        let best = best.map(|b| {
            let row = &transfer.rows[b];
            let run = transfer.runs.iter().position(|r| r.variant == row.ids.variant);
            let candidate = transfer.rows[..b].iter().filter(|r| r.ids.variant == row.ids.variant);
            serde_json::json!({ "run": run, "candidate": candidate.count(), "f_g": row.candidate.f_g })
        });
        outln!(
            "{}",
            serde_json::json!({
                "source_contacts": transfer.source_contacts,
                "overlap": overlap,
                "runs": runs,
                "best": best,
                "time_ms": total_ms,
            })
        );
        return Ok(status);
    }
    outln!(
        "{} -> {} ({}, {} source contacts, overlap {overlap:.3})",
        args.source.display(),
        args.target.display(),
        method.name(),
        transfer.source_contacts.len(),
    );
    for run in &transfer.runs {
        let count = |stage: Stage| {
            let of_stage = of_run(run.variant).filter(|r| r.candidate.stage == stage);
            let ok = of_stage.clone().filter(|r| r.candidate.status == Status::Ok).count();
            format!("{ok}/{} FC", of_stage.count())
        };
        let reach = run.reach.as_ref().map_or(String::new(), |r| {
            format!("f_c {:.2} -> {:.2} in {} evaluations; ", r.initial_cost, r.cost, r.evaluations)
        });
        let ms = |us: u64| us as f64 / 1e3;
        let t = &run.times;
        outln!(
            "  {}: {reach}feasibility {}, sampling {}, realignment {}; {:.0} ms (reach {:.1}, feasibility {:.1}, sampling {:.0}, realignment {:.0})",
            name(run.variant),
            count(Stage::Feasibility),
            count(Stage::Sampling),
            count(Stage::Realignment),
            ms(t.total_us()),
            ms(t.reach_us),
            ms(t.feasibility_us),
            ms(t.sampling_us),
            ms(t.realignment_us),
        );
    }
    match best.map(|b| &transfer.rows[b]) {
        Some(row) => {
            let c = &row.candidate;
            let t = c.pose.translation.vector;
            let (roll, pitch, yaw) = c.pose.rotation.euler_angles();
            let held = match &row.validation {
                Some(v) if v.pass => ", held in simulation",
                Some(_) => ", dropped in simulation",
                None => "",
            };
            outln!(
                "best: {} {} #{} score {:.4}, epsilon {}, {} contacts{held}",
                name(row.ids.variant),
                c.stage.name(),
                c.sample,
                c.f_g,
                c.epsilon.map_or("-".into(), |e| format!("{e:.4}")),
                c.contacts.len()
            );
            outln!(
                "  pose: translation ({:.4}, {:.4}, {:.4}) m, rpy ({roll:.3}, {pitch:.3}, {yaw:.3}) rad",
                t.x,
                t.y,
                t.z
            );
            outln!("  joints: {:.3?}", c.q);
        }
        None => outln!("no valid (collision-free, force-closure) grasp found"),
    }
    outln!("total {total_ms:.0} ms");
    Ok(status)
}
