//! One transfer asked for by its files rather than by a manifest (`warpgrasp transfer`): the
//! manifest of one transfer built from them by the manifest loader's own rules (paths resolved,
//! names from [`unique_names`](super::unique_names)), run by [`transfer_one`], and reported as
//! a [`TransferReport`] that prints the human summary (`Display`) or the JSON one (`Serialize`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;
use serde_json::json;

use super::manifest::{GenerateManifest, Parameters, SourceObject, TargetObject, resolve_path};
use super::metadata::RunMetadata;
use super::names::unique_names;
use super::plan::Shard;
use super::transfer::{Transfer, transfer_one};
use crate::error::{Error, Result};
use crate::hand::load_hand_description;
use crate::output::{CandidateRow, write_candidates};
use crate::replan::{Method, Stage, Status, load_source_grasp};

/// A transfer of one source grasp onto one target object, by its files.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferRequest {
    /// The hand description; `None` for the one the grasp file names.
    pub hand: Option<PathBuf>,
    /// The source object's mesh.
    pub source: PathBuf,
    /// The source grasp's file.
    pub grasp: PathBuf,
    /// The target object's mesh.
    pub target: PathBuf,
    /// The target's part-label sidecar, if any.
    pub target_parts: Option<PathBuf>,
    /// The objects' category (empty: none, and the judge labels nothing).
    pub category: String,
    /// How the grasp is transferred.
    pub method: Method,
    /// The run seed.
    pub seed: u64,
    /// The stage parameters (`naive` follows `method`).
    pub parameters: Parameters,
}

impl TransferRequest {
    /// The manifest of this one transfer.
    pub fn manifest(&self) -> Result<GenerateManifest> {
        let hand = match &self.hand {
            Some(hand) => hand.clone(),
            None => load_source_grasp(&self.grasp)?.hand.ok_or_else(|| Error::InvalidFile {
                path: self.grasp.clone(),
                kind: "grasp",
                detail: "it names no hand; give --hand HAND.toml".into(),
            })?,
        };
        let name = |path: &Path| unique_names(&[(path.to_path_buf(), None)]).swap_remove(0);
        let source = SourceObject {
            name: name(&self.source),
            category: self.category.clone(),
            mesh: resolve_path(self.source.clone()),
            grasps: vec![(name(&self.grasp), self.grasp.clone())],
        };
        let target = TargetObject {
            name: name(&self.target),
            category: self.category.clone(),
            mesh: resolve_path(self.target.clone()),
            parts: self.target_parts.clone().map(resolve_path),
        };
        let parameters =
            Parameters { naive: self.method == Method::Naive, ..self.parameters.clone() };
        Ok(GenerateManifest::single(hand, source, target, self.seed, parameters))
    }

    /// Runs the transfer; with `out`, writes every candidate there (the database schema, with
    /// the metadata `show` needs to draw it). An error where the transfer could not run.
    pub fn run(&self, out: Option<&Path>) -> Result<TransferReport> {
        let clock = Instant::now();
        let manifest = self.manifest()?;
        let transfer = transfer_one(&manifest, self.method)?;
        if let Some(out) = out {
            let hand = load_hand_description(&manifest.hand)?;
            let metadata = RunMetadata::new(&manifest, &hand, Shard::ALL);
            write_candidates(out, &transfer.rows, &metadata.pairs())?;
        }
        Ok(TransferReport {
            source: self.source.clone(),
            target: self.target.clone(),
            method: self.method,
            transfer,
            time_ms: clock.elapsed().as_secs_f64() * 1e3,
        })
    }
}

/// What a transfer did: its rows and runs, and the summaries `warpgrasp transfer` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferReport {
    /// The source mesh, as given.
    pub source: PathBuf,
    /// The target mesh, as given.
    pub target: PathBuf,
    /// The method.
    pub method: Method,
    /// The transfer's rows and per-variant runs.
    pub transfer: Transfer,
    /// Wall time (ms), writing included.
    pub time_ms: f64,
}

impl TransferReport {
    /// The selected row, where a valid grasp was found.
    pub fn best(&self) -> Option<&CandidateRow> {
        self.transfer.rows.iter().find(|r| r.selected)
    }

    /// How a variant is named in the summaries.
    fn name(&self, variant: u32) -> String {
        match self.method {
            Method::Naive => "naive".to_string(),
            Method::Warped => format!("variant {variant}"),
        }
    }

    fn of_run(&self, variant: u32) -> impl Iterator<Item = &CandidateRow> + Clone {
        self.transfer.rows.iter().filter(move |r| r.ids.variant == variant)
    }
}

impl Serialize for TransferReport {
    /// The source contacts, the overlap, per run its reach, candidates, best and stage times,
    /// the best row's run, index in its run and score, and the time.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let t = &self.transfer;
        let runs: Vec<_> = t
            .runs
            .iter()
            .map(|run| {
                let candidates: Vec<_> = self.of_run(run.variant).map(|r| &r.candidate).collect();
                let best = self.of_run(run.variant).position(|r| r.selected);
                json!({
                    "name": self.name(run.variant),
                    "replan": {
                        "reach": run.reach,
                        "candidates": candidates,
                        "best": best,
                        "times": run.times,
                    },
                })
            })
            .collect();
        let best = t.rows.iter().position(|r| r.selected).map(|b| {
            let row = &t.rows[b];
            let run = t.runs.iter().position(|r| r.variant == row.ids.variant);
            let candidate = t.rows[..b].iter().filter(|r| r.ids.variant == row.ids.variant);
            json!({ "run": run, "candidate": candidate.count(), "f_g": row.candidate.f_g })
        });
        json!({
            "source_contacts": t.source_contacts,
            "overlap": t.rows.first().map(|r| r.overlap),
            "runs": runs,
            "best": best,
            "time_ms": self.time_ms,
        })
        .serialize(serializer)
    }
}

impl std::fmt::Display for TransferReport {
    /// A line for the transfer, one per run with its per-stage counts and times, the best grasp
    /// (or that none was found) and the total time.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let t = &self.transfer;
        writeln!(
            f,
            "{} -> {} ({}, {} source contacts, overlap {:.3})",
            self.source.display(),
            self.target.display(),
            self.method.name(),
            t.source_contacts.len(),
            t.rows.first().map_or(f64::NAN, |r| r.overlap),
        )?;
        for run in &t.runs {
            let count = |stage: Stage| {
                let of_stage = self.of_run(run.variant).filter(|r| r.candidate.stage == stage);
                let ok = of_stage.clone().filter(|r| r.candidate.status == Status::Ok).count();
                format!("{ok}/{} FC", of_stage.count())
            };
            let reach = run.reach.as_ref().map_or(String::new(), |r| {
                format!(
                    "f_c {:.2} -> {:.2} in {} evaluations; ",
                    r.initial_cost, r.cost, r.evaluations
                )
            });
            let ms = |us: u64| us as f64 / 1e3;
            let times = &run.times;
            writeln!(
                f,
                "  {}: {reach}feasibility {}, sampling {}, realignment {}; {:.0} ms (reach {:.1}, \
                 feasibility {:.1}, sampling {:.0}, realignment {:.0})",
                self.name(run.variant),
                count(Stage::Feasibility),
                count(Stage::Sampling),
                count(Stage::Realignment),
                ms(times.total_us()),
                ms(times.reach_us),
                ms(times.feasibility_us),
                ms(times.sampling_us),
                ms(times.realignment_us),
            )?;
        }
        match self.best() {
            Some(row) => {
                let c = &row.candidate;
                let p = c.pose.translation.vector;
                let (roll, pitch, yaw) = c.pose.rotation.euler_angles();
                let held = match &row.validation {
                    Some(v) if v.pass => ", held in simulation",
                    Some(_) => ", dropped in simulation",
                    None => "",
                };
                writeln!(
                    f,
                    "best: {} {} #{} score {:.4}, epsilon {}, {} contacts{held}",
                    self.name(row.ids.variant),
                    c.stage.name(),
                    c.sample,
                    c.f_g,
                    c.epsilon.map_or("-".into(), |e| format!("{e:.4}")),
                    c.contacts.len()
                )?;
                writeln!(
                    f,
                    "  pose: translation ({:.4}, {:.4}, {:.4}) m, rpy ({roll:.3}, {pitch:.3}, \
                     {yaw:.3}) rad",
                    p.x, p.y, p.z
                )?;
                writeln!(f, "  joints: {:.3?}", c.q)?;
            }
            None => writeln!(f, "no valid (collision-free, force-closure) grasp found")?,
        }
        write!(f, "total {:.0} ms", self.time_ms)
    }
}
