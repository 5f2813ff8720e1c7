//! The functional judge: whether a grasp touches a dataset instance where a reference grasp
//! touches its own, compared in the category's canonical frame through the instances' ground
//! truth. The pipeline labels every candidate with it (the `functional`, `judge_share`,
//! `keys_ok` and `judge_errors` columns) and the evaluation and authoring build on it. Objects
//! without ground truth but with part labels (scans) get the key-contact check alone
//! ([`PartMap`]).

mod canonical;
mod parts;
mod verdict;

pub use canonical::{canonical_contacts, canonical_source_contacts};
pub use parts::PartMap;
pub use verdict::{
    CanonicalContact, JudgeConfig, Judgement, KeyContact, judge, judge_up_to, matched_share,
};
