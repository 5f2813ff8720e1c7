//! The transfer operation: one source grasp onto one target object by one method (align, warp,
//! replan each contact variant, early stop, select, validate, ground truth), as rows. `generate`
//! runs it for every unit of a manifest, `warpgrasp transfer` for one.

use crate::profile::{self, Operation, measure};
use nalgebra::Isometry3;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::configs::ValidationPlan;
use super::manifest::{GenerateManifest, ValidateMode};
use super::plan::{Plan, Unit};
use super::prepare::{Caches, Prepared, PreparedGrasp};
use super::truth::{alignment_error, judge_candidate, warp_error};
use crate::align::Alignment;
use crate::error::{Error, Result};
use crate::hand::{Hand, HandShapes, load_hand_description};
use crate::output::{CandidateRow, Truth, VariantContext};
use crate::quality::WrenchFrame;
use crate::replan::{
    Candidate, Method, Reach, ReachTarget, Scene, StageTimes, Status, replan, replan_naive,
    selection_order, variant_targets,
};
use crate::validate::{Validation, validate_grasp};
use crate::warp::{SourceContact, Variant, warp_contacts};

/// A transfer's outcome: every candidate as a database row, and what the replanner reports of
/// each replanned variant beyond its candidates.
#[derive(Debug, Clone, PartialEq)]
pub struct Transfer {
    /// The rows, sorted by (variant, stage, sample); one `skipped` row per variant left out by
    /// the early stop.
    pub rows: Vec<CandidateRow>,
    /// Per replanned variant (one for the naive method), in variant order.
    pub runs: Vec<VariantRun>,
    /// The source grasp's contacts on its object.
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

/// Transfers the one grasp of a manifest of one transfer ([`GenerateManifest::single`]) onto its
/// target by `method`, with the hand, objects and alignment prepared for it alone: the rows
/// `generate` writes for the same grasp, target and method, from the same seeds (a grasp onto
/// its own object is allowed here).
pub fn transfer_one(manifest: &GenerateManifest, method: Method) -> Result<Transfer> {
    let plan = Plan::single(manifest, method)?;
    let hand = load_hand_description(&plan.hand)?;
    let shapes = HandShapes::new(&hand)?;
    let caches = Caches::new(&plan, &hand, &shapes);
    transfer_unit(&plan.units[0], &hand, &caches)
}

/// What a unit reads, prepared: its objects, alignment and source grasp, held for its whole run
/// (the caches may drop their own handles meanwhile).
struct Inputs {
    source: Arc<Prepared>,
    target: Arc<Prepared>,
    alignment: Arc<Alignment>,
    grasp: Arc<PreparedGrasp>,
}

impl Inputs {
    fn of(unit: &Unit, caches: &Caches) -> Result<Self> {
        let slots = unit.slots();
        let (source, target) = (caches.source(slots.source)?, caches.target(slots.target)?);
        let alignment = caches
            .alignment(slots.source, slots.target)
            .map_err(|e| Error::Stage { stage: "alignment", error: Arc::new(e) })?;
        let grasp = caches.grasp(slots.source, slots.grasp)?;
        Ok(Self { source, target, alignment, grasp })
    }
}

/// Runs `unit` with the run's shared `caches`: its rows, selected and validated. An error is a
/// unit that could not run (an object that does not load or align, a grasp that touches
/// nothing); the caller writes it as one `failed` row.
pub(crate) fn transfer_unit(unit: &Unit, hand: &Hand, caches: &Caches) -> Result<Transfer> {
    let inputs = Inputs::of(unit, caches)?;
    let Inputs { source, target, alignment, grasp } = &inputs;
    let scene = Scene {
        hand,
        shapes: caches.shapes(),
        object: &target.collider,
        frame: WrenchFrame::of(&target.mesh.mass_properties()),
    };
    let start: Isometry3<f64> = alignment.transform * grasp.pose;
    let align_error = alignment_error(source, target, grasp, &alignment.transform);
    let configs = unit.configs();
    // A candidate's row in its variant's context.
    let row = |context: &VariantContext, c: Candidate, warp_error: Option<f64>| {
        let links = c.contacts.iter().map(|k| hand.model.links[k.link].clone()).collect();
        let truth = Truth { align_error, warp_error, ..judge_candidate(hand, target, grasp, &c) };
        CandidateRow::candidate(context, c, links, truth)
    };
    let context = |variant: u32, warp_distance, warped| VariantContext {
        ids: unit.row_ids(variant),
        overlap: alignment.overlap,
        warp_distance,
        source_epsilon: grasp.epsilon,
        warped,
    };
    let (mut rows, mut runs) = (Vec::new(), Vec::new());
    match unit.key.method {
        Method::Naive => {
            let config = configs.replan(unit.variant_seed(0), false);
            let result = replan_naive(&scene, &start, &grasp.q, &config);
            runs.push(VariantRun { variant: 0, reach: None, times: result.times });
            let context = context(0, None, Vec::new());
            rows.extend(result.candidates.into_iter().map(|c| row(&context, c, None)));
        }
        Method::Warped => {
            let warp = measure(Operation::Warp, || {
                warp_contacts(
                    &source.cloud,
                    &target.cloud,
                    &alignment.transform,
                    &grasp.contacts,
                    &configs.warp,
                )
            })
            .map_err(|e| Error::Stage { stage: "warping", error: Arc::new(e) })?;
            let variants: Vec<_> =
                warp.variants.iter().take(configs.variants).enumerate().collect();
            if variants.is_empty() {
                return Err(Error::NoVariant);
            }
            // A variant's rows and its run report.
            let replan_variant = |&(k, variant): &(usize, &Variant)| -> Replanned {
                let targets = variant_targets(hand, &warp, variant);
                let warp_error = warp_error(source, target, grasp, &warp, variant);
                let result =
                    replan(&scene, &targets, &start, &configs.replan(unit.variant_seed(k), true));
                profile::flush();
                let run =
                    VariantRun { variant: k as u32, reach: result.reach, times: result.times };
                let warped = warped_contacts(hand, &targets);
                let context = context(k as u32, Some(variant.total_distance), warped);
                let rows =
                    result.candidates.into_iter().map(|c| row(&context, c, warp_error)).collect();
                (rows, Some(run))
            };
            let per_variant = replan_variants(unit, &variants, alignment.overlap, &replan_variant);
            for (variant_rows, run) in per_variant {
                rows.extend(variant_rows);
                runs.extend(run);
            }
        }
    }
    select_and_validate(&mut rows, unit, hand, caches, target);
    profile::flush();
    Ok(Transfer { rows, runs, source_contacts: grasp.contacts.clone() })
}

/// A variant's rows and its run report (none where the early stop skipped it).
type Replanned = (Vec<CandidateRow>, Option<VariantRun>);

/// A variant's reach targets as the rows store them: the reference point's link, the target
/// point and normal.
fn warped_contacts(
    hand: &Hand,
    targets: &[ReachTarget],
) -> Vec<(String, nalgebra::Point3<f64>, nalgebra::UnitVector3<f64>)> {
    targets
        .iter()
        .map(|t| {
            let link = hand.reference_points[t.reference_point].link;
            (hand.model.links[link].clone(), t.point, t.normal)
        })
        .collect()
}

/// Replans the unit's `variants`: all in parallel without an early stop; with one, best total D
/// first, one after the other, until `after` variants got a candidate within f_g, the rest
/// becoming one skipped row each.
fn replan_variants(
    unit: &Unit,
    variants: &[(usize, &Variant)],
    overlap: f64,
    replan_variant: &(dyn Fn(&(usize, &Variant)) -> Replanned + Sync),
) -> Vec<Replanned> {
    let Some(early) = unit.configs().early_stop else {
        return variants.par_iter().map(replan_variant).collect();
    };
    let mut reached = 0;
    variants
        .iter()
        .map(|v| {
            if reached >= early.after {
                let reason = format!(
                    "early stop: {reached} variant(s) before this one reached f_g <= {}",
                    early.f_g
                );
                let row = CandidateRow::skipped(
                    unit.row_ids(v.0 as u32),
                    overlap,
                    v.1.total_distance,
                    reason,
                );
                return (vec![row], None);
            }
            let replanned = replan_variant(v);
            let good =
                |r: &CandidateRow| r.candidate.status == Status::Ok && r.candidate.f_g <= early.f_g;
            reached += usize::from(replanned.0.iter().any(good));
            replanned
        })
        .collect()
}

/// Marks the selected row: without validation the valid candidate with the lowest selection
/// score; with it, the best-scored valid candidate that holds in the physics test, simulating
/// best first until one does (`validate = "selected"`, at most `validate_limit`) or every valid
/// candidate (`"fc"`), and the best-scored one where none holds.
fn select_and_validate(
    rows: &mut [CandidateRow],
    unit: &Unit,
    hand: &Hand,
    caches: &Caches,
    target: &Prepared,
) {
    // The valid candidates in the selection's order: lowest score first, ties to the earlier.
    let order = selection_order(rows.iter().map(|r| &r.candidate));
    let Some(&best) = order.first() else { return };
    rows[best].selected = true;
    let ValidationPlan { mode, limit, min_epsilon, band } = unit.configs().validation;
    if mode == ValidateMode::None {
        return;
    }
    let object = match caches.sim_object(unit.slots().target) {
        Ok(object) => object,
        Err(e) => {
            tracing::warn!("{}: not validated: {e}", unit.key);
            return;
        }
    };
    let config = &unit.configs().validate;
    // Best first, those with epsilon >= validate_min_epsilon before the others.
    // Functional first: only those scored within the band of the best.
    let best_score = rows[best].candidate.f_g;
    let within = |i: &usize| band.is_none_or(|b| rows[*i].candidate.f_g <= best_score * (1.0 + b));
    let (mut simulate, rest): (Vec<usize>, Vec<usize>) = order
        .iter()
        .copied()
        .filter(within)
        .partition(|&i| rows[i].candidate.epsilon.unwrap_or(0.0) >= min_epsilon);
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
                    config,
                )
            });
            // It may have run on a worker that steals nothing more: count it now.
            profile::flush();
            validation
        };
        match mode {
            ValidateMode::Selected => validate_until_one_holds(&queue, &run),
            _ => queue.par_iter().map(|&i| (i, run(i))).collect(),
        }
    };
    // The first in the queue's order that holds: the same whichever finished first.
    let held = validations.iter().find(|(_, v)| v.pass).map(|&(i, _)| i);
    for (i, validation) in validations {
        rows[i].validation = Some(validation);
    }
    let selected = held.unwrap_or(best);
    if let Some(i) = held {
        rows[best].selected = false;
        rows[i].selected = true;
    }
    // The selected grasp under DexGraspBench's fixed load too, for the report's comparison (the
    // same verdict where the protocol's load is that one already).
    let Some(validation) = &rows[selected].validation else { return };
    let fixed = config.fixed_load();
    rows[selected].fixed_load_pass = Some(if fixed == *config {
        validation.pass
    } else {
        let c = &rows[selected].candidate;
        measure(Operation::FixedLoadValidation, || {
            validate_grasp(hand, caches.shapes(), &object, &target.collider, &c.pose, &c.q, &fixed)
        })
        .pass
    });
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
