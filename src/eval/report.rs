//! The evaluation of a database: one outcome per transfer (source grasp onto target) and
//! method, from the selected rows, and the paper's tables computed from them.
//!
//! A transfer succeeds when its selected grasp is valid (collision-free and FC) and the judge
//! finds it functional. Outcomes are re-judged from the stored per-contact errors, so any
//! radius can be evaluated without regenerating.

use std::collections::BTreeMap;

use serde::Serialize;

use super::judge::{JudgeConfig, matched_share};
use crate::output::StoredRow;

/// The outcome of one transfer by one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// A valid grasp was selected.
    pub valid: bool,
    /// The selected grasp is valid and functional.
    pub functional: bool,
    /// The replanning stage that produced the selected grasp.
    pub stage: Option<String>,
    /// Its epsilon over the source grasp's.
    pub epsilon_ratio: Option<f64>,
    /// The judge's share (at the report's radius).
    pub share: Option<f64>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
    /// Whether the selected grasp held in the physics validation (null where not simulated).
    pub sim_pass: Option<bool>,
    /// Stored judge inputs of the selected grasp: errors, weights and key check.
    #[serde(skip)]
    judged: Option<(Vec<Option<f64>>, Vec<f64>, bool)>,
}

impl Outcome {
    /// Whether the selected grasp is valid and functional when judged at `radius` (m).
    pub fn functional_at(&self, radius: f64, min_share: f64) -> bool {
        self.valid
            && self.judged.as_ref().is_some_and(|(errors, weights, keys)| {
                *keys && matched_share(weights, errors, radius) >= min_share
            })
    }
}

/// One source grasp onto one target, by both methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Transfer {
    /// The category.
    pub category: String,
    /// The source object.
    pub source_object: String,
    /// The source grasp.
    pub source_grasp: String,
    /// The target object.
    pub target_object: String,
    /// With warped contacts.
    pub warped: Option<Outcome>,
    /// The naive baseline.
    pub naive: Option<Outcome>,
    /// The alignment's mean ground-truth error (m).
    pub align_error: Option<f64>,
    /// The mean ground-truth error of each replanned variant's warped contacts (m).
    pub warp_errors: Vec<f64>,
    /// Candidate time per replanned variant (s), reach optimisation excluded.
    pub variant_seconds: Vec<f64>,
}

/// Every transfer of a database, judged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The judge used.
    pub judge: JudgeConfig,
    /// The transfers, in id order.
    pub transfers: Vec<Transfer>,
    /// Rows read.
    pub rows: usize,
}

impl Evaluation {
    /// The categories, in the order of the paper's tables where they are the paper's, then the
    /// others alphabetically.
    pub fn categories(&self) -> Vec<String> {
        const PAPER: [&str; 4] = ["spray_bottle", "joystick", "shovel_handle", "drill"];
        let mut names: Vec<String> = self.transfers.iter().map(|t| t.category.clone()).collect();
        names
            .sort_by_key(|c| (PAPER.iter().position(|p| p == c).unwrap_or(PAPER.len()), c.clone()));
        names.dedup();
        names
    }

    /// The transfers of `category` (all of them for `None`).
    pub fn of(&self, category: Option<&str>) -> impl Iterator<Item = &Transfer> {
        self.transfers.iter().filter(move |t| category.is_none_or(|c| t.category == c))
    }
}

/// Judges every transfer of `rows` (a database read with `output::read_rows`).
pub fn evaluate(rows: &[StoredRow], judge: &JudgeConfig) -> Evaluation {
    type Key = (String, String, String, String);
    let mut groups: BTreeMap<Key, Vec<&StoredRow>> = BTreeMap::new();
    for row in rows {
        let key = (
            row.category.clone(),
            row.source_object.clone(),
            row.source_grasp.clone(),
            row.target_object.clone(),
        );
        groups.entry(key).or_default().push(row);
    }
    let transfers = groups
        .into_iter()
        .map(|((category, source_object, source_grasp, target_object), rows)| {
            let method = |name: &str| -> Vec<&StoredRow> {
                rows.iter().copied().filter(|r| r.method == name).collect()
            };
            let (warped, naive) = (method("warped"), method("naive"));
            let mut variants: BTreeMap<u32, (f64, Option<f64>)> = BTreeMap::new();
            for r in &warped {
                let entry = variants.entry(r.variant).or_insert((0.0, r.warp_error));
                entry.0 += r.time_us as f64 * 1e-6;
            }
            Transfer {
                category,
                source_object,
                source_grasp,
                target_object,
                align_error: rows.iter().find_map(|r| r.align_error),
                warp_errors: variants.values().filter_map(|v| v.1).collect(),
                variant_seconds: variants.values().map(|v| v.0).collect(),
                warped: (!warped.is_empty()).then(|| outcome(&warped, judge)),
                naive: (!naive.is_empty()).then(|| outcome(&naive, judge)),
            }
        })
        .collect();
    Evaluation { judge: *judge, transfers, rows: rows.len() }
}

fn outcome(rows: &[&StoredRow], judge: &JudgeConfig) -> Outcome {
    let Some(selected) = rows.iter().find(|r| r.selected && r.status == "ok") else {
        let failure = match rows.iter().find(|r| r.status == "failed") {
            Some(r) => format!("failed: {}", r.message.clone().unwrap_or_default()),
            None => {
                let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
                format!(
                    "no valid candidate ({} not FC, {} collision unresolved, {} in all)",
                    count("not_fc"),
                    count("collision_unresolved"),
                    rows.len()
                )
            }
        };
        return Outcome {
            valid: false,
            functional: false,
            stage: None,
            epsilon_ratio: None,
            share: None,
            failure: Some(failure),
            sim_pass: None,
            judged: None,
        };
    };
    let keys = selected.keys_ok.unwrap_or(false);
    let judged = selected
        .functional
        .is_some()
        .then(|| (selected.judge_errors.clone(), selected.judge_weights.clone(), keys));
    let share = judged.as_ref().map(|(e, w, _)| matched_share(w, e, judge.radius));
    let functional = share.is_some_and(|s| keys && s >= judge.min_share);
    let failure = match (share, functional) {
        (None, _) => Some("not judged: no ground truth".to_string()),
        (Some(_), true) => None,
        (Some(s), false) if !keys => {
            Some(format!("not functional: a key contact is off its part (share {s:.2})"))
        }
        (Some(s), false) => Some(format!(
            "not functional: {:.0} % of the source contact weight within {:.0} mm",
            100.0 * s,
            1e3 * judge.radius
        )),
    };
    Outcome {
        valid: true,
        functional,
        stage: Some(selected.stage.clone()),
        epsilon_ratio: match (selected.epsilon, selected.source_epsilon) {
            (Some(e), Some(s)) if s > 0.0 => Some(e / s),
            _ => None,
        },
        share,
        failure,
        sim_pass: selected.sim_pass,
        judged,
    }
}
