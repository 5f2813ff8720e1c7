//! The paper's tables from an [`Evaluation`], as plain rows of cells: each table is rendered to
//! Markdown for `report.md` and to CSV beside it.

use super::report::{Evaluation, Outcome, Transfer};
use crate::replan::Stage;

/// A table: a title, a header row and body rows, all text.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file stem of its CSV (e.g. `table1`).
    pub name: &'static str,
    /// Its caption.
    pub title: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows of cells, as many as the header.
    pub rows: Vec<Vec<String>>,
}

fn fraction(k: usize, n: usize) -> String {
    format!("{k}/{n}")
}

fn columns(evaluation: &Evaluation) -> Vec<(String, Option<String>)> {
    let mut columns: Vec<(String, Option<String>)> =
        evaluation.categories().into_iter().map(|c| (c.clone(), Some(c))).collect();
    columns.push(("total".into(), None));
    columns
}

fn header(first: &str, evaluation: &Evaluation) -> Vec<String> {
    std::iter::once(first.to_string()).chain(columns(evaluation).into_iter().map(|c| c.0)).collect()
}

/// Picks one method's outcome of a transfer.
type Pick = fn(&Transfer) -> Option<&Outcome>;
/// A test on an outcome.
type Test = fn(&Outcome) -> bool;

fn warped(transfer: &Transfer) -> Option<&Outcome> {
    transfer.warped.as_ref()
}

fn naive(transfer: &Transfer) -> Option<&Outcome> {
    transfer.naive.as_ref()
}

/// A row of counts: `label`, then per category and in total the transfers whose `method`
/// outcome passes `test`, over all of them.
fn count_row(evaluation: &Evaluation, label: &str, method: Pick, test: Test) -> Vec<String> {
    let mut row = vec![label.to_string()];
    for (_, category) in columns(evaluation) {
        let transfers: Vec<&Transfer> = evaluation.of(category.as_deref()).collect();
        let k = transfers.iter().filter_map(|t| method(t)).filter(|o| test(o)).count();
        row.push(fraction(k, transfers.len()));
    }
    row
}

/// Table I: functional transfers (warped) per category and the stage that produced them.
pub fn table_one(evaluation: &Evaluation) -> Table {
    let columns = columns(evaluation);
    let rows = Stage::ALL
        .iter()
        .map(|&stage| {
            let mut row = vec![stage.name().to_string()];
            for (_, category) in &columns {
                let functional: Vec<&Transfer> = evaluation
                    .of(category.as_deref())
                    .filter(|t| t.warped.as_ref().is_some_and(|o| o.functional))
                    .collect();
                let k = functional
                    .iter()
                    .filter(|t| t.warped.as_ref().and_then(|o| o.stage) == Some(stage))
                    .count();
                row.push(fraction(k, functional.len()));
            }
            row
        })
        .collect();
    Table {
        name: "table1",
        title: "Table I: functional transferred grasps (warped) per category and the replanning \
                phase that produced the selected grasp"
            .into(),
        header: header("phase", evaluation),
        rows,
    }
}

/// Table II: mean ratio of epsilon of the functional transferred grasps to their source's.
pub fn table_two(evaluation: &Evaluation) -> Table {
    let columns = columns(evaluation);
    let row = |label: &str, method: Pick| {
        let mut row = vec![label.to_string()];
        for (_, category) in &columns {
            let ratios: Vec<f64> = evaluation
                .of(category.as_deref())
                .filter_map(method)
                .filter(|o| o.functional)
                .filter_map(|o| o.epsilon_ratio)
                .collect();
            row.push(if ratios.is_empty() {
                "-".into()
            } else {
                format!("{:.2}", ratios.iter().sum::<f64>() / ratios.len() as f64)
            });
        }
        row
    };
    Table {
        name: "table2",
        title: "Table II: mean ratio of the epsilon quality of functional transferred grasps to \
                their source grasp's"
            .into(),
        header: header("method", evaluation),
        rows: vec![row("with warps", warped), row("naive", naive)],
    }
}

/// Table III: success (valid and functional) with warps and with the naive method, and the
/// stable (valid) counts beside them.
pub fn table_three(evaluation: &Evaluation) -> Table {
    table_three_of(evaluation, true)
}

/// Table III's rows that need no judge (stable, holds in simulation): what a database without
/// ground truth can say.
pub fn table_three_unjudged(evaluation: &Evaluation) -> Table {
    table_three_of(evaluation, false)
}

fn table_three_of(evaluation: &Evaluation, judged: bool) -> Table {
    let holds: Test = |o| o.valid && o.sim_pass == Some(true);
    let holds_fixed: Test = |o| o.valid && o.sim_pass_fixed == Some(true);
    // Label, method, test, and whether the test needs the judge.
    let rows: [(&str, Pick, Test, bool); 9] = [
        ("with warps", warped, |o| o.functional, true),
        ("naive", naive, |o| o.functional, true),
        ("with warps, stable", warped, |o| o.valid, false),
        ("naive, stable", naive, |o| o.valid, false),
        ("with warps, holds in simulation", warped, holds, false),
        ("naive, holds in simulation", naive, holds, false),
        ("with warps, holds under a fixed 0.98 N", warped, holds_fixed, false),
        ("naive, holds under a fixed 0.98 N", naive, holds_fixed, false),
        (
            "with warps, functional and holds",
            warped,
            |o| o.functional && o.sim_pass == Some(true),
            true,
        ),
    ];
    Table {
        name: "table3",
        title: "Table III: stable and functional transfers with warps and with the naive method \
                (stable = collision-free force closure; holds = the selected grasp keeps the \
                object in the six-direction physics test under its own weight; under a fixed \
                0.98 N = under DexGraspBench's load, the weight of 0.1 kg)"
            .into(),
        header: header("method", evaluation),
        rows: rows
            .into_iter()
            .filter(|&(.., needs_judge)| judged || !needs_judge)
            .map(|(label, method, test, _)| count_row(evaluation, label, method, test))
            .collect(),
    }
}

/// Where functional transfers are lost: the transfers in which some valid candidate is
/// functional (what a perfect selection rule would reach) beside those whose selected grasp is
/// (the lowest selection score: f_g with warps, the joint distance naive), per method.
pub fn selection(evaluation: &Evaluation) -> Table {
    let row = |label, method, test| count_row(evaluation, label, method, test);
    let generated: Test = |o| o.candidates.functional > 0;
    let selected: Test = |o| o.functional;
    let holding: Test = |o| o.candidates.functional_holding > 0;
    Table {
        name: "selection",
        title: "Functional grasps generated and selected: transfers with at least one valid \
                (collision-free FC) candidate that the judge finds functional, the most any \
                selection rule could reach, and those whose selected grasp is functional; then \
                those with a simulated candidate that is functional and holds (the most any \
                selection rule could reach in such grasps where every valid candidate was \
                simulated, `validate = \"fc\"`)"
            .into(),
        header: header("method", evaluation),
        rows: vec![
            row("with warps, a functional candidate generated", warped, generated),
            row("with warps, selected functional", warped, selected),
            row("naive, a functional candidate generated", naive, generated),
            row("naive, selected functional", naive, selected),
            row("with warps, a simulated candidate functional and holding", warped, holding),
            row("naive, a simulated candidate functional and holding", naive, holding),
        ],
    }
}

/// On labelled scans (part labels, no ground truth): transfers whose selected grasp, or some
/// valid candidate, has every key contact on its part, per method. `None` when no transfer was
/// judged that way.
pub fn key_contacts(evaluation: &Evaluation) -> Option<Table> {
    let judged = |o: &Option<Outcome>| o.as_ref().is_some_and(|o| o.keys_on_parts.is_some());
    if !evaluation.transfers.iter().any(|t| judged(&t.warped) || judged(&t.naive)) {
        return None;
    }
    let row = |label, method, test| count_row(evaluation, label, method, test);
    let selected: Test = |o| o.keys_on_parts == Some(true);
    let generated: Test = |o| o.candidates.keys_on_parts > 0;
    let holds: Test = |o| o.keys_on_parts == Some(true) && o.sim_pass == Some(true);
    Some(Table {
        name: "keys",
        title: "Key contacts on their parts (targets with part labels and no ground truth: the \
                judge checks only that each key contact of the source grasp, such as the index \
                fingertip on the trigger, lies on its part)"
            .into(),
        header: header("method", evaluation),
        rows: vec![
            row("with warps, selected grasp", warped, selected),
            row("naive, selected grasp", naive, selected),
            row("with warps, some valid candidate", warped, generated),
            row("naive, some valid candidate", naive, generated),
            row("with warps, selected, keys on parts and holds", warped, holds),
            row("naive, selected, keys on parts and holds", naive, holds),
        ],
    })
}

/// Success rates with the judge's radius varied.
pub fn sensitivity(evaluation: &Evaluation, radii: &[f64]) -> Table {
    let min_share = evaluation.judge.min_share;
    let n = evaluation.transfers.len();
    let rows = radii
        .iter()
        .map(|&radius| {
            let count = |pick: Pick| {
                evaluation
                    .transfers
                    .iter()
                    .filter(|t| pick(t).is_some_and(|o| o.functional_at(radius, min_share)))
                    .count()
            };
            vec![
                format!("{:.0}", radius * 1e3),
                fraction(count(warped), n),
                fraction(count(naive), n),
            ]
        })
        .collect();
    Table {
        name: "sensitivity",
        title: format!(
            "Judge sensitivity: functional transfers for other match radii (share >= {min_share})"
        ),
        header: vec!["radius (mm)".into(), "with warps".into(), "naive".into()],
        rows,
    }
}

fn quantile(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let index = ((values.len() - 1) as f64 * q).round() as usize;
    Some(values[index])
}

fn millimetres(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{:.1}", v * 1e3))
}

/// Per-stage errors against the ground truth and the work per transfer, per category.
pub fn stages(evaluation: &Evaluation) -> Table {
    let rows = columns(evaluation)
        .into_iter()
        .map(|(name, category)| {
            let transfers: Vec<&Transfer> = evaluation.of(category.as_deref()).collect();
            let mut align: Vec<f64> = transfers.iter().filter_map(|t| t.align_error).collect();
            let mut warp: Vec<f64> =
                transfers.iter().flat_map(|t| t.warp_errors.iter().copied()).collect();
            let mut variants: Vec<f64> =
                transfers.iter().map(|t| t.variant_seconds.len() as f64).collect();
            let seconds: Vec<f64> =
                transfers.iter().flat_map(|t| t.variant_seconds.iter().copied()).collect();
            let mean_seconds = if seconds.is_empty() {
                "-".into()
            } else {
                format!("{:.2}", seconds.iter().sum::<f64>() / seconds.len() as f64)
            };
            vec![
                name,
                millimetres(quantile(&mut align, 0.5)),
                millimetres(quantile(&mut align, 0.9)),
                millimetres(quantile(&mut warp, 0.5)),
                millimetres(quantile(&mut warp, 0.9)),
                format!(
                    "{:.0}-{:.0}",
                    variants.iter().copied().fold(f64::INFINITY, f64::min).min(1e9),
                    quantile(&mut variants, 1.0).unwrap_or(0.0)
                ),
                mean_seconds,
            ]
        })
        .collect();
    Table {
        name: "stages",
        title: "Per stage: alignment and warp errors against the ground truth (mm), replanned \
                variants per transfer, candidate time per variant (s, one core)"
            .into(),
        header: [
            "category",
            "align median",
            "align p90",
            "warp median",
            "warp p90",
            "variants",
            "s per variant",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// Every transfer by each method with its outcome and, where it failed, why.
pub fn transfers(evaluation: &Evaluation) -> Table {
    transfers_where(evaluation, |_| true)
}

/// [`transfers`]' table of the outcomes `keep` keeps (a transfer's warped and naive outcomes
/// are a row each).
pub fn transfers_where(evaluation: &Evaluation, keep: impl Fn(&Outcome) -> bool) -> Table {
    let mut rows = Vec::new();
    for t in &evaluation.transfers {
        for (method, outcome) in [("warped", &t.warped), ("naive", &t.naive)] {
            let Some(o) = outcome.as_ref().filter(|o| keep(o)) else { continue };
            rows.push(vec![
                t.pair.category.clone(),
                format!("{}/{}", t.pair.source_object, t.pair.source_grasp),
                t.pair.target_object.clone(),
                method.to_string(),
                if o.functional { "yes" } else { "no" }.to_string(),
                o.stage.map_or("-", Stage::name).into(),
                o.share.map_or("-".into(), |s| format!("{s:.2}")),
                o.epsilon_ratio.map_or("-".into(), |r| format!("{r:.2}")),
                fraction(o.candidates.functional, o.candidates.valid),
                o.candidates.functional_rank.map_or("-".into(), |r| r.to_string()),
                o.failure.clone().unwrap_or_default(),
            ]);
        }
    }
    Table {
        name: "transfers",
        title: "Every transfer: outcome, producing phase, judge share, epsilon ratio, functional \
                of valid candidates and the best one's rank by the selection score, failure"
            .into(),
        header: [
            "category",
            "source",
            "target",
            "method",
            "success",
            "phase",
            "share",
            "eps ratio",
            "functional candidates",
            "functional rank",
            "failure",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

impl Table {
    /// The table as GitHub Markdown, with its caption in bold above.
    pub fn markdown(&self) -> String {
        let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
        let mut out = format!("**{}**\n\n", self.title);
        out += &line(&self.header);
        out += &line(&vec!["---".to_string(); self.header.len()]);
        for row in &self.rows {
            out += &line(row);
        }
        out
    }

    /// The table as CSV (RFC 4180 quoting where a cell needs it).
    pub fn csv(&self) -> String {
        let quote = |cell: &String| {
            if cell.contains([',', '"', '\n']) {
                format!("\"{}\"", cell.replace('"', "\"\""))
            } else {
                cell.clone()
            }
        };
        let line = |cells: &[String]| cells.iter().map(quote).collect::<Vec<_>>().join(",") + "\n";
        std::iter::once(&self.header).chain(&self.rows).map(|r| line(r)).collect()
    }
}
