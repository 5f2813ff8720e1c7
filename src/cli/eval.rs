//! `warpgrasp eval MANIFEST --out DIR`: generates the manifest's database (or reads one given with
//! `--db`), judges every transfer against the ground truth and writes `report.md` and the CSV
//! tables of the paper's Tables I-III.

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::eval::EvalRequest;
use warpgrasp::judge::JudgeConfig;
use warpgrasp::pipeline::{UnitReport, load_manifest};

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

/// Runs the evaluation and prints the headline figures.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let mut manifest = load_manifest(&args.manifest)?;
    args.overrides.apply(&mut manifest);
    let request = EvalRequest {
        manifest,
        manifest_path: args.manifest,
        out: args.out,
        db: args.db,
        threads: args.threads,
        resume: args.resume,
        sheets: !args.no_sheets,
        judge: JudgeConfig { radius: args.radius, min_share: args.min_share },
    };
    let progress = |report: &UnitReport| {
        if !output.quiet && !output.json {
            eprintln!("unit {}/{} {}", report.done, report.total, report.key);
        }
    };
    let report = request.run(&progress)?;
    if output.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else if !output.quiet {
        outln!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}
