//! The ground-truth columns of a unit's rows, where source and target are dataset instances:
//! the functional judge's verdict on every candidate, and the alignment's and warp's errors
//! against the true correspondence.

use nalgebra::{Isometry3, Point3, Rotation3};

use super::prepare::{Prepared, PreparedGrasp};
use crate::datasets::GroundTruth;
use crate::hand::Hand;
use crate::judge::{JudgeConfig, canonical_contacts, judge_up_to};
use crate::output::Truth;
use crate::replan::Candidate;
use crate::warp::{Variant, WarpResult};

/// Source surface samples used to measure an alignment's error.
const ALIGNMENT_SAMPLES: usize = 200;

/// The judge's columns of one candidate (empty without ground truth or contacts).
pub(crate) fn judge_candidate(
    hand: &Hand,
    target: &Prepared,
    grasp: &PreparedGrasp,
    candidate: &Candidate,
) -> Truth {
    if candidate.q.is_empty() {
        return Truth::default();
    }
    let (Some(truth), Some(reference)) = (&target.truth, &grasp.reference) else {
        // A labelled scan: the key contacts on their parts, and nothing that needs
        // correspondence.
        return match &target.labels {
            Some(labels) if !grasp.keys.is_empty() => {
                let contacts =
                    candidate.contacts.iter().map(|c| (hand.model.links[c.link].as_str(), c.point));
                Truth {
                    keys_ok: Some(labels.keys_on_parts(&grasp.keys, contacts)),
                    ..Truth::default()
                }
            }
            _ => Truth::default(),
        };
    };
    let contacts = canonical_contacts(hand, truth, &candidate.contacts);
    let verdict =
        judge_up_to(reference, &grasp.keys, &contacts, &JudgeConfig::default(), &grasp.symmetries);
    Truth {
        functional: Some(verdict.functional),
        judge_share: Some(verdict.share),
        keys_ok: Some(verdict.keys_ok),
        judge_errors: verdict.errors,
        judge_weights: reference.iter().map(|r| r.weight).collect(),
        ..Truth::default()
    }
}

/// The mean distance (m) between aligned source surflets and their true correspondents on the
/// target, over an even subsample of the source cloud; for a symmetric category, the smallest
/// over the symmetry's turns (the alignment cannot tell them apart).
pub(crate) fn alignment_error(
    source: &Prepared,
    target: &Prepared,
    grasp: &PreparedGrasp,
    transform: &Isometry3<f64>,
) -> Option<f64> {
    let (s, t) = (source.truth.as_ref()?, target.truth.as_ref()?);
    let surflets = source.cloud.surflets();
    let step = (surflets.len() / ALIGNMENT_SAMPLES).max(1);
    let points: Vec<Point3<f64>> = surflets.iter().step_by(step).map(|s| s.point).collect();
    least_over_turns(grasp, |turn| {
        let errors: Vec<f64> = points
            .iter()
            .filter_map(|p| Some((transform * p - true_point(s, t, p, turn)?).norm()))
            .collect();
        mean(&errors)
    })
}

/// The mean distance (m) between a variant's warped contacts and the true correspondents of
/// their source contacts (the smallest over the category's symmetry turns).
pub(crate) fn warp_error(
    source: &Prepared,
    target: &Prepared,
    grasp: &PreparedGrasp,
    warp: &WarpResult,
    variant: &Variant,
) -> Option<f64> {
    let (s, t) = (source.truth.as_ref()?, target.truth.as_ref()?);
    least_over_turns(grasp, |turn| {
        let errors: Vec<f64> = warp
            .contacts
            .iter()
            .zip(&variant.choices)
            .filter_map(|(warped, &choice)| {
                let source_contact = grasp.contacts.get(warped.source_index)?;
                let truth = true_point(s, t, &source_contact.point, turn)?;
                Some((warped.alternatives.get(choice)?.point - truth).norm())
            })
            .collect();
        mean(&errors)
    })
}

/// The target point corresponding to the source point `p` under the symmetry turn `turn`.
fn true_point(
    source: &GroundTruth,
    target: &GroundTruth,
    p: &Point3<f64>,
    turn: &Rotation3<f64>,
) -> Option<Point3<f64>> {
    let (part, canonical) = source.canonical_near(p);
    Some(target.locate(part, &(turn * canonical))?.point)
}

fn least_over_turns(
    grasp: &PreparedGrasp,
    error: impl Fn(&Rotation3<f64>) -> Option<f64>,
) -> Option<f64> {
    let identity = [Rotation3::identity()];
    let turns = if grasp.symmetries.is_empty() { &identity[..] } else { &grasp.symmetries };
    turns.iter().filter_map(error).min_by(f64::total_cmp)
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}
