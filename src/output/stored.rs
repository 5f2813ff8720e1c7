//! A row as a database holds it: [`StoredRow`], what [`read_rows`](super::read_rows) gives
//! back, each field filled from its column as [`COLUMNS`](super::COLUMNS) says.
//!
//! Why a second row type beside [`CandidateRow`](super::CandidateRow), the row the pipeline
//! writes: a `CandidateRow` holds the pipeline's own values ([`Candidate`](crate::replan::Candidate)
//! with contact links as indices into the hand, the whole
//! [`Validation`](crate::validate::Validation) with its per-direction record and squeeze
//! motions), of which the file keeps a projection (link names, four validation columns, counts
//! and shares derived from them). A `StoredRow` is that projection and no more: plain values
//! that the evaluation, `show` and the tests read without the hand or the pipeline's types, and
//! that need not follow them when they change. The schema names each column once, with how the
//! writer reads it from a `CandidateRow` and how the reader stores it here.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::Serialize;

use super::key::{TransferKey, TransferPair};
use crate::replan::{Method, Stage, Status};

/// One stored candidate row, reduced to its ids, outcome and ground-truth columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredRow {
    /// The transfer (serialised flat: category, source object and grasp, target, method).
    #[serde(flatten)]
    pub key: TransferKey,
    /// The contact variant.
    pub variant: u32,
    /// The stage that produced it.
    pub stage: Stage,
    /// The index within the stage.
    pub sample: u32,
    /// Whether the hand approached to contact before closing (with the stage and sample, the
    /// row's identity within its variant).
    pub approached: bool,
    /// The candidate's status.
    pub status: Status,
    /// Why, where the status is not ok.
    pub message: Option<String>,
    /// Whether it won its (grasp, target, method).
    pub selected: bool,
    /// Force closure.
    pub fc: bool,
    /// Epsilon quality.
    pub epsilon: Option<f64>,
    /// The selection score: f_g (eq. 9), or with `selection = "contacts"` the capped contact
    /// distances; naive: the joint distance. Null where nothing was scored.
    pub f_g: Option<f64>,
    /// The source grasp's epsilon.
    pub source_epsilon: Option<f64>,
    /// The judge's verdict.
    pub functional: Option<bool>,
    /// Whether the key contacts lie on their parts.
    pub keys_ok: Option<bool>,
    /// Per source contact, the canonical distance to the nearest same-link contact (m).
    pub judge_errors: Vec<Option<f64>>,
    /// The source contacts' weights.
    pub judge_weights: Vec<f64>,
    /// The alignment's mean ground-truth error (m).
    pub align_error: Option<f64>,
    /// The variant's mean warp error (m).
    pub warp_error: Option<f64>,
    /// Time spent on the candidate (microseconds).
    pub time_us: u32,
    /// Whether it held in the physics validation (null where not simulated).
    pub sim_pass: Option<bool>,
    /// Whether the selected grasp also held under DexGraspBench's fixed load (null on other
    /// rows and where not simulated).
    pub sim_pass_fixed: Option<bool>,
    /// The hand pose: x, y, z (m), quaternion w, x, y, z.
    pub hand_pose: [f64; 7],
    /// The joints after closing (rad).
    pub joints: Vec<f64>,
    /// Per contact: its link.
    pub contact_links: Vec<String>,
    /// Per contact: the object point (m).
    pub contact_points: Vec<[f64; 3]>,
    /// Per contact: the outward normal.
    pub contact_normals: Vec<[f64; 3]>,
    /// Per warped contact: its link.
    pub warped_links: Vec<String>,
    /// Per warped contact: the target point (m).
    pub warped_points: Vec<[f64; 3]>,
    /// Per warped contact: the outward normal.
    pub warped_normals: Vec<[f64; 3]>,
}

impl StoredRow {
    /// The hand pose (hand frame in the target frame).
    pub fn pose(&self) -> Isometry3<f64> {
        let [x, y, z, w, i, j, k] = self.hand_pose;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
        )
    }

    /// A row before the reader fills it: every field a placeholder that the reader overwrites
    /// from its column (the reader fails where a column it stores is missing).
    pub(super) fn unread() -> Self {
        Self {
            key: TransferKey { pair: TransferPair::default(), method: Method::Warped },
            variant: 0,
            stage: Stage::Feasibility,
            sample: 0,
            approached: false,
            status: Status::Failed,
            message: None,
            selected: false,
            fc: false,
            epsilon: None,
            f_g: None,
            source_epsilon: None,
            functional: None,
            keys_ok: None,
            judge_errors: Vec::new(),
            judge_weights: Vec::new(),
            align_error: None,
            warp_error: None,
            time_us: 0,
            sim_pass: None,
            sim_pass_fixed: None,
            hand_pose: [0.0; 7],
            joints: Vec::new(),
            contact_links: Vec::new(),
            contact_points: Vec::new(),
            contact_normals: Vec::new(),
            warped_links: Vec::new(),
            warped_points: Vec::new(),
            warped_normals: Vec::new(),
        }
    }
}
