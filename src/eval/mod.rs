//! Evaluation against ground truth: the functional judge, source grasps authored from recipes,
//! and the paper's tables (`warpgrasp author`, `warpgrasp eval`).
//!
//! Everything here needs dataset instances, whose meshes carry the canonical position and part
//! of every vertex (see [`crate::datasets`]).

mod author;
mod judge;
mod map;
mod recipe;
mod report;
mod tables;
mod write;

pub use author::{AuthorConfig, Authored, RecipeTargets, author_grasp, recipe_targets};
pub use judge::{
    CanonicalContact, JudgeConfig, Judgement, KeyContact, judge, judge_up_to, matched_share,
};
pub use map::{canonical_contacts, canonical_source_contacts};
pub use recipe::{Recipe, RecipeContact, load_recipe};
pub use report::{Candidates, Evaluation, Outcome, Transfer, evaluate};
pub use tables::{
    Table, selection, sensitivity, stages, table_one, table_three, table_two, transfers,
};
pub use write::{SENSITIVITY_RADII, generated, success, write_report};
