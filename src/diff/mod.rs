//! What changed between two databases (`warpgrasp diff OLD NEW`), for nightly runs that must
//! say what a new version, seed or object set did: [`diff`] matches rows by their ids and
//! transfers by their keys, and reports per category and method, side by side, the candidates,
//! valid candidates and selected grasps, the selected grasps that changed, the label flips of the
//! selected grasps (`fc`, `sim_pass`, `functional`, `keys_ok`), success and hold rates and the
//! time per candidate, and what only one database holds ([`DiffReport`]); [`Threshold`]s on it
//! decide whether a nightly job fails; [`compare_exact`] checks that every column but the run
//! time is equal.

mod compare;
mod exact;
mod report;
mod threshold;

pub use compare::{diff, diff_databases};
pub use exact::{Difference, ExactReport, RUN_TIME_COLUMN, compare_exact};
pub use report::{DiffReport, Flip, GroupDiff, Label, LabelChange, OnlyIn, RowCounts, Side};
pub use threshold::{Check, Measure, Threshold, ThresholdError};
