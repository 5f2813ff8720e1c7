//! `generate`: every unit of a manifest (or of one shard) on a work-stealing pool, rows streamed
//! over a bounded channel to one writer that checkpoints each finished unit, then one part file.
//!
//! Output folder layout: `part-I-of-N.parquet` (the shard's rows, sorted by ids; the folder is
//! one Parquet dataset) and `.units/I-of-N/KEY.parquet`, one checkpoint per finished unit (a
//! dot-folder, which pyarrow and pandas skip). `resume` reuses the checkpoints of a killed run.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crossbeam::channel::{Receiver, bounded};
use rayon::prelude::*;
use serde::Serialize;

use super::manifest::GenerateManifest;
use super::metadata::RunMetadata;
use super::plan::{Plan, Shard, Unit};
use super::prepare::Caches;
use super::transfer::transfer_unit;
use crate::error::{Error, Result};
use crate::hand::{HandShapes, load_hand_description};
use crate::output::{
    CandidateRow, TransferKey, merge_candidate_files, read_metadata, write_candidates,
};
use crate::replan::{Method, Status};

/// What the writer counts: units done, of them resumed from checkpoints, and the candidates
/// this run computed (the rows of the units it ran, less their skipped rows).
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    done: usize,
    resumed: usize,
    computed: usize,
}

/// Settings of [`generate`].
#[derive(Debug, Clone, PartialEq)]
pub struct GenerateOptions {
    /// The output folder (created if missing).
    pub out: PathBuf,
    /// The share of the work to do. Default: all.
    pub shard: Shard,
    /// Reuse checkpoints of finished units from an earlier, interrupted run. Default false.
    pub resume: bool,
    /// Worker threads; `None` for all cores.
    pub threads: Option<usize>,
}

/// What a finished unit reports, for progress display.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitReport {
    /// The unit.
    pub key: TransferKey,
    /// Its rows.
    pub rows: usize,
    /// Rows with status ok.
    pub valid: usize,
    /// Whether it failed as a whole (a `failed` row).
    pub failed: bool,
    /// Whether it came from a checkpoint.
    pub resumed: bool,
    /// Units finished so far, of the shard's total.
    pub done: usize,
    /// The shard's units.
    pub total: usize,
}

/// A count for each method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct PerMethod {
    /// With warps.
    pub warped: usize,
    /// The naive baseline.
    pub naive: usize,
}

impl PerMethod {
    /// The count of `method`, to change.
    fn of(&mut self, method: Method) -> &mut usize {
        match method {
            Method::Warped => &mut self.warped,
            Method::Naive => &mut self.naive,
        }
    }
}

/// The end-of-run summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The part file written.
    pub part: PathBuf,
    /// Units of this shard.
    pub units: usize,
    /// Of them, taken from checkpoints.
    pub resumed: usize,
    /// Of them, failed as a whole.
    pub failed: usize,
    /// Candidate rows written.
    pub candidates: usize,
    /// Of them, the rows of variants the early stop skipped (status `skipped`): no candidate
    /// was computed for them.
    pub skipped: usize,
    /// Of them, valid (status ok: collision-free and FC).
    pub valid: usize,
    /// The candidates this run computed: the rows of the units it ran, less their skipped
    /// ones; the rows of units resumed from checkpoints were computed by an earlier run.
    pub computed: usize,
    /// Selected grasps that are valid, per method.
    pub selected: PerMethod,
    /// Of them, judged functional (where the objects carry ground truth), per method.
    pub functional: PerMethod,
    /// Wall time (s).
    pub wall_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// `computed` per second and worker thread: the throughput figure, comparable across
    /// thread counts (a resumed run counts only the units it ran).
    pub computed_per_core_s: f64,
    /// Thread-seconds per unit (a transfer) this run computed: wall time times threads over
    /// the units not resumed.
    pub core_s_per_transfer: f64,
    /// The process's peak resident memory (MiB), where the system says (Linux: `VmHWM`).
    pub peak_rss_mib: Option<f64>,
}

/// The process's peak resident set size (MiB) from `/proc/self/status`, on systems that have it.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 =
        line.trim_start_matches("VmHWM:").trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib / 1024.0)
}

/// Runs the manifest's units of `options.shard` and writes its part file. Units that fail
/// become `failed` rows; an error is returned only for what stops the whole run (the hand, the
/// output folder). The same as [`Generation::new`] then [`Generation::run`].
pub fn generate(
    manifest: &GenerateManifest,
    options: &GenerateOptions,
    progress: &(dyn Fn(&UnitReport) + Sync),
) -> Result<Summary> {
    Generation::new(manifest, options).run(progress)
}

/// A run of the generator before it starts: the [`Plan`] of the manifest's shard, built once,
/// so that a caller can learn how many units will run ([`units`](Self::units)) before it
/// [`run`](Self::run)s them.
#[derive(Debug)]
pub struct Generation<'a> {
    manifest: &'a GenerateManifest,
    options: &'a GenerateOptions,
    plan: Plan,
}

impl<'a> Generation<'a> {
    /// The run of `manifest`'s units of `options.shard`.
    pub fn new(manifest: &'a GenerateManifest, options: &'a GenerateOptions) -> Self {
        Self { manifest, options, plan: Plan::new(manifest).shard(options.shard) }
    }

    /// How many units the run has.
    pub fn units(&self) -> usize {
        self.plan.units.len()
    }

    /// Runs the units and writes the shard's part file (see [`generate`]).
    pub fn run(self, progress: &(dyn Fn(&UnitReport) + Sync)) -> Result<Summary> {
        let Self { manifest, options, plan } = self;
        let clock = Instant::now();
        let hand = load_hand_description(&manifest.hand)?;
        let shapes = HandShapes::new(&hand)?;
        let shard = options.shard;
        let units = &plan.units;
        let checkpoints =
            options.out.join(".units").join(format!("{}-of-{}", shard.index, shard.count));
        fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
            move |e| Error::write(path, e)
        }
        if !options.resume && checkpoints.exists() {
            std::fs::remove_dir_all(&checkpoints).map_err(io(&checkpoints))?;
        }
        std::fs::create_dir_all(&checkpoints).map_err(io(&checkpoints))?;
        let checkpoint = |unit: &Unit| checkpoints.join(format!("{}.parquet", unit.checkpoint()));
        let run = RunMetadata::new(manifest, &hand, shard);
        let metadata = run.pairs();
        let threads = options
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::InvalidParameter { name: "threads", detail: e.to_string() })?;
        let caches = Caches::new(&plan, &hand, &shapes);
        // Units are worked on target by target (the rows still go out in `units`' order), so that
        // an object's caches are dropped soon after its first unit starts, not at the end of its
        // category: memory follows the units in flight, not the manifest's size.
        let mut order: Vec<usize> = (0..units.len()).collect();
        order.sort_by_key(|&i| {
            let (key, slots) = (&units[i].key, units[i].slots());
            (&key.pair.category, slots.target, slots.source, slots.grasp, key.method)
        });
        let (sender, receiver) = bounded::<(usize, Option<Vec<CandidateRow>>)>(2 * threads);
        let total = units.len();
        // Set when the writer fails (a full disk): the workers start no more units.
        let stopped = AtomicBool::new(false);
        let tally = std::thread::scope(|scope| -> Result<Tally> {
            // The writer: one checkpoint per unit, as units finish.
            let (stopped, metadata, checkpoint) = (&stopped, &metadata, &checkpoint);
            let writer = scope.spawn(move || -> Result<Tally> {
                let written = write_checkpoints(receiver, units, checkpoint, metadata, progress);
                if written.is_err() {
                    stopped.store(true, Ordering::Relaxed);
                }
                written
            });
            pool.install(|| {
                order.par_iter().for_each_with(sender, |sender, &index| {
                    let unit = &units[index];
                    if stopped.load(Ordering::Relaxed) {
                        return;
                    }
                    // A checkpoint counts only if written with this manifest and these parameters.
                    let reusable = |path: &Path| {
                        path.is_file()
                            && read_metadata(path).is_ok_and(|found| run.same_run(&found))
                    };
                    let rows = if options.resume && reusable(&checkpoint(unit)) {
                        None
                    } else {
                        // A unit that cannot run is one `failed` row saying why.
                        Some(match transfer_unit(unit, &hand, &caches) {
                            Ok(transfer) => transfer.rows,
                            Err(error) => vec![CandidateRow::failed(unit.row_ids(0), &error)],
                        })
                    };
                    caches.release(unit);
                    // The writer only stops receiving after an error, which it reports itself.
                    let _ = sender.send((index, rows));
                });
            });
            writer.join().expect("the writer thread does not panic")
        })?;
        let Tally { resumed, computed, .. } = tally;
        let inputs: Vec<PathBuf> = units.iter().map(checkpoint).collect();
        let part = options.out.join(format!("part-{}-of-{}.parquet", shard.index, shard.count));
        let candidates = merge_candidate_files(&inputs, &part, &metadata)?;
        // Counted from the checkpoints read back, so resumed units count as they did when run.
        let Counts { valid, skipped, failed, selected, functional } = count_checkpoints(&inputs)?;
        let wall_s = clock.elapsed().as_secs_f64();
        let core_s = wall_s * threads as f64;
        Ok(Summary {
            part,
            units: total,
            resumed,
            failed,
            candidates,
            skipped,
            valid,
            computed,
            selected,
            functional,
            wall_s,
            threads,
            computed_per_core_s: computed as f64 / core_s,
            core_s_per_transfer: core_s / (total - resumed).max(1) as f64,
            peak_rss_mib: peak_rss_mib(),
        })
    }
}

/// The writer's loop: one checkpoint per unit as units finish, with progress reports and the
/// tally. Returns at the first write error (the workers then start no more units).
fn write_checkpoints(
    receiver: Receiver<(usize, Option<Vec<CandidateRow>>)>,
    units: &[Unit],
    checkpoint: &dyn Fn(&Unit) -> PathBuf,
    metadata: &[(String, String)],
    progress: &(dyn Fn(&UnitReport) + Sync),
) -> Result<Tally> {
    let total = units.len();
    let mut tally = Tally::default();
    for (index, rows) in receiver {
        let unit = &units[index];
        tally.done += 1;
        let from_checkpoint = rows.is_none();
        let (rows, valid, failed) = match rows {
            Some(rows) => {
                write_candidates(checkpoint(unit), &rows, metadata)?;
                let count = |status| rows.iter().filter(|r| r.candidate.status == status).count();
                tally.computed += rows.len() - count(Status::Skipped);
                (rows.len(), count(Status::Ok), count(Status::Failed) > 0)
            }
            None => (0, 0, false),
        };
        tally.resumed += usize::from(from_checkpoint);
        let report = UnitReport {
            key: unit.key.clone(),
            rows,
            valid,
            failed,
            resumed: from_checkpoint,
            done: tally.done,
            total,
        };
        progress(&report);
    }
    Ok(tally)
}

/// What the summary counts of the finished units.
struct Counts {
    valid: usize,
    skipped: usize,
    failed: usize,
    selected: PerMethod,
    functional: PerMethod,
}

/// Counts the rows of the checkpoint files (one per unit): valid rows, failed units, and the
/// valid selected and functional grasps per method (warped, naive).
fn count_checkpoints(files: &[PathBuf]) -> Result<Counts> {
    let mut counts = Counts {
        valid: 0,
        skipped: 0,
        failed: 0,
        selected: PerMethod::default(),
        functional: PerMethod::default(),
    };
    for file in files {
        let rows = crate::output::read_rows(file)?;
        counts.valid += rows.iter().filter(|r| r.status == Status::Ok).count();
        counts.skipped += rows.iter().filter(|r| r.status == Status::Skipped).count();
        counts.failed += usize::from(rows.iter().any(|r| r.status == Status::Failed));
        for r in rows.iter().filter(|r| r.selected && r.status == Status::Ok) {
            *counts.selected.of(r.key.method) += 1;
            *counts.functional.of(r.key.method) += usize::from(r.functional == Some(true));
        }
    }
    Ok(counts)
}
