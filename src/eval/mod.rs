//! Evaluation against ground truth: source grasps authored from recipes and the paper's tables
//! (`warpgrasp author`, `warpgrasp eval`), both built on the functional judge
//! ([`crate::judge`]).
//!
//! Everything here needs dataset instances, whose meshes carry the canonical position and part
//! of every vertex (see [`crate::datasets`]).

mod author;
mod recipe;
mod report;
mod request;
mod sheet;
mod survey;
mod tables;
mod write;

pub use author::{AuthorConfig, Authored, RecipeTargets, author_grasp, recipe_targets};
pub use recipe::{ContactLink, Recipe, RecipeContact, load_recipe};
pub use report::{Candidates, Evaluation, Outcome, Transfer, evaluate};
pub use request::{EvalReport, EvalRequest};
pub use sheet::{grasp_sheet, load_object, write_sheets};
pub use survey::{Survey, Surveyed, recipe_toml, survey_recipe};
pub use tables::{
    Table, selection, sensitivity, stages, table_one, table_three, table_two, transfers,
};
pub use write::{SENSITIVITY_RADII, Sheets, generated, success, write_report};
