//! The evaluation of a database: one outcome per transfer (source grasp onto target) and
//! method, from the selected rows, and the paper's tables computed from them.
//!
//! A transfer succeeds when its selected grasp is valid (collision-free and FC) and the judge
//! finds it functional. Outcomes are re-judged from the stored per-contact errors, so any
//! radius can be evaluated without regenerating.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::judge::{JudgeConfig, matched_share};
use crate::output::{StoredRow, TransferPair};
use crate::replan::{Method, Stage, Status};

/// The outcome of one transfer by one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// A valid grasp was selected.
    pub valid: bool,
    /// The selected grasp is valid and functional.
    pub functional: bool,
    /// The replanning stage that produced the selected grasp.
    pub stage: Option<Stage>,
    /// Its epsilon over the source grasp's.
    pub epsilon_ratio: Option<f64>,
    /// The judge's share (at the report's radius).
    pub share: Option<f64>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
    /// Whether the selected grasp held in the physics validation (null where not simulated).
    pub sim_pass: Option<bool>,
    /// Whether it held under DexGraspBench's fixed load instead (null where not simulated).
    pub sim_pass_fixed: Option<bool>,
    /// On a target with part labels but no ground truth (a labelled scan): whether the selected
    /// valid grasp's key contacts lie on their parts. `None` elsewhere.
    pub keys_on_parts: Option<bool>,
    /// The valid candidates of the transfer by this method, and how many of them the judge
    /// finds functional: what any selection rule could have chosen from.
    pub candidates: Candidates,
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

/// The valid (collision-free, FC) candidates of one transfer by one method, and the functional
/// ones among them (judged at the report's radius; none where there is no ground truth).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Candidates {
    /// Valid candidates, over every variant and stage.
    pub valid: usize,
    /// Of those, the ones the judge finds functional.
    pub functional: usize,
    /// Of those, on a labelled scan, the ones whose key contacts lie on their parts.
    pub keys_on_parts: usize,
    /// Where the best of those ranks among the valid candidates under the selection's score
    /// (f_g; naive: the joint distance), ties in row order as the selection breaks them: 1
    /// when the selected grasp is functional. `None` when none is functional.
    pub functional_rank: Option<usize>,
    /// Of the valid candidates, the ones simulated in the physics test: every one under
    /// `validate = "fc"`, else at most `validate_limit`, best first, until one held.
    pub simulated: usize,
    /// Of those, the ones that held.
    pub holding: usize,
    /// Of those, the ones the judge also finds functional: with every valid candidate
    /// simulated, the most a selection rule could reach in functional grasps that hold.
    pub functional_holding: usize,
}

/// One source grasp onto one target, by both methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Transfer {
    /// The source grasp and target (serialised flat: category, source object and grasp,
    /// target).
    #[serde(flatten)]
    pub pair: TransferPair,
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
    /// Of them, `skipped` rows (early termination or `sample_share`: not computed).
    pub skipped: usize,
}

impl Evaluation {
    /// Whether some selected grasp was judged against ground truth; without any (scans with
    /// part labels at most) every functional count is 0 by construction.
    pub fn judged(&self) -> bool {
        self.transfers.iter().any(|t| {
            [&t.warped, &t.naive].iter().any(|o| o.as_ref().is_some_and(|o| o.share.is_some()))
        })
    }

    /// The categories, in the order of the paper's tables where they are the paper's, then the
    /// others alphabetically.
    pub fn categories(&self) -> Vec<String> {
        const PAPER: [&str; 4] = ["spray_bottle", "joystick", "shovel_handle", "drill"];
        let mut names: Vec<String> =
            self.transfers.iter().map(|t| t.pair.category.clone()).collect();
        names
            .sort_by_key(|c| (PAPER.iter().position(|p| p == c).unwrap_or(PAPER.len()), c.clone()));
        names.dedup();
        names
    }

    /// The transfers of `category` (all of them for `None`).
    pub fn of(&self, category: Option<&str>) -> impl Iterator<Item = &Transfer> {
        self.transfers.iter().filter(move |t| category.is_none_or(|c| t.pair.category == c))
    }
}

/// Judges every transfer of `rows` (a database read with `output::read_rows`).
pub fn evaluate(rows: &[StoredRow], judge: &JudgeConfig) -> Evaluation {
    // By (source grasp, target): the transfer's key without its method.
    let mut groups: BTreeMap<&TransferPair, Vec<&StoredRow>> = BTreeMap::new();
    for row in rows {
        groups.entry(&row.key.pair).or_default().push(row);
    }
    let transfers = groups
        .into_iter()
        .map(|(pair, rows)| {
            let method = |method: Method| -> Vec<&StoredRow> {
                rows.iter().copied().filter(|r| r.key.method == method).collect()
            };
            let (warped, naive) = (method(Method::Warped), method(Method::Naive));
            let mut variants: BTreeMap<u32, (f64, Option<f64>)> = BTreeMap::new();
            for r in &warped {
                let entry = variants.entry(r.variant).or_insert((0.0, r.warp_error));
                entry.0 += r.time_us as f64 * 1e-6;
            }
            Transfer {
                pair: pair.clone(),
                align_error: rows.iter().find_map(|r| r.align_error),
                warp_errors: variants.values().filter_map(|v| v.1).collect(),
                variant_seconds: variants.values().map(|v| v.0).collect(),
                warped: (!warped.is_empty()).then(|| outcome(&warped, judge)),
                naive: (!naive.is_empty()).then(|| outcome(&naive, judge)),
            }
        })
        .collect();
    let skipped = rows.iter().filter(|r| r.status == Status::Skipped).count();
    Evaluation { judge: *judge, transfers, rows: rows.len(), skipped }
}

/// The judge's verdict on a stored row at `judge`'s thresholds, from its stored errors; `None`
/// where the row was not judged (no ground truth, or no contacts to judge).
fn judged_functional(row: &StoredRow, judge: &JudgeConfig) -> Option<bool> {
    row.functional?;
    let keys = row.keys_ok.unwrap_or(false);
    Some(
        keys && matched_share(&row.judge_weights, &row.judge_errors, judge.radius)
            >= judge.min_share,
    )
}

/// The key-contact check of a row judged by part labels alone (no ground truth); `None` where
/// the row has a full verdict or none.
fn keys_only(row: &StoredRow) -> Option<bool> {
    if row.functional.is_some() { None } else { row.keys_ok }
}

fn outcome(rows: &[&StoredRow], judge: &JudgeConfig) -> Outcome {
    let valid: Vec<&StoredRow> = rows.iter().copied().filter(|r| r.status == Status::Ok).collect();
    // The valid candidates in the selection's order: lowest score first, ties to the earlier.
    let mut ranked: Vec<(usize, &StoredRow)> = valid.iter().copied().enumerate().collect();
    ranked.sort_by(|(i, a), (j, b)| {
        let score = |r: &StoredRow| r.f_g.unwrap_or(f64::INFINITY);
        score(a).total_cmp(&score(b)).then(i.cmp(j))
    });
    let is_functional = |r: &StoredRow| judged_functional(r, judge) == Some(true);
    let candidates = Candidates {
        valid: valid.len(),
        functional: valid.iter().filter(|r| is_functional(r)).count(),
        keys_on_parts: valid.iter().filter(|r| keys_only(r) == Some(true)).count(),
        functional_rank: ranked.iter().position(|(_, r)| is_functional(r)).map(|k| k + 1),
        simulated: valid.iter().filter(|r| r.sim_pass.is_some()).count(),
        holding: valid.iter().filter(|r| r.sim_pass == Some(true)).count(),
        functional_holding: valid
            .iter()
            .filter(|r| r.sim_pass == Some(true) && is_functional(r))
            .count(),
    };
    let Some(selected) = rows.iter().find(|r| r.selected && r.status == Status::Ok) else {
        let failure = match rows.iter().find(|r| r.status == Status::Failed) {
            Some(r) => format!("failed: {}", r.message.clone().unwrap_or_default()),
            None => {
                let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
                let selfish = match count(Status::SelfCollision) {
                    0 => String::new(),
                    n => format!("{n} self-colliding, "),
                };
                format!(
                    "no valid candidate ({} not FC, {selfish}{} collision unresolved, {} in all)",
                    count(Status::NotFc),
                    count(Status::CollisionUnresolved),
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
            sim_pass_fixed: None,
            keys_on_parts: None,
            candidates,
            judged: None,
        };
    };
    let keys = selected.keys_ok.unwrap_or(false);
    let judged = selected
        .functional
        .is_some()
        .then(|| (selected.judge_errors.clone(), selected.judge_weights.clone(), keys));
    let share = judged.as_ref().map(|(e, w, _)| matched_share(w, e, judge.radius));
    let functional = judged_functional(selected, judge) == Some(true);
    // Whether a better selection could have saved the transfer: the functional candidates
    // there were to choose from.
    let choice = match candidates.functional {
        0 => format!("none of the {} valid candidates is", candidates.valid),
        1 => format!("1 of the {} valid candidates is", candidates.valid),
        k => format!("{k} of the {} valid candidates are", candidates.valid),
    };
    let choice = match candidates.functional_rank {
        Some(rank) => {
            format!("{choice} functional, the best of them ranked {rank} by the selection")
        }
        None => format!("{choice} functional"),
    };
    let failure = match (share, functional) {
        (None, _) => Some(match keys_only(selected) {
            Some(true) => "not judged: no ground truth (key contacts on their parts)".to_string(),
            Some(false) => "not judged: no ground truth (a key contact off its part)".to_string(),
            None => "not judged: no ground truth".to_string(),
        }),
        (Some(_), true) => None,
        (Some(s), false) if !keys => {
            Some(format!("not functional: a key contact is off its part (share {s:.2}); {choice}"))
        }
        (Some(s), false) => Some(format!(
            "not functional: {:.0} % of the source contact weight within {:.0} mm; {choice}",
            100.0 * s,
            1e3 * judge.radius
        )),
    };
    Outcome {
        valid: true,
        functional,
        stage: Some(selected.stage),
        epsilon_ratio: match (selected.epsilon, selected.source_epsilon) {
            (Some(e), Some(s)) if s > 0.0 => Some(e / s),
            _ => None,
        },
        share,
        failure,
        sim_pass: selected.sim_pass,
        sim_pass_fixed: selected.sim_pass_fixed,
        keys_on_parts: keys_only(selected),
        candidates,
        judged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::tables::selection;
    use crate::output::TransferKey;

    /// A stored row of the drill transfer `drill_00/trigger` onto `drill_03` scored `f_g`, with
    /// two source contacts of weights 3 and 1 at the canonical distances `errors` (m).
    fn row(
        method: Method,
        status: Status,
        (selected, f_g): (bool, f64),
        errors: [f64; 2],
        keys_ok: bool,
    ) -> StoredRow {
        let pair = TransferPair {
            category: "drill".into(),
            source_object: "drill_00".into(),
            source_grasp: "trigger".into(),
            target_object: "drill_03".into(),
        };
        StoredRow {
            key: TransferKey { pair, method },
            variant: 0,
            stage: Stage::Sampling,
            sample: 0,
            approached: false,
            status,
            message: None,
            selected,
            fc: status == Status::Ok,
            epsilon: Some(0.01),
            f_g: Some(f_g),
            source_epsilon: Some(0.02),
            functional: Some(false),
            keys_ok: Some(keys_ok),
            judge_errors: errors.iter().map(|&e| Some(e)).collect(),
            judge_weights: vec![3.0, 1.0],
            align_error: None,
            warp_error: None,
            time_us: 1,
            sim_pass: None,
            sim_pass_fixed: None,
            hand_pose: [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            joints: Vec::new(),
            contact_links: Vec::new(),
            contact_points: Vec::new(),
            contact_normals: Vec::new(),
            warped_links: Vec::new(),
            warped_points: Vec::new(),
            warped_normals: Vec::new(),
        }
    }

    #[test]
    fn the_functional_candidates_a_selection_could_have_chosen_are_counted_among_valid_ones() {
        let (near, far) = (0.005, 0.030);
        let mut rows = vec![
            // Selected (the lowest f_g), valid, the heavy contact 30 mm off: share 1/4, not
            // functional.
            row(Method::Warped, Status::Ok, (true, 0.1), [far, near], true),
            // Valid and functional: the heavy contact matched (share 3/4), keys on their parts;
            // third by f_g.
            row(Method::Warped, Status::Ok, (false, 0.3), [near, far], true),
            // Valid, both contacts matched, but a key contact off its part; second by f_g.
            row(Method::Warped, Status::Ok, (false, 0.2), [near, near], false),
            // Would be functional, and scores best, but is not FC: not a candidate a selection
            // could choose.
            row(Method::Warped, Status::NotFc, (false, 0.0), [near, near], true),
            // The naive method: the selected grasp is the only valid one, and functional.
            row(Method::Naive, Status::Ok, (true, 0.5), [near, near], true),
            row(Method::Naive, Status::CollisionUnresolved, (false, 0.1), [near, near], true),
            // Skipped (never computed): counted as such, no candidate.
            row(Method::Warped, Status::Skipped, (false, 0.0), [near, near], true),
        ];
        // Simulated: the three valid warped ones (the functional one and the one with a key off
        // its part held, the selected one did not), the invalid one that would be functional
        // (held, but no candidate), the naive selected one (did not hold).
        for (i, held) in [(0, false), (1, true), (2, true), (3, true), (4, false)] {
            rows[i].sim_pass = Some(held);
        }
        let judge = JudgeConfig::default();
        let evaluation = evaluate(&rows, &judge);
        assert_eq!((evaluation.rows, evaluation.skipped), (7, 1));
        let [transfer] = &evaluation.transfers[..] else { panic!("one transfer") };
        let warped = transfer.warped.as_ref().unwrap();
        assert_eq!(
            warped.candidates,
            Candidates {
                valid: 3,
                functional: 1,
                functional_rank: Some(3),
                keys_on_parts: 0,
                simulated: 3,
                holding: 2,
                functional_holding: 1,
            }
        );
        assert!(!warped.functional);
        let failure = warped.failure.as_deref().unwrap();
        assert!(failure.contains("25 % of the source contact weight within 15 mm"), "{failure}");
        assert!(
            failure.ends_with("1 of the 3 valid candidates is functional, the best of them ranked 3 by the selection"),
            "{failure}"
        );
        let naive = transfer.naive.as_ref().unwrap();
        assert_eq!(
            naive.candidates,
            Candidates {
                valid: 1,
                functional: 1,
                functional_rank: Some(1),
                keys_on_parts: 0,
                simulated: 1,
                holding: 0,
                functional_holding: 0,
            }
        );
        assert!(naive.functional && naive.failure.is_none());

        // At a 4 mm radius nothing matches: no functional candidate left to choose.
        let strict = evaluate(&rows, &JudgeConfig { radius: 0.004, ..judge });
        let warped = strict.transfers[0].warped.as_ref().unwrap();
        assert_eq!(
            warped.candidates,
            Candidates {
                valid: 3,
                functional: 0,
                functional_rank: None,
                keys_on_parts: 0,
                simulated: 3,
                holding: 2,
                functional_holding: 0,
            }
        );
        assert!(
            warped
                .failure
                .as_deref()
                .unwrap()
                .ends_with("none of the 3 valid candidates is functional")
        );

        // The table: warped generated one but selected none; naive both.
        let table = selection(&evaluation);
        assert_eq!(table.header, ["method", "drill", "total"]);
        let cells: Vec<&str> = table.rows.iter().map(|r| r[2].as_str()).collect();
        // Then the simulated candidates: warped one functional and holding, naive none.
        assert_eq!(cells, ["1/1", "0/1", "1/1", "1/1", "1/1", "0/1"]);
    }
}
