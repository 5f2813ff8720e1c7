//! `warpgrasp eval MANIFEST --out DIR`: generates the manifest's database (or reads one given with
//! `--db`), judges every transfer against the ground truth and writes `report.md` and the CSV
//! tables of the paper's Tables I-III.

use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;
use warpgrasp::eval::{Sheets, evaluate, generated, success, write_report};
use warpgrasp::judge::JudgeConfig;
use warpgrasp::output::{part_files, read_metadata, read_rows};
use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};

use super::Output;

/// Arguments of `warpgrasp eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The manifest (TOML), e.g. datasets/eval.toml.
    manifest: PathBuf,
    /// The report folder: report.md and the CSV tables (and db/ when generating).
    #[arg(long)]
    out: PathBuf,
    /// Evaluate this existing database (a folder or part file) instead of generating one.
    #[arg(long)]
    db: Option<PathBuf>,
    /// Worker threads when generating (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    overrides: super::generate::Overrides,
    /// Reuse the finished units of an interrupted evaluation run.
    #[arg(long)]
    resume: bool,
    /// Skip the contact sheets (Fig. 5) in the report.
    #[arg(long)]
    no_sheets: bool,
    /// The judge's match radius (m).
    #[arg(long, default_value_t = JudgeConfig::default().radius)]
    radius: f64,
    /// The share of the source contact weight that must match.
    #[arg(long, default_value_t = JudgeConfig::default().min_share)]
    min_share: f64,
}

#[derive(Serialize)]
struct Report {
    report: PathBuf,
    transfers: usize,
    warped_functional: usize,
    naive_functional: usize,
    /// Transfers in which some valid candidate is functional, with warps and naive.
    warped_generated: usize,
    naive_generated: usize,
    files: Vec<PathBuf>,
}

/// Runs the evaluation and prints the headline figures.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let mut manifest = load_manifest(&args.manifest)?;
    args.overrides.apply(&mut manifest);
    let db = match &args.db {
        Some(db) => db.clone(),
        None => {
            let out = args.out.join("db");
            let options = GenerateOptions {
                out: out.clone(),
                shard: Shard::ALL,
                resume: args.resume,
                threads: args.threads,
            };
            let progress = |report: &warpgrasp::pipeline::UnitReport| {
                if !output.quiet && !output.json {
                    eprintln!("unit {}/{} {}", report.done, report.total, report.key);
                }
            };
            generate(&manifest, &options, &progress)?;
            out
        }
    };
    let judge = JudgeConfig { radius: args.radius, min_share: args.min_share };
    let rows = read_rows(&db)?;
    let evaluation = evaluate(&rows, &judge);
    let metadata = match part_files(&db)?.first() {
        Some(part) => read_metadata(part)?,
        None => Vec::new(),
    };
    let catalogue = manifest.catalogue();
    let sheets = Sheets { catalogue: &catalogue, rows: &rows, tile: (240, 240) };
    let files = write_report(
        &evaluation,
        &args.manifest,
        &metadata,
        &args.out,
        (!args.no_sheets).then_some(sheets),
    )?;
    let (warped, naive, transfers) = success(&evaluation, &[]);
    let (warped_generated, naive_generated) = generated(&evaluation, &[]);
    let report = Report {
        report: args.out.join("report.md"),
        transfers,
        warped_functional: warped,
        naive_functional: naive,
        warped_generated,
        naive_generated,
        files,
    };
    if output.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else if !output.quiet {
        outln!("wrote {}", report.report.display());
        if evaluation.judged() {
            outln!(
                "stable and functional: {warped}/{transfers} with warps, {naive}/{transfers} naive"
            );
        } else {
            outln!("no target has ground truth: no transfer is judged functional (see the report)");
        }
    }
    Ok(ExitCode::SUCCESS)
}
