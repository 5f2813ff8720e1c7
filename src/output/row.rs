//! One database row: a candidate with the ids that make it unique and the context it came from.

use nalgebra::{Point3, UnitVector3};
use serde::Serialize;

use crate::replan::{Candidate, Method};

/// The ids of a row (see ARCHITECTURE.md, "Changes from the data model"): together with
/// `candidate.stage` and `candidate.sample` they make it unique.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct RowIds {
    /// The object category.
    pub category: String,
    /// The source object's name.
    pub source_object: String,
    /// The source grasp's name.
    pub source_grasp: String,
    /// The target object's name.
    pub target_object: String,
    /// How the grasp was transferred.
    pub method: Method,
    /// The contact variant (0 for the naive method).
    pub variant: u32,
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
    /// The warped contacts the variant reached for (warped method only): link, target point
    /// (m) and outward normal, as the replanner's targets.
    pub warped: Vec<(String, Point3<f64>, UnitVector3<f64>)>,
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
