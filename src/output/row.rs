//! One database row: a candidate with the ids that make it unique and the context it came from,
//! made by one of three constructors: a replanned candidate, a transfer that failed, a variant
//! the early stop skipped.

use nalgebra::{Isometry3, Point3, UnitVector3};
use serde::Serialize;

use super::key::TransferKey;
use crate::replan::{Candidate, Stage, Status};

/// The ids of a row (see ARCHITECTURE.md, "Changes from the data model"): the transfer's key and
/// the contact variant; with `candidate.stage` and `candidate.sample` they make it unique.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct RowIds {
    /// The transfer.
    pub key: TransferKey,
    /// The contact variant (0 for the naive method).
    pub variant: u32,
}

/// What every candidate row of one contact variant shares: the alignment's overlap, the
/// variant's total distance and warped contacts, the source grasp's epsilon.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantContext {
    /// The rows' ids.
    pub ids: RowIds,
    /// Omega, the overlap score of the alignment used.
    pub overlap: f64,
    /// Total D of the variant (warped method only).
    pub warp_distance: Option<f64>,
    /// Epsilon of the source grasp on its source object.
    pub source_epsilon: Option<f64>,
    /// The warped contacts the variant reached for (empty for the naive method).
    pub warped: Vec<(String, Point3<f64>, UnitVector3<f64>)>,
}

/// A candidate row as written to Parquet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateRow {
    /// The ids.
    pub ids: RowIds,
    /// The candidate.
    pub candidate: Candidate,
    /// The name of each contact's link, in `candidate.contacts` order.
    pub contact_links: Vec<String>,
    /// Why, when the status is not ok (or when the whole unit failed).
    pub message: Option<String>,
    /// Whether it is the winner of its (source grasp, target object, method).
    pub selected: bool,
    /// Omega, the overlap score of the alignment used.
    pub overlap: f64,
    /// Total D of the variant (warped method only).
    pub warp_distance: Option<f64>,
    /// Epsilon quality of the source grasp on its source object, for quality ratios.
    pub source_epsilon: Option<f64>,
    /// The ground-truth evaluation, where source and target are dataset instances.
    pub truth: Truth,
    /// The physics validation, where the candidate was simulated.
    pub validation: Option<crate::validate::Validation>,
    /// Whether the selected grasp also holds under DexGraspBench's fixed load
    /// ([`ValidateConfig::fixed_load`](crate::validate::ValidateConfig::fixed_load)); `None`
    /// on the other rows and where the selected grasp was not simulated.
    pub fixed_load_pass: Option<bool>,
    /// The warped contacts the variant reached for (warped method only): link, target point
    /// (m) and outward normal, as the replanner's targets.
    pub warped: Vec<(String, Point3<f64>, UnitVector3<f64>)>,
}

impl CandidateRow {
    /// The row of a replanned `candidate` of the variant `context` (not yet selected or
    /// validated), with its contacts' link names and the ground truth's verdict.
    pub fn candidate(
        context: &VariantContext,
        candidate: Candidate,
        contact_links: Vec<String>,
        truth: Truth,
    ) -> Self {
        Self {
            ids: context.ids.clone(),
            candidate,
            contact_links,
            message: None,
            selected: false,
            overlap: context.overlap,
            warp_distance: context.warp_distance,
            source_epsilon: context.source_epsilon,
            truth,
            validation: None,
            fixed_load_pass: None,
            warped: context.warped.clone(),
        }
    }

    /// The one row of a transfer that could not run (status `failed`), `error` its message.
    pub fn failed(ids: RowIds, error: &dyn std::fmt::Display) -> Self {
        let candidate = Candidate::unclosed(
            Stage::Feasibility,
            0,
            Isometry3::identity(),
            Vec::new(),
            f64::NAN,
            Status::Failed,
        );
        Self::empty(ids, candidate, f64::NAN, None, error.to_string())
    }

    /// The one row of a contact variant that the early stop skipped (status `skipped`), with
    /// the alignment's `overlap`, the variant's total distance and the `reason`.
    pub fn skipped(ids: RowIds, overlap: f64, warp_distance: f64, reason: String) -> Self {
        let candidate = Candidate::unclosed(
            Stage::Feasibility,
            0,
            Isometry3::identity(),
            Vec::new(),
            f64::NAN,
            Status::Skipped,
        );
        Self::empty(ids, candidate, overlap, Some(warp_distance), reason)
    }

    fn empty(
        ids: RowIds,
        candidate: Candidate,
        overlap: f64,
        warp_distance: Option<f64>,
        message: String,
    ) -> Self {
        Self {
            ids,
            candidate,
            contact_links: Vec::new(),
            message: Some(message),
            selected: false,
            overlap,
            warp_distance,
            source_epsilon: None,
            truth: Truth::default(),
            validation: None,
            fixed_load_pass: None,
            warped: Vec::new(),
        }
    }
}

/// What the ground truth says about a row (every field empty when the objects carry none).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Truth {
    /// The functional judge's verdict (see `judge`).
    pub functional: Option<bool>,
    /// The share of the source grasp's contact weight matched within the judge's radius.
    pub judge_share: Option<f64>,
    /// Whether every key contact of the source grasp lies on its part.
    pub keys_ok: Option<bool>,
    /// Per source contact: the canonical distance (m) to this grasp's nearest contact on the
    /// same link, or `None` where that link touches nothing.
    pub judge_errors: Vec<Option<f64>>,
    /// The source contacts' weights, in `judge_errors` order (to re-judge at another radius).
    pub judge_weights: Vec<f64>,
    /// Mean distance (m) between aligned source surface points and their ground-truth
    /// correspondents on the target: the alignment's error.
    pub align_error: Option<f64>,
    /// Mean distance (m) between the variant's warped contacts and the ground-truth
    /// correspondents of their source contacts (warped method only).
    pub warp_error: Option<f64>,
}
