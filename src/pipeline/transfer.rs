//! The transfer operation: one source grasp onto one target object by one method (align, warp,
//! replan each contact variant, early stop, select, validate, ground truth), as rows. `generate`
//! runs it for every unit of a manifest, `warpgrasp transfer` for one.

use crate::profile::{self, Operation, measure};
use nalgebra::Isometry3;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, Ordering};

use super::manifest::{GenerateManifest, ValidateMode};
use super::prepare::Caches;
use super::truth::{alignment_error, judge_candidate, warp_error};
use super::units::Unit;
use crate::error::Result;
use crate::hand::{Hand, HandShapes, load_hand_description};
use crate::output::{CandidateRow, RowIds, Truth};
use crate::quality::{QualityConfig, QualityMeasures, WrenchFrame};
use crate::replan::{
    Candidate, Method, Reach, ReplanConfig, Scene, Stage, StageTimes, Status, replan, replan_naive,
    selection_order, variant_targets,
};
use crate::validate::{Validation, validate_grasp};
use crate::warp::{SourceContact, Variant, WarpConfig, warp_contacts};

/// The replanner's settings for a unit's variant; `early` applies the manifest's early stop.
fn replan_config(manifest: &GenerateManifest, seed: u64, early: bool) -> ReplanConfig {
    let p = &manifest.parameters;
    ReplanConfig {
        pose_samples: p.pose_samples,
        realignments: p.realignments,
        quality: QualityConfig {
            friction: p.friction,
            cone_edges: p.cone_edges,
            measures: if p.volume {
                QualityMeasures::EpsilonAndVolume
            } else {
                QualityMeasures::Epsilon
            },
        },
        selection: p.selection,
        pregrasp: p.pregrasp,
        stop_below_f_g: p.early_stop.filter(|_| early).map(|e| e.f_g),
        skip_above_f_c: p.early_stop.filter(|_| early).and_then(|e| e.f_c),
        seed,
        ..ReplanConfig::default()
    }
}

/// A transfer's outcome: every candidate as a database row, and what the replanner reports of
/// each replanned variant beyond its candidates.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// The rows, sorted by (variant, stage, sample); one `failed` row where the transfer could
    /// not run, one `skipped` row per variant left out by the early stop.
    pub rows: Vec<CandidateRow>,
    /// Per replanned variant (one for the naive method), in variant order.
    pub runs: Vec<VariantRun>,
    /// The source grasp's contacts on its object (empty where the transfer failed before).
    pub source_contacts: Vec<SourceContact>,
}

/// What replanning one contact variant reports beside its candidates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantRun {
    /// The variant (0 for the naive method).
    pub variant: u32,
    /// The reach optimisation (absent for the naive method).
    pub reach: Option<Reach>,
    /// Wall time per stage.
    pub times: StageTimes,
}

/// Transfers `unit` of `manifest` on its own (the hand, objects and alignment prepared for it
/// alone): the rows `generate` writes for the unit, from the same seeds. `unit` need not be one
/// of [`all_units`](super::all_units) (a grasp onto its own object is allowed here).
pub fn transfer_one(manifest: &GenerateManifest, unit: &Unit) -> Result<Transfer> {
    let hand = load_hand_description(&manifest.hand)?;
    let shapes = HandShapes::new(&hand)?;
    let caches = Caches::new(manifest, &hand, &shapes, std::slice::from_ref(unit));
    Ok(transfer_unit(unit, manifest, &hand, &caches))
}

/// Runs `unit` with the run's shared `caches`. A unit that cannot run gives one row with status
/// `failed` and the reason.
pub(crate) fn transfer_unit(
    unit: &Unit,
    manifest: &GenerateManifest,
    hand: &Hand,
    caches: &Caches,
) -> Transfer {
    let ids = unit.ids(manifest);
    let row_ids = |variant: u32| RowIds {
        category: ids[0].to_string(),
        source_object: ids[1].to_string(),
        source_grasp: ids[2].to_string(),
        target_object: ids[3].to_string(),
        method: unit.method,
        variant,
    };
    let failed = |message: String| Transfer {
        rows: vec![failure_row(row_ids(0), message)],
        runs: Vec::new(),
        source_contacts: Vec::new(),
    };
    let (source, target) = match (caches.source(unit.source), caches.target(unit.target)) {
        (Err(e), _) | (_, Err(e)) => return failed(e),
        (Ok(s), Ok(t)) => (s, t),
    };
    let alignment = match caches.alignment(unit.source, unit.target) {
        Ok(a) => a,
        Err(e) => return failed(format!("alignment failed: {e}")),
    };
    let grasp = match caches.grasp(unit.source, unit.grasp) {
        Ok(g) => g,
        Err(e) => return failed(e),
    };
    // Held for the unit's whole run: the caches may drop their own handles meanwhile.
    let (source, target, alignment, grasp) = (&*source, &*target, &*alignment, &*grasp);
    let scene = Scene {
        hand,
        shapes: caches.shapes(),
        object: &target.collider,
        frame: WrenchFrame::of(&target.mesh.mass_properties()),
    };
    let start: Isometry3<f64> = alignment.transform * grasp.pose;
    let align_error = alignment_error(source, target, grasp, &alignment.transform);
    let link_names = |c: &Candidate| {
        c.contacts.iter().map(|k| hand.model.links[k.link].clone()).collect::<Vec<_>>()
    };
    let mut rows: Vec<CandidateRow> = Vec::new();
    let mut runs: Vec<VariantRun> = Vec::new();
    match unit.method {
        Method::Naive => {
            let result = replan_naive(
                &scene,
                &start,
                &grasp.q,
                &replan_config(manifest, unit.seed(manifest, 0), false),
            );
            runs.push(VariantRun { variant: 0, reach: None, times: result.times });
            rows.extend(result.candidates.into_iter().map(|c| CandidateRow {
                ids: row_ids(0),
                contact_links: link_names(&c),
                message: None,
                selected: false,
                overlap: alignment.overlap,
                warp_distance: None,
                source_epsilon: grasp.epsilon,
                truth: Truth { align_error, ..judge_candidate(hand, target, grasp, &c) },
                validation: None,
                warped: Vec::new(),
                candidate: c,
            }));
        }
        Method::Warped => {
            let warp = match measure(Operation::Warp, || {
                warp_contacts(
                    &source.cloud,
                    &target.cloud,
                    &alignment.transform,
                    &grasp.contacts,
                    &WarpConfig::default(),
                )
            }) {
                Ok(w) => w,
                Err(e) => return failed(format!("warping failed: {e}")),
            };
            let variants: Vec<_> =
                warp.variants.iter().take(manifest.parameters.variants).enumerate().collect();
            if variants.is_empty() {
                return failed("warping gave no contact variant".into());
            }
            // A variant's rows and its run report (none where the early stop skipped it).
            type Replanned = (Vec<CandidateRow>, Option<VariantRun>);
            let replan_variant = |&(k, variant): &(usize, &Variant)| -> Replanned {
                let targets = variant_targets(hand, &warp, variant);
                let warp_error = warp_error(source, target, grasp, &warp, variant);
                let config = replan_config(manifest, unit.seed(manifest, k), true);
                let result = replan(&scene, &targets, &start, &config);
                profile::flush();
                let run =
                    VariantRun { variant: k as u32, reach: result.reach, times: result.times };
                let warped: Vec<_> = targets
                    .iter()
                    .map(|t| {
                        let link = hand.reference_points[t.reference_point].link;
                        (hand.model.links[link].clone(), t.point, t.normal)
                    })
                    .collect();
                let rows = result
                    .candidates
                    .into_iter()
                    .map(|c| CandidateRow {
                        ids: row_ids(k as u32),
                        contact_links: link_names(&c),
                        message: None,
                        selected: false,
                        overlap: alignment.overlap,
                        warp_distance: Some(variant.total_distance),
                        source_epsilon: grasp.epsilon,
                        truth: Truth {
                            align_error,
                            warp_error,
                            ..judge_candidate(hand, target, grasp, &c)
                        },
                        validation: None,
                        warped: warped.clone(),
                        candidate: c,
                    })
                    .collect();
                (rows, Some(run))
            };
            let per_variant: Vec<Replanned> = match manifest.parameters.early_stop {
                None => variants.par_iter().map(replan_variant).collect(),
                // Best total D first, one after the other, until `after` variants got a
                // candidate within f_g; the rest become one skipped row each.
                Some(early) => {
                    let mut reached = 0;
                    variants
                        .iter()
                        .map(|v| {
                            if reached >= early.after {
                                let mut row = failure_row(
                                    row_ids(v.0 as u32),
                                    format!(
                                        "early stop: {reached} variant(s) before this one reached \
                                         f_g <= {}",
                                        early.f_g
                                    ),
                                );
                                row.candidate.status = Status::Skipped;
                                row.overlap = alignment.overlap;
                                row.warp_distance = Some(v.1.total_distance);
                                return (vec![row], None);
                            }
                            let replanned = replan_variant(v);
                            let good = |r: &CandidateRow| {
                                r.candidate.status == Status::Ok && r.candidate.f_g <= early.f_g
                            };
                            reached += usize::from(replanned.0.iter().any(good));
                            replanned
                        })
                        .collect()
                }
            };
            for (variant_rows, run) in per_variant {
                rows.extend(variant_rows);
                runs.extend(run);
            }
        }
    }
    select_and_validate(&mut rows, unit, manifest, hand, caches, target);
    profile::flush();
    Transfer { rows, runs, source_contacts: grasp.contacts.clone() }
}

/// Marks the selected row: without validation the valid candidate with the lowest selection
/// score; with it, the best-scored valid candidate that holds in the physics test, simulating
/// best first until one does (`validate = "selected"`, at most `validate_limit`) or every valid
/// candidate (`"fc"`), and the best-scored one where none holds.
fn select_and_validate(
    rows: &mut [CandidateRow],
    unit: &Unit,
    manifest: &GenerateManifest,
    hand: &Hand,
    caches: &Caches,
    target: &super::prepare::Prepared,
) {
    // The valid candidates in the selection's order: lowest score first, ties to the earlier.
    let order = selection_order(rows.iter().map(|r| &r.candidate));
    let Some(&best) = order.first() else { return };
    rows[best].selected = true;
    let p = &manifest.parameters;
    let limit = match p.validate {
        ValidateMode::None => return,
        ValidateMode::Selected => p.validate_limit,
        ValidateMode::Fc => usize::MAX,
    };
    let object = match caches.sim_object(unit.target) {
        Ok(object) => object,
        Err(e) => {
            tracing::warn!("{}: not validated: {e}", unit.key(manifest));
            return;
        }
    };
    let config = p.physics.config(p.friction);
    // Best first, those with epsilon >= validate_min_epsilon before the others.
    let (mut simulate, rest): (Vec<usize>, Vec<usize>) = order
        .iter()
        .copied()
        .partition(|&i| rows[i].candidate.epsilon.unwrap_or(0.0) >= p.validate_min_epsilon);
    simulate.extend(rest);
    let queue: Vec<usize> = simulate.into_iter().take(limit).collect();
    let validations = {
        let rows: &[CandidateRow] = rows;
        let run = |i: usize| {
            let c = &rows[i].candidate;
            let validation = measure(Operation::Validation, || {
                validate_grasp(
                    hand,
                    caches.shapes(),
                    &object,
                    &target.collider,
                    &c.pose,
                    &c.q,
                    &config,
                )
            });
            // It may have run on a worker that steals nothing more: count it now.
            profile::flush();
            validation
        };
        match p.validate {
            ValidateMode::Selected => validate_until_one_holds(&queue, &run),
            _ => queue.par_iter().map(|&i| (i, run(i))).collect(),
        }
    };
    // The first in the queue's order that holds: the same whichever finished first.
    let held = validations.iter().find(|(_, v)| v.pass).map(|&(i, _)| i);
    for (i, validation) in validations {
        rows[i].validation = Some(validation);
    }
    if let Some(i) = held {
        rows[best].selected = false;
        rows[i].selected = true;
    }
}

/// Validates the candidates `queue` (row indices, best first) in order until one holds, and
/// returns those validations in order, up to and including that one: the rows record what a
/// sequential best-first run simulates. Candidates go two at a time through `rayon::join`, so
/// that an idle worker (at the end of a run) simulates the next candidate while the current one
/// runs; that speculative result is dropped when the current one holds, and when no worker is
/// idle the next one runs only if the current one did not hold.
fn validate_until_one_holds(
    queue: &[usize],
    run: &(dyn Fn(usize) -> Validation + Sync),
) -> Vec<(usize, Validation)> {
    let mut done = Vec::new();
    for pair in queue.chunks(2) {
        let first_held = AtomicBool::new(false);
        let (first, second) = rayon::join(
            || {
                let v = run(pair[0]);
                first_held.store(v.pass, Ordering::Release);
                v
            },
            || pair.get(1).filter(|_| !first_held.load(Ordering::Acquire)).map(|&i| run(i)),
        );
        // The second is `None` where the first held without a worker to take it.
        for (i, validation) in
            std::iter::once((pair[0], first)).chain(pair.get(1).copied().zip(second))
        {
            let held = validation.pass;
            done.push((i, validation));
            if held {
                return done;
            }
        }
    }
    done
}

/// A row standing for a unit that could not run.
fn failure_row(ids: RowIds, message: String) -> CandidateRow {
    CandidateRow {
        ids,
        candidate: Candidate {
            stage: Stage::Feasibility,
            sample: 0,
            pose: Isometry3::identity(),
            q: Vec::new(),
            contacts: Vec::new(),
            fc: false,
            epsilon: None,
            volume: None,
            f_c: f64::NAN,
            f_g: f64::NAN,
            self_penetration: None,
            removal_translation: 0.0,
            removal_rotation: 0.0,
            status: Status::Failed,
            time_us: 0,
        },
        contact_links: Vec::new(),
        message: Some(message),
        selected: false,
        overlap: f64::NAN,
        warp_distance: None,
        source_epsilon: None,
        truth: Truth::default(),
        validation: None,
        warped: Vec::new(),
    }
}
