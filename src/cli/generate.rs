//! `warpgrasp generate MANIFEST --out DIR`: the whole database, with a progress bar on a terminal
//! and plain log lines otherwise.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use warpgrasp::pipeline::{
    ApproachMode, EarlyStop, GenerateManifest, GenerateOptions, Generation, PerMethod, Shard,
    UnitReport, ValidateMode, load_manifest,
};
use warpgrasp::profile::{self, Measured};
use warpgrasp::replan::{Pregrasp, Selection};
use warpgrasp::validate::Squeeze;

use super::Output;

/// Arguments of `warpgrasp generate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The manifest (TOML; see the README).
    manifest: PathBuf,
    /// The output folder: part files plus checkpoints; one Parquet dataset.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Do shard I of N (0-based), e.g. `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, default_value = "0/1")]
    shard: Shard,
    #[command(flatten)]
    overrides: Overrides,
    /// Skip the units an interrupted run already finished.
    #[arg(long)]
    resume: bool,
    /// Count and time the stages and the queries inside them, and print where the time went
    /// (with --json: a `profile` list in the summary). Profiled runs are slower.
    #[arg(long)]
    profile: bool,
}

/// The manifest parameters `generate` and `eval` let the command line override.
#[derive(Debug, clap::Args)]
pub(super) struct Overrides {
    /// Early termination of the warped method with the default bounds where the manifest sets
    /// none (`[parameters.early_stop]`; see the README).
    #[arg(long)]
    early_stop: bool,
    /// Which candidates to validate in the physics simulation: selected, fc or none
    /// (default: the manifest's `validate`, else selected).
    #[arg(long)]
    validate: Option<ValidateMode>,
    /// How the warped method scores candidates for the selection: reference (f_g, eq. 9) or
    /// contacts (the warped contacts' distances to the links' contacts, capped at 20 mm)
    /// (default: the manifest's `selection`, else contacts).
    #[arg(long)]
    selection: Option<Selection>,
    /// How the warped method's fingers get from the open hand to closing: preshaped, open or
    /// optimised (default: the manifest's `pregrasp`, else preshaped).
    #[arg(long)]
    pregrasp: Option<Pregrasp>,
    /// Whether the open hand approaches to contact before closing: both (each pose gives the
    /// candidate without the approach and the one with it) or none (default: the manifest's
    /// `approach`, else none).
    #[arg(long)]
    approach: Option<ApproachMode>,
    /// How the physics test's motors squeeze: uniform, balanced or contacts (default: the
    /// manifest's `[parameters.physics] squeeze_rule`, else uniform).
    #[arg(long)]
    squeeze: Option<Squeeze>,
    /// Functional first: simulate only candidates scored within (1 + BAND) times the best
    /// (default: the manifest's `validate_band`, else none).
    #[arg(long)]
    validate_band: Option<f64>,
    /// The run seed (default: the manifest's `seed`, else 0), so that a manifest is run over
    /// several seeds without editing it.
    #[arg(long)]
    seed: Option<u64>,
}

impl Overrides {
    /// Sets the manifest's parameters the flags give.
    pub(super) fn apply(&self, manifest: &mut GenerateManifest) {
        if self.early_stop && manifest.parameters.early_stop.is_none() {
            manifest.parameters.early_stop = Some(EarlyStop::default());
        }
        if let Some(mode) = self.validate {
            manifest.parameters.validate = mode;
        }
        if let Some(selection) = self.selection {
            manifest.parameters.selection = selection;
        }
        if let Some(pregrasp) = self.pregrasp {
            manifest.parameters.pregrasp = pregrasp;
        }
        if let Some(approach) = self.approach {
            manifest.parameters.approach = approach;
        }
        if let Some(rule) = self.squeeze {
            manifest.parameters.physics.squeeze_rule = rule;
        }
        if let Some(band) = self.validate_band {
            manifest.parameters.validate_band = Some(band);
        }
        if let Some(seed) = self.seed {
            manifest.seed = seed;
        }
    }
}

/// Runs the generator and prints the summary.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let mut manifest = load_manifest(&args.manifest)?;
    args.overrides.apply(&mut manifest);
    let options = GenerateOptions {
        out: args.out.clone(),
        shard: args.shard,
        resume: args.resume,
        threads: args.threads,
    };
    let generation = Generation::new(&manifest, &options);
    let total = generation.units();
    let bar = (!output.quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = ProgressBar::new(total as u64);
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} units, {msg} [{elapsed} < {eta}]")
                .expect("a valid template"),
        );
        bar
    });
    let clock = Instant::now();
    let candidates = Mutex::new(0usize);
    let progress = |report: &UnitReport| {
        let mut count = candidates.lock().expect("not poisoned");
        *count += report.rows;
        let rate = *count as f64 / clock.elapsed().as_secs_f64().max(1e-9);
        match &bar {
            Some(bar) => {
                bar.set_position(report.done as u64);
                bar.set_message(format!("{rate:.0} candidates/s"));
            }
            None if !output.quiet => eprintln!(
                "unit {}/{} {}: {} candidates, {} valid{}{} ({rate:.0} candidates/s)",
                report.done,
                report.total,
                report.key,
                report.rows,
                report.valid,
                if report.failed { ", FAILED" } else { "" },
                if report.resumed { ", resumed" } else { "" },
            ),
            None => {}
        }
    };
    if args.profile {
        profile::enable();
    }
    let summary = generation.run(&progress)?;
    let measured = if args.profile { profile::report() } else { Vec::new() };
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let exit = match summary.failed {
        0 => ExitCode::SUCCESS,
        _ => ExitCode::from(super::status::UNITS_FAILED),
    };
    if output.json {
        if args.profile {
            #[derive(serde::Serialize)]
            struct Profiled<'a> {
                #[serde(flatten)]
                summary: &'a warpgrasp::pipeline::Summary,
                profile: &'a [Measured],
            }
            outln!(
                "{}",
                serde_json::to_string(&Profiled { summary: &summary, profile: &measured })?
            );
        } else {
            outln!("{}", serde_json::to_string(&summary)?);
        }
        return Ok(exit);
    }
    if output.quiet {
        return Ok(exit);
    }
    outln!(
        "{}: {} units ({} resumed, {} failed)",
        summary.part.display(),
        summary.units,
        summary.resumed,
        summary.failed
    );
    outln!(
        "  {} candidates, {} valid ({:.1} %); selected valid grasps: {} warped, {} naive",
        summary.candidates,
        summary.valid,
        100.0 * summary.valid as f64 / summary.candidates.max(1) as f64,
        summary.selected.warped,
        summary.selected.naive
    );
    if summary.functional != PerMethod::default() {
        outln!(
            "  of them judged functional (ground truth): {} warped, {} naive",
            summary.functional.warped,
            summary.functional.naive
        );
    }
    let skipped = match summary.skipped {
        0 => String::new(),
        n => format!(" ({n} skipped rows not counted)"),
    };
    outln!(
        "  {:.1} s on {} threads: {:.1} computed candidates/s per core{skipped}, {:.2} core-s per \
         transfer",
        summary.wall_s,
        summary.threads,
        summary.computed_per_core_s,
        summary.core_s_per_transfer
    );
    if args.profile {
        print_profile(&measured, summary.candidates)?;
    }
    // The Python that scripts/run.sh installs pandas into, where it is; else any Python with
    // pandas and pyarrow (the system's has neither on a fresh machine).
    let venv = std::path::Path::new("target/pyenv/bin/python");
    let (python, note) = if venv.is_file() {
        (venv.display().to_string(), "")
    } else {
        ("python3".to_string(), " (needs pandas and pyarrow: pip install pandas pyarrow)")
    };
    outln!(
        "  open it with: {python} -c \"import pandas as pd; df = pd.read_parquet('{}'); print(df)\"{note}",
        args.out.display()
    );
    Ok(exit)
}

/// The profile as a table: per operation its calls, calls per candidate, total time over all
/// threads, time per call and per candidate.
fn print_profile(measured: &[Measured], candidates: usize) -> std::io::Result<()> {
    let per = candidates.max(1) as f64;
    outln!(
        "  {:<26} {:>11} {:>10} {:>9} {:>10} {:>14}",
        "operation",
        "calls",
        "calls/cand",
        "total s",
        "us/call",
        "us/candidate"
    );
    for m in measured {
        let timed = m.seconds > 0.0;
        let cell = |x: f64, digits: usize| {
            if timed { format!("{x:.digits$}") } else { "-".to_string() }
        };
        outln!(
            "  {:<26} {:>11} {:>10.2} {:>9} {:>10} {:>14}",
            m.operation.name(),
            m.calls,
            m.calls as f64 / per,
            cell(m.seconds, 2),
            cell(m.seconds * 1e6 / m.calls as f64, 1),
            cell(m.seconds * 1e6 / per, 1),
        );
    }
    Ok(())
}
