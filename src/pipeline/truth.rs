//! The ground-truth columns of a unit's rows, where source and target are dataset instances:
//! the functional judge's verdict on every candidate, and the alignment's and warp's errors
//! against the true correspondence.

use nalgebra::Isometry3;

use super::prepare::{Prepared, PreparedGrasp};
use crate::eval::{JudgeConfig, canonical_contacts, judge};
use crate::hand::Hand;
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
    let (Some(truth), Some(reference)) = (&target.truth, &grasp.reference) else {
        return Truth::default();
    };
    if candidate.q.is_empty() {
        return Truth::default();
    }
    let contacts = canonical_contacts(hand, truth, &candidate.contacts);
    let verdict = judge(reference, &grasp.keys, &contacts, &JudgeConfig::default());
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
/// target, over an even subsample of the source cloud.
pub(crate) fn alignment_error(
    source: &Prepared,
    target: &Prepared,
    transform: &Isometry3<f64>,
) -> Option<f64> {
    let (s, t) = (source.truth.as_ref()?, target.truth.as_ref()?);
    let surflets = source.cloud.surflets();
    let step = (surflets.len() / ALIGNMENT_SAMPLES).max(1);
    let errors: Vec<f64> = surflets
        .iter()
        .step_by(step)
        .filter_map(|surflet| {
            let (part, canonical) = s.canonical_near(&surflet.point);
            let truth = t.locate(part, &canonical)?;
            Some((transform * surflet.point - truth.point).norm())
        })
        .collect();
    mean(&errors)
}

/// The mean distance (m) between a variant's warped contacts and the true correspondents of
/// their source contacts.
pub(crate) fn warp_error(
    source: &Prepared,
    target: &Prepared,
    grasp: &PreparedGrasp,
    warp: &WarpResult,
    variant: &Variant,
) -> Option<f64> {
    let (s, t) = (source.truth.as_ref()?, target.truth.as_ref()?);
    let errors: Vec<f64> = warp
        .contacts
        .iter()
        .zip(&variant.choices)
        .filter_map(|(warped, &choice)| {
            let source_contact = grasp.contacts.get(warped.source_index)?;
            let (part, canonical) = s.canonical_near(&source_contact.point);
            let truth = t.locate(part, &canonical)?;
            Some((warped.alternatives.get(choice)?.point - truth.point).norm())
        })
        .collect();
    mean(&errors)
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}
