//! Command-line parsing, logging set-up and error reporting for the `warpgrasp` binary. Each verb
//! has its own file that turns arguments into library calls and prints the result, as text or,
//! with `--json`, as JSON.

/// `println!` that returns the write error instead of panicking, so that a closed pipe
/// (`warpgrasp ... | head`) ends the program quietly.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

mod align;
mod author;
mod dataset;
mod diff;
mod eval;
mod generate;
mod hand;
mod inspect;
mod quality;
mod show;
mod transfer;
mod warp;

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use tracing_subscriber::EnvFilter;

/// Functional grasp databases for robot hands, by contact warping and replanning.
#[derive(Debug, Parser)]
#[command(name = "warpgrasp", version, about, long_about = None)]
pub struct Cli {
    /// More log output (-v info, -vv debug, -vvv trace). RUST_LOG overrides.
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    verbose: u8,
    /// Only errors in the log.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    quiet: bool,
    /// Print machine-readable JSON instead of a human summary.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Align a source mesh to a target mesh (surflet-pair pose clustering, overlap score).
    Align(align::Args),
    /// Author a source grasp from a recipe in canonical part terms (FC on its object).
    Author(author::Args),
    /// Procedural object categories with ground-truth correspondence: list, generate, sheet.
    Dataset(dataset::Args),
    /// What changed from one database to another, per category and method; --fail-on
    /// thresholds for nightly runs; --exact for bit-equality.
    Diff(diff::Args),
    /// Judge a manifest's transfers against the ground truth: the paper's Tables I-III.
    Eval(eval::Args),
    /// Generate the grasp database of a manifest (all transfers, every candidate, to Parquet).
    Generate(generate::Args),
    /// Describe a hand model: links, DOF, limits, fingers, reference points.
    Hand(hand::Args),
    /// Summarise mesh files: size, area, volume, watertightness, centre of mass, surflets.
    Inspect(inspect::Args),
    /// Grasp quality of a contact set: force closure, Ferrari-Canny epsilon, wrench-space volume.
    Quality(quality::Args),
    /// Picture a grasp of a database: glTF (.glb) or PNG, or a contact sheet of transfers.
    Show(show::Args),
    /// Transfer one source grasp onto one target object: align, warp, replan.
    Transfer(transfer::Args),
    /// Warp source contacts onto a target object (after aligning the two).
    Warp(warp::Args),
}

/// Output settings every verb shares.
#[derive(Debug, Clone, Copy)]
struct Output {
    json: bool,
    quiet: bool,
}

/// The exit statuses of every verb (2 is clap's, for a bad command line).
mod status {
    /// An error stopped the verb (a bad input, a limit), or it found a problem it checks for.
    pub const ERROR: u8 = 1;
    /// `generate`: the run finished, but some units failed; their `failed` rows say why.
    pub const UNITS_FAILED: u8 = 3;
    /// Output could not be written (disk full, permissions): finished work is kept, rerun with
    /// `--resume` once fixed.
    pub const WRITE_FAILED: u8 = 4;
    /// `diff`: a `--fail-on` threshold was exceeded, or with `--exact` the databases differ.
    pub const DIFFERENT: u8 = 5;
}

/// Parses the command line, runs the verb and turns failure into a message and an exit status
/// ([`status`]).
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose, cli.quiet);
    let output = Output { json: cli.json, quiet: cli.quiet };
    let result = match cli.command {
        Command::Align(args) => align::run(args, output),
        Command::Author(args) => author::run(args, output),
        Command::Dataset(args) => dataset::run(args, output),
        Command::Diff(args) => diff::run(args, output),
        Command::Eval(args) => eval::run(args, output),
        Command::Generate(args) => generate::run(args, output),
        Command::Hand(args) => hand::run(args, output),
        Command::Inspect(args) => inspect::run(args, output),
        Command::Quality(args) => quality::run(args, output),
        Command::Show(args) => show::run(args, output),
        Command::Transfer(args) => transfer::run(args, output),
        Command::Warp(args) => warp::run(args, output),
    };
    match result {
        Ok(code) => code,
        Err(error) if is_broken_pipe(&error) => ExitCode::SUCCESS,
        Err(error) => {
            report(&error);
            let write = matches!(error.downcast_ref(), Some(warpgrasp::Error::Write { .. }));
            ExitCode::from(if write { status::WRITE_FAILED } else { status::ERROR })
        }
    }
}

/// Whether the error is stdout's reader having gone away.
fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error
        .downcast_ref::<std::io::Error>()
        .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
}

/// Prints an error as one line, then its causes, to stderr.
fn report(error: &anyhow::Error) {
    eprintln!("error: {error}");
    for cause in error.chain().skip(1) {
        eprintln!("  caused by: {cause}");
    }
}

fn init_logging(verbose: u8, quiet: bool) {
    let default = match (quiet, verbose) {
        (true, _) => "error",
        (false, 0) => "warn",
        (false, 1) => "info",
        (false, 2) => "debug",
        (false, _) => "trace",
    };
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(default));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
}
