//! `warpgrasp diff OLD NEW`: what changed from one database to another, as a table per
//! category and method or as JSON; `--fail-on` thresholds set the exit status, so that a
//! nightly job stops at a regression; `--exact` checks that every column but the run time is
//! equal.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use serde::Serialize;
use warpgrasp::diff::{Check, DiffReport, Threshold, compare_exact, diff_databases};

use super::Output;

/// Arguments of `warpgrasp diff`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The OLD database (an output folder or a part file).
    old: PathBuf,
    /// The NEW database.
    new: PathBuf,
    /// Exit with status 5 when a threshold is exceeded, NAME=VALUE, repeatable:
    /// functional-drop=N, fc-drop=N, sim-pass-drop=N, keys-ok-drop=N (more than N fewer of the
    /// transfers both hold have a selected grasp with the label), slowdown=R (time per
    /// candidate more than R times OLD's, on the transfers both hold), missing=N (more than N of OLD's transfers not in
    /// NEW), changed=N (more than N selected grasps changed).
    #[arg(long = "fail-on", value_name = "NAME=VALUE", conflicts_with = "exact")]
    fail_on: Vec<Threshold>,
    /// Compare every column of every row but time_us, exactly (floats bit for bit); exit with
    /// status 5 when anything differs, listing the first differences.
    #[arg(long)]
    exact: bool,
    /// How many differences `--exact` lists.
    #[arg(long, default_value_t = 20, requires = "exact")]
    limit: usize,
}

/// The JSON of a diff: the report and the thresholds checked on it.
#[derive(Serialize)]
struct Checked<'a> {
    #[serde(flatten)]
    report: &'a DiffReport,
    fail_on: &'a [Check],
    failed: bool,
}

/// Compares the databases and prints what changed.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let differ = ExitCode::from(super::status::DIFFERENT);
    if args.exact {
        let report = compare_exact(&args.old, &args.new, args.limit)?;
        if output.json {
            #[derive(Serialize)]
            struct Exact<'a> {
                #[serde(flatten)]
                report: &'a warpgrasp::diff::ExactReport,
                equal: bool,
            }
            outln!("{}", serde_json::to_string(&Exact { report: &report, equal: report.equal() })?);
        } else if !output.quiet || !report.equal() {
            write!(std::io::stdout().lock(), "{report}")?;
        }
        return Ok(if report.equal() { ExitCode::SUCCESS } else { differ });
    }
    let report = diff_databases(&args.old, &args.new)?;
    let checks: Vec<Check> = args.fail_on.iter().map(|t| t.check(&report)).collect();
    let failed = checks.iter().any(|c| c.exceeded);
    if output.json {
        outln!(
            "{}",
            serde_json::to_string(&Checked { report: &report, fail_on: &checks, failed })?
        );
    } else {
        if !output.quiet {
            write!(std::io::stdout().lock(), "{report}")?;
        }
        for check in &checks {
            let value = check.value.map_or("nothing to measure".to_string(), |v| format!("{v}"));
            let verdict = if check.exceeded { "EXCEEDED" } else { "ok" };
            outln!("fail-on {}: {value}, {verdict}", check.threshold);
        }
    }
    Ok(if failed { differ } else { ExitCode::SUCCESS })
}
