//! `warpgrasp transfer`: one source grasp onto one target object (align, warp, replan), or the
//! naive baseline with `--naive`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context as _;
use warpgrasp::align::{AlignConfig, align};
use warpgrasp::geometry::{SamplingConfig, SurfletCloud, sample_surface};
use warpgrasp::hand::{HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::{LoadOptions, Units, load_mesh};
use warpgrasp::output::{CandidateRow, RowIds, write_candidates};
use warpgrasp::quality::WrenchFrame;
use warpgrasp::replan::{
    Pregrasp, Replan, ReplanConfig, Scene, Selection, Stage, Status, load_source_grasp, replan,
    replan_naive, variant_targets,
};
use warpgrasp::warp::{WarpConfig, warp_contacts};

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
    /// Run the paper's naive baseline (only the hand pose is transferred) instead.
    #[arg(long)]
    naive: bool,
    /// Replan at most this many contact variants (best total D first).
    #[arg(long, default_value_t = 8)]
    variants: usize,
    /// Pose samples per variant (h_p).
    #[arg(long, default_value_t = 100)]
    pose_samples: usize,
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
    /// Write every candidate to this Parquet file (the database schema; see the README).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Runs the transfer and prints the best grasp, per-stage counts and timings.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let clock = Instant::now();
    let grasp = load_source_grasp(&args.grasp)?;
    let hand_path = args.hand.clone().or(grasp.hand.clone()).with_context(|| {
        format!("{}: names no hand; give --hand HAND.toml", args.grasp.display())
    })?;
    let hand = load_hand_description(&hand_path)?;
    let shapes = HandShapes::new(&hand)?;
    let options = LoadOptions { units: args.units, ..Default::default() };
    let (source_mesh, target_mesh) =
        (load_mesh(&args.source, &options)?, load_mesh(&args.target, &options)?);
    let (source_object, target_object) =
        (ObjectCollider::new(&source_mesh)?, ObjectCollider::new(&target_mesh)?);
    let config = ReplanConfig {
        seed: args.seed,
        pose_samples: args.pose_samples,
        selection: args.selection,
        pregrasp: args.pregrasp,
        ..Default::default()
    };
    let (source_q, contacts) = grasp.contacts(&hand, &shapes, &source_object, &config.closing)?;
    let cloud = |mesh, seed| -> anyhow::Result<SurfletCloud> {
        Ok(SurfletCloud::new(
            sample_surface(mesh, &SamplingConfig { seed, ..Default::default() })?.surflets,
        ))
    };
    let (source, target) = (cloud(&source_mesh, args.seed)?, cloud(&target_mesh, args.seed + 1)?);
    let alignment =
        align(&source, &target, &AlignConfig { seed: args.seed, ..Default::default() })?;
    let start = alignment.transform * grasp.pose;
    let scene = Scene {
        hand: &hand,
        shapes: &shapes,
        object: &target_object,
        frame: WrenchFrame::of(&target_mesh.mass_properties()),
    };
    let prepared_ms = clock.elapsed().as_secs_f64() * 1e3;
    let mut runs: Vec<(String, Replan)> = Vec::new();
    let mut variant_distances = Vec::new();
    if args.naive {
        runs.push(("naive".into(), replan_naive(&scene, &start, &source_q, &config)));
    } else {
        let warp = warp_contacts(
            &source,
            &target,
            &alignment.transform,
            &contacts,
            &WarpConfig::default(),
        )?;
        for (k, variant) in warp.variants.iter().take(args.variants).enumerate() {
            let targets = variant_targets(&hand, &warp, variant);
            variant_distances.push(variant.total_distance);
            runs.push((format!("variant {k}"), replan(&scene, &targets, &start, &config)));
        }
    }
    let best = runs
        .iter()
        .enumerate()
        .filter_map(|(r, (_, run))| run.best.map(|b| (r, b, run.candidates[b].f_g)))
        .min_by(|a, b| a.2.total_cmp(&b.2));
    if let Some(out) = &args.out {
        let stem =
            |p: &PathBuf| p.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
        let method = if args.naive { "naive" } else { "warped" };
        let mut rows = Vec::new();
        for (r, (_, run)) in runs.iter().enumerate() {
            for (b, c) in run.candidates.iter().enumerate() {
                rows.push(CandidateRow {
                    ids: RowIds {
                        category: String::new(),
                        source_object: stem(&args.source),
                        source_grasp: stem(&args.grasp),
                        target_object: stem(&args.target),
                        method,
                        variant: r as u32,
                    },
                    candidate: c.clone(),
                    contact_links: c
                        .contacts
                        .iter()
                        .map(|k| hand.model.links[k.link].clone())
                        .collect(),
                    message: None,
                    selected: best.is_some_and(|(br, bb, _)| (br, bb) == (r, b)),
                    overlap: alignment.overlap,
                    warp_distance: variant_distances.get(r).copied(),
                    source_epsilon: None,
                    truth: Default::default(),
                    validation: None,
                    warped: Vec::new(),
                });
            }
        }
        let metadata = vec![
            ("warpgrasp_version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            ("seed".to_string(), args.seed.to_string()),
            ("hand".to_string(), hand_path.display().to_string()),
        ];
        write_candidates(out, &rows, &metadata)?;
    }
    let total_ms = clock.elapsed().as_secs_f64() * 1e3;
    if output.json {
        let runs_json: Vec<_> = runs
            .iter()
            .map(|(name, run)| serde_json::json!({ "name": name, "replan": run }))
            .collect();
        outln!(
            "{}",
            serde_json::json!({
                "source_contacts": contacts,
                "overlap": alignment.overlap,
                "runs": runs_json,
                "best": best.map(|(r, b, f_g)| serde_json::json!({ "run": r, "candidate": b, "f_g": f_g })),
                "time_ms": total_ms,
            })
        );
        return Ok(if best.is_some() { ExitCode::SUCCESS } else { ExitCode::from(2) });
    }
    outln!(
        "{} -> {} ({}, {} source contacts, overlap {:.3}; prepared in {prepared_ms:.0} ms)",
        args.source.display(),
        args.target.display(),
        if args.naive { "naive" } else { "warped" },
        contacts.len(),
        alignment.overlap
    );
    for (name, run) in &runs {
        let count = |stage: Stage| {
            let of_stage = run.candidates.iter().filter(|c| c.stage == stage);
            let ok = of_stage.clone().filter(|c| c.status == Status::Ok).count();
            format!("{ok}/{} FC", of_stage.count())
        };
        let reach = run.reach.as_ref().map_or(String::new(), |r| {
            format!("f_c {:.2} -> {:.2} in {} evaluations; ", r.initial_cost, r.cost, r.evaluations)
        });
        let [a, b, c, d] = run.stage_us.map(|us| us as f64 / 1e3);
        outln!(
            "  {name}: {reach}feasibility {}, sampling {}, realignment {}; {:.0} ms (reach {a:.1}, feasibility {b:.1}, sampling {c:.0}, realignment {d:.0})",
            count(Stage::Feasibility),
            count(Stage::Sampling),
            count(Stage::Realignment),
            a + b + c + d
        );
    }
    match best {
        Some((r, b, f_g)) => {
            let c = &runs[r].1.candidates[b];
            let t = c.pose.translation.vector;
            let (roll, pitch, yaw) = c.pose.rotation.euler_angles();
            outln!(
                "best: {} {} #{} f_g {f_g:.4}, epsilon {}, {} contacts",
                runs[r].0,
                c.stage.name(),
                c.sample,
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
        None => outln!("no force-closure grasp found"),
    }
    outln!("total {total_ms:.0} ms");
    Ok(if best.is_some() { ExitCode::SUCCESS } else { ExitCode::from(2) })
}
