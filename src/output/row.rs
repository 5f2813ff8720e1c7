//! One database row: a candidate with the ids that make it unique and the context it came from.

use serde::Serialize;

use crate::replan::Candidate;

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
    /// `warped` or `naive`.
    pub method: &'static str,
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
}
