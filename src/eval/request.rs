//! One evaluation as `warpgrasp eval` asks for it: the manifest's database generated into the
//! report folder (or an existing one read), every transfer judged, the report and its tables
//! written, and the headline figures as an [`EvalReport`] that prints the human summary
//! (`Display`) or the JSON one (`Serialize`).

use std::path::PathBuf;

use serde::Serialize;

use super::report::evaluate;
use super::write::{Sheets, generated, success, write_report};
use crate::error::Result;
use crate::judge::JudgeConfig;
use crate::output::{part_files, read_metadata, read_rows};
use crate::pipeline::{GenerateManifest, GenerateOptions, Shard, UnitReport, generate};

/// An evaluation of a manifest's transfers.
#[derive(Debug, Clone)]
pub struct EvalRequest {
    /// The manifest, as loaded (and overridden).
    pub manifest: GenerateManifest,
    /// Its file, which the report names.
    pub manifest_path: PathBuf,
    /// The report folder (and, when generating, its `db/`).
    pub out: PathBuf,
    /// An existing database (a folder or a part file) to evaluate instead of generating one.
    pub db: Option<PathBuf>,
    /// Worker threads when generating (default: all cores).
    pub threads: Option<usize>,
    /// Reuse the finished units of an interrupted run when generating.
    pub resume: bool,
    /// Draw the contact sheets (Fig. 5) into the report.
    pub sheets: bool,
    /// The judge's thresholds.
    pub judge: JudgeConfig,
}

impl EvalRequest {
    /// Generates the database (reporting each unit to `progress`) unless one was given, judges
    /// it and writes the report.
    pub fn run(&self, progress: &(dyn Fn(&UnitReport) + Sync)) -> Result<EvalReport> {
        let db = match &self.db {
            Some(db) => db.clone(),
            None => {
                let out = self.out.join("db");
                let options = GenerateOptions {
                    out: out.clone(),
                    shard: Shard::ALL,
                    resume: self.resume,
                    threads: self.threads,
                };
                generate(&self.manifest, &options, progress)?;
                out
            }
        };
        let rows = read_rows(&db)?;
        let evaluation = evaluate(&rows, &self.judge);
        let metadata = match part_files(&db)?.first() {
            Some(part) => read_metadata(part)?,
            None => Vec::new(),
        };
        let catalogue = self.manifest.catalogue();
        let sheets = Sheets { catalogue: &catalogue, rows: &rows, tile: (240, 240) };
        let files = write_report(
            &evaluation,
            &self.manifest_path,
            &metadata,
            &self.out,
            self.sheets.then_some(sheets),
        )?;
        let (warped_functional, naive_functional, transfers) = success(&evaluation, &[]);
        let (warped_generated, naive_generated) = generated(&evaluation, &[]);
        Ok(EvalReport {
            report: self.out.join("report.md"),
            transfers,
            warped_functional,
            naive_functional,
            warped_generated,
            naive_generated,
            files,
            judged: evaluation.judged(),
        })
    }
}

/// The headline figures of an evaluation and the files it wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvalReport {
    /// `report.md`.
    pub report: PathBuf,
    /// Transfers judged.
    pub transfers: usize,
    /// Of them, stable and functional with warps.
    pub warped_functional: usize,
    /// Of them, stable and functional by the naive method.
    pub naive_functional: usize,
    /// Transfers for which the warped method generated a functional valid candidate.
    pub warped_generated: usize,
    /// Transfers for which the naive method generated a functional valid candidate.
    pub naive_generated: usize,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Whether some selected grasp was judged against ground truth.
    #[serde(skip)]
    pub judged: bool,
}

impl std::fmt::Display for EvalReport {
    /// The report's path and the stable functional transfers by each method (or that nothing
    /// could be judged).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "wrote {}", self.report.display())?;
        let (warped, naive, transfers) =
            (self.warped_functional, self.naive_functional, self.transfers);
        if self.judged {
            write!(
                f,
                "stable and functional: {warped}/{transfers} with warps, {naive}/{transfers} naive"
            )
        } else {
            write!(
                f,
                "no target has ground truth: no transfer is judged functional (see the report)"
            )
        }
    }
}
