//! Grasp replanning (paper Sec. III, Algorithm 1) and the naive baseline (Sec. IV-D).
//!
//! For one contact variant (warped target surflets paired with the hand's reference points) and
//! the transformed source hand pose T_w: SLSQP reach optimisation of f_c (eq. 7), collision
//! removal, finger closing and the force-closure test; pose sampling (h_p) and sampled
//! realignment (h_r) around the optimum; selection by f_g (eq. 9). Every candidate is a
//! [`Candidate`] record with a [`Status`], valid or not. Randomness comes from each candidate's
//! own stream (seed, stage, index), so results do not depend on scheduling.

mod candidate;
mod config;
mod grasp;
mod reach;
mod select;
mod stages;
mod target;

pub use candidate::{Candidate, CandidateContact, Method, Stage, Status};
pub use config::{Pregrasp, ReachConfig, ReplanConfig};
pub(crate) use grasp::toml_string;
pub use grasp::{SourceGrasp, load_source_grasp};
pub use reach::{Reach, ReachProblem, optimise_reach};
pub use select::{CONTACT_RADIUS, Selection, best_candidate, functional_distance, selection_order};
pub use stages::{Replan, Scene, StageTimes, replan, replan_naive, sample_rotation_within};
pub use target::{ReachTarget, variant_targets};
