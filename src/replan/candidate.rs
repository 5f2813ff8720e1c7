//! Candidate records: every grasp the replanner tried, with its stage, scores and status.

use nalgebra::{Isometry3, Point3, UnitVector3};
use serde::Serialize;

use crate::hand::HandContact;

/// How a grasp is transferred onto the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The paper's naive baseline: only the aligned hand pose is transferred, the fingers close
    /// from the source joints (no warping, no reach optimisation).
    Naive,
    /// The paper's method: the contacts are warped and a grasp replanned to reach them.
    Warped,
}

impl Method {
    /// Every method, in the order of their names.
    pub const ALL: [Self; 2] = [Self::Naive, Self::Warped];

    /// The name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Naive => "naive",
            Method::Warped => "warped",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// The stage of Algorithm 1 that produced a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Steps 1 to 5: the optimised configuration, freed of collisions.
    Feasibility,
    /// Steps 6 to 10: a pose sampled around the optimised one.
    Sampling,
    /// Steps 11 to 14: the optimised configuration pushed out along a preferred rotation.
    Realignment,
}

impl Stage {
    /// Every stage, in Algorithm 1's order.
    pub const ALL: [Self; 3] = [Self::Feasibility, Self::Sampling, Self::Realignment];

    /// The name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Feasibility => "feasibility",
            Stage::Sampling => "sampling",
            Stage::Realignment => "realignment",
        }
    }
}

/// Why a candidate is or is not a valid grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Collision-free and force closure: a valid grasp. Collision-free means: no link deeper
    /// than the removal tolerance (0.5 mm) in the object, and none in another link of the hand
    /// (the pairs that self-collision checks) deeper than that either.
    Ok,
    /// Collision-free, but its contacts are not force closure.
    NotFc,
    /// Closed, but two links of the hand overlap deeper than the removal tolerance in the final
    /// configuration (the candidate's `self_penetration` says how deep), whatever its contacts:
    /// a hand that cannot exist. Closing and preshaping stop at the hand, so this marks a
    /// configuration that started overlapping (one given so, or left by a removal that does not
    /// check self-collision).
    SelfCollision,
    /// Collision removal failed; the candidate was not closed.
    CollisionUnresolved,
    /// The reach optimisation failed (feasibility stage only); the candidate is its best point.
    OptimiserFailed,
    /// The approach candidate of a pose where the open hand could not approach: a link
    /// touched the object where collision removal left the hand, or none touched within the
    /// approach distance (the hand backs off, as GraspIt! does). The candidate without the
    /// approach is the same grasp, so this one is not closed again.
    NoApproach,
    /// Skipped by an early-termination rule.
    Skipped,
    /// The whole unit failed before any candidate (an object that does not load or align, a
    /// grasp that makes no contact); the row's message says why.
    Failed,
}

impl Status {
    /// Every status.
    pub const ALL: [Self; 8] = [
        Self::Ok,
        Self::NotFc,
        Self::SelfCollision,
        Self::CollisionUnresolved,
        Self::OptimiserFailed,
        Self::NoApproach,
        Self::Skipped,
        Self::Failed,
    ];

    /// The name used in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NotFc => "not_fc",
            Status::SelfCollision => "self_collision",
            Status::CollisionUnresolved => "collision_unresolved",
            Status::OptimiserFailed => "optimiser_failed",
            Status::NoApproach => "no_approach",
            Status::Skipped => "skipped",
            Status::Failed => "failed",
        }
    }
}

impl std::str::FromStr for Stage {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

impl std::str::FromStr for Status {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// A contact of a closed candidate, as stored (object frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CandidateContact {
    /// The hand link.
    pub link: usize,
    /// The object's surface point (m).
    pub point: Point3<f64>,
    /// The object's outward normal there.
    pub normal: UnitVector3<f64>,
}

impl From<&HandContact> for CandidateContact {
    fn from(c: &HandContact) -> Self {
        Self { link: c.link, point: c.point, normal: c.normal }
    }
}

/// One candidate grasp and everything measured about it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// The stage that produced it.
    pub stage: Stage,
    /// Its index within the stage (0 for feasibility).
    pub sample: usize,
    /// Whether the hand approached to contact before closing ([`approach_to_contact`]); with
    /// the approach on, every pose gives two candidates, without and with it, so `stage`,
    /// `sample` and this identify a candidate of a variant.
    ///
    /// [`approach_to_contact`]: crate::hand::approach_to_contact
    pub approached: bool,
    /// How far the approach moved the hand along its approach direction (m), where it touched
    /// the object; `None` for a candidate without the approach, or one not closed.
    pub approach_distance: Option<f64>,
    /// The final hand pose (hand frame to object frame), after collision removal.
    pub pose: Isometry3<f64>,
    /// The final joints, after closing.
    pub q: Vec<f64>,
    /// The contacts after closing.
    pub contacts: Vec<CandidateContact>,
    /// Force closure of the contacts.
    pub fc: bool,
    /// Epsilon quality (largest ball in the wrench hull), where FC and computed.
    pub epsilon: Option<f64>,
    /// Volume of the wrench hull, where computed.
    pub volume: Option<f64>,
    /// f_c (eq. 7) of the configuration the candidate started from.
    pub f_c: f64,
    /// f_g (eq. 9): the functional distance to the warped contacts (lower is better); for the
    /// naive method, the distance of the joint vector to the source grasp's.
    pub f_g: f64,
    /// The deepest penetration of one link of the hand into another in the final configuration
    /// (m; 0 when no checked pair touches), by the exact pair queries of
    /// [`deepest_self_penetration`](crate::hand::deepest_self_penetration); `None` where the
    /// candidate was not closed.
    pub self_penetration: Option<f64>,
    /// How far collision removal moved the palm (m).
    pub removal_translation: f64,
    /// How far collision removal turned the hand (rad).
    pub removal_rotation: f64,
    /// Whether it is a valid grasp, and if not why.
    pub status: Status,
    /// Wall time spent on it (microseconds).
    pub time_us: u64,
}

impl Candidate {
    /// A candidate that was never closed (skipped, or standing for a transfer that could not
    /// run): at `pose` with joints `q`, no contacts, no quality, scored `f_g`.
    pub fn unclosed(
        stage: Stage,
        sample: usize,
        pose: Isometry3<f64>,
        q: Vec<f64>,
        f_g: f64,
        status: Status,
    ) -> Self {
        Self {
            stage,
            sample,
            approached: false,
            approach_distance: None,
            pose,
            q,
            contacts: Vec::new(),
            fc: false,
            epsilon: None,
            volume: None,
            f_c: f64::NAN,
            f_g,
            self_penetration: None,
            removal_translation: 0.0,
            removal_rotation: 0.0,
            status,
            time_us: 0,
        }
    }

    /// This candidate, marked as the approach candidate of its pose where `approached`.
    pub fn approached(self, approached: bool) -> Self {
        Self { approached, ..self }
    }
}
