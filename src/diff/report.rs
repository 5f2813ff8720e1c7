//! What [`diff`](super::diff) finds between an OLD and a NEW database: per category and method,
//! side by side, the counts of candidates, valid candidates and selected grasps, the selected
//! grasps that changed, the label flips of the selected grasps, success and hold rates and the
//! time per candidate; the objects, grasps and transfers only one database holds. A
//! [`DiffReport`] prints as the human table (`Display`) or as JSON (`Serialize`).

use std::fmt::{self, Display, Formatter};
use std::path::PathBuf;

use serde::Serialize;

use crate::output::{StoredRow, TransferKey};
use crate::replan::Method;

/// A value of the OLD database and of the NEW one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Side<T> {
    /// In the OLD database.
    pub old: T,
    /// In the NEW database.
    pub new: T,
}

/// A yes-or-no column of a selected grasp whose flips the diff lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// `fc`: force closure.
    Fc,
    /// `sim_pass`: the grasp held in the physics test (null where not simulated).
    SimPass,
    /// `functional`: the judge's verdict (null without ground truth).
    Functional,
    /// `keys_ok`: the key contacts on their parts (null without part labels).
    KeysOk,
}

impl Label {
    /// Every label, in the table's order.
    pub const ALL: [Label; 4] = [Label::Fc, Label::SimPass, Label::Functional, Label::KeysOk];

    /// The column's name.
    pub fn name(self) -> &'static str {
        match self {
            Label::Fc => "fc",
            Label::SimPass => "sim_pass",
            Label::Functional => "functional",
            Label::KeysOk => "keys_ok",
        }
    }

    /// The label's value in `row`.
    pub fn of(self, row: &StoredRow) -> Option<bool> {
        match self {
            Label::Fc => Some(row.fc),
            Label::SimPass => row.sim_pass,
            Label::Functional => row.functional,
            Label::KeysOk => row.keys_ok,
        }
    }
}

/// A transfer both databases hold whose selected grasp has another value of a label: the
/// selected row's value in each, `None` where the column is null or nothing is selected.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Flip {
    /// The transfer.
    pub key: TransferKey,
    /// The label.
    pub label: Label,
    /// Its value in OLD's selected grasp.
    pub old: Option<bool>,
    /// Its value in NEW's selected grasp.
    pub new: Option<bool>,
}

/// One label of the selected grasps of a group.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LabelChange {
    /// The label.
    pub label: Label,
    /// Transfers whose selected grasp has the label true, in each database (every transfer of
    /// the group, also those only one holds).
    pub selected: Side<usize>,
    /// Transfers both hold whose selected grasp has it true in OLD and not in NEW (false, null
    /// or nothing selected).
    pub lost: usize,
    /// Transfers both hold whose selected grasp has it true in NEW and not in OLD.
    pub gained: usize,
    /// Every transfer both hold whose value differs (also false against null), in key order.
    pub flips: Vec<Flip>,
}

/// One category and method of the two databases, side by side. `category` `None`: every
/// category; `method` `None`: both methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupDiff {
    /// The category (`None`: all of them).
    pub category: Option<String>,
    /// The method (`None`: both).
    pub method: Option<Method>,
    /// Transfers (source grasp onto target by the method).
    pub transfers: Side<usize>,
    /// Transfers both databases hold.
    pub common: usize,
    /// Transfers that failed (a `failed` row).
    pub failed: Side<usize>,
    /// Candidate rows (every status but `skipped` and `failed`).
    pub candidates: Side<usize>,
    /// Valid candidates (status `ok`).
    pub valid: Side<usize>,
    /// Transfers with a selected grasp.
    pub selected: Side<usize>,
    /// Transfers both hold whose selected grasp changed: another row (variant, stage, sample),
    /// another hand pose or joints, or a selected grasp in one database only.
    pub changed: usize,
    /// The labels of the selected grasps, in [`Label::ALL`] order.
    pub labels: Vec<LabelChange>,
    /// Transfers whose selected grasp is functional over the transfers (`None` where no
    /// selected grasp has a verdict: no ground truth).
    pub success_rate: Side<Option<f64>>,
    /// Transfers whose selected grasp held in the physics test over the transfers (`None` where
    /// no selected grasp was simulated).
    pub hold_rate: Side<Option<f64>>,
    /// Mean time per candidate row of every transfer (microseconds; `None` without
    /// candidates).
    pub time_per_candidate_us: Side<Option<f64>>,
    /// NEW's time per candidate over OLD's, over the transfers both hold, so that objects
    /// added or dropped do not count as a speed change (`None` where either has no time).
    pub time_ratio: Option<f64>,
}

impl GroupDiff {
    /// The change of `label`.
    pub fn label(&self, label: Label) -> &LabelChange {
        self.labels.iter().find(|l| l.label == label).expect("every label is counted")
    }
}

/// What only one database holds.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct OnlyIn {
    /// Objects (source or target), as `category/name`.
    pub objects: Vec<String>,
    /// Source grasps, as `category/source_object/source_grasp`.
    pub grasps: Vec<String>,
    /// Transfers, in key order.
    pub transfers: Vec<TransferKey>,
}

impl OnlyIn {
    /// Whether it holds nothing.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty() && self.grasps.is_empty() && self.transfers.is_empty()
    }
}

/// The rows of the two databases, matched by their ids (transfer key, variant, stage, sample).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct RowCounts {
    /// Rows in OLD.
    pub old: usize,
    /// Rows in NEW.
    pub new: usize,
    /// Ids both hold.
    pub matched: usize,
    /// Of the matched rows, those with another status.
    pub status_changed: usize,
}

/// What changed from an OLD database to a NEW one (see the module's docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiffReport {
    /// The OLD database's path (empty where the rows were given).
    pub old: PathBuf,
    /// The NEW database's path.
    pub new: PathBuf,
    /// The rows, matched by their ids.
    pub rows: RowCounts,
    /// Per category (in name order) per method (warped, naive); then every category per
    /// method; last, everything ([`DiffReport::overall`]).
    pub groups: Vec<GroupDiff>,
    /// What only OLD holds (`old`) and only NEW (`new`).
    pub only: Side<OnlyIn>,
}

impl DiffReport {
    /// Every category and both methods together.
    pub fn overall(&self) -> &GroupDiff {
        self.groups.last().expect("the overall group is always there")
    }

    /// Whether nothing the report counts changed: the same transfers, no selected grasp
    /// changed, no flip, every count equal, no row's status changed. Times are not compared.
    pub fn unchanged(&self) -> bool {
        let all = self.overall();
        let same = |s: &Side<usize>| s.old == s.new;
        self.only.old.is_empty()
            && self.only.new.is_empty()
            && self.rows.old == self.rows.new
            && self.rows.matched == self.rows.old
            && self.rows.status_changed == 0
            && all.changed == 0
            && [&all.transfers, &all.failed, &all.candidates, &all.valid, &all.selected]
                .into_iter()
                .all(same)
            && all.labels.iter().all(|l| l.flips.is_empty() && same(&l.selected))
    }

    /// Every flip of every group of one category and method, in group order.
    pub fn flips(&self) -> impl Iterator<Item = &Flip> {
        self.groups
            .iter()
            .filter(|g| g.category.is_some() && g.method.is_some())
            .flat_map(|g| g.labels.iter().flat_map(|l| &l.flips))
    }
}

/// How many flips and transfers the human table lists before it says how many more there are.
const LISTED: usize = 40;

fn count(side: &Side<usize>) -> String {
    if side.old == side.new {
        side.old.to_string()
    } else {
        format!("{} -> {}", side.old, side.new)
    }
}

fn rate(side: &Side<Option<f64>>) -> String {
    let one = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{:.1} %", 100.0 * r));
    let (old, new) = (one(side.old), one(side.new));
    if old == new { old } else { format!("{old} -> {new}") }
}

fn label(change: &LabelChange) -> String {
    let mut cell = count(&change.selected);
    if !change.flips.is_empty() {
        cell += &format!(" (-{} +{})", change.lost, change.gained);
    }
    cell
}

fn time(group: &GroupDiff) -> String {
    let one = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.0}"));
    let side = &group.time_per_candidate_us;
    match group.time_ratio {
        Some(ratio) => format!("{} -> {} (x{ratio:.2})", one(side.old), one(side.new)),
        None => format!("{} -> {}", one(side.old), one(side.new)),
    }
}

fn value(v: Option<bool>) -> &'static str {
    match v {
        Some(true) => "true",
        Some(false) => "false",
        None => "none",
    }
}

/// Rows of cells as a table with aligned columns, two spaces apart.
fn aligned(f: &mut Formatter<'_>, rows: &[Vec<String>]) -> fmt::Result {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|c| rows.iter().filter_map(|r| r.get(c)).map(|s| s.chars().count()).max().unwrap_or(0))
        .collect();
    for row in rows {
        let cells: Vec<String> =
            row.iter().zip(&widths).map(|(cell, &w)| format!("{cell:<w$}")).collect();
        writeln!(f, "  {}", cells.join("  ").trim_end())?;
    }
    Ok(())
}

fn only_in(f: &mut Formatter<'_>, which: &str, only: &OnlyIn) -> fmt::Result {
    if only.is_empty() {
        return Ok(());
    }
    let list = |items: &[String]| {
        if items.is_empty() { String::new() } else { format!(": {}", items.join(", ")) }
    };
    writeln!(f, "only in {which}:")?;
    writeln!(f, "  objects ({}){}", only.objects.len(), list(&only.objects))?;
    writeln!(f, "  grasps ({}){}", only.grasps.len(), list(&only.grasps))?;
    writeln!(f, "  transfers ({})", only.transfers.len())?;
    for key in only.transfers.iter().take(LISTED) {
        writeln!(f, "    {key}")?;
    }
    if only.transfers.len() > LISTED {
        writeln!(f, "    ... and {} more (--json lists them all)", only.transfers.len() - LISTED)?;
    }
    Ok(())
}

impl Display for DiffReport {
    /// The human table: the rows, one line per group (cells `OLD -> NEW` where they differ),
    /// the flips, what only one database holds.
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let rows = &self.rows;
        writeln!(f, "OLD {} ({} rows)", self.old.display(), rows.old)?;
        writeln!(f, "NEW {} ({} rows)", self.new.display(), rows.new)?;
        writeln!(
            f,
            "rows by their ids: {} in both, {} only in OLD, {} only in NEW; {} of those in both \
             changed status",
            rows.matched,
            rows.old - rows.matched,
            rows.new - rows.matched,
            rows.status_changed
        )?;
        writeln!(
            f,
            "per category and method (OLD -> NEW where they differ; labels: transfers whose \
             selected grasp has it, (-lost +gained) where some flipped; time: us per candidate, \
             the ratio over the transfers both hold):"
        )?;
        let mut table = vec![
            [
                "category",
                "method",
                "transfers",
                "failed",
                "candidates",
                "valid",
                "selected",
                "changed",
                "fc",
                "sim_pass",
                "functional",
                "keys_ok",
                "success",
                "hold",
                "time",
            ]
            .map(String::from)
            .to_vec(),
        ];
        for group in &self.groups {
            let mut row = vec![
                group.category.clone().unwrap_or_else(|| "(all)".into()),
                group.method.map_or("(both)", Method::name).to_string(),
                count(&group.transfers),
                count(&group.failed),
                count(&group.candidates),
                count(&group.valid),
                count(&group.selected),
                group.changed.to_string(),
            ];
            row.extend(Label::ALL.iter().map(|&l| label(group.label(l))));
            row.extend([rate(&group.success_rate), rate(&group.hold_rate), time(group)]);
            table.push(row);
        }
        aligned(f, &table)?;
        let flips: Vec<&Flip> = self.flips().collect();
        writeln!(f, "label flips of the selected grasps: {}", flips.len())?;
        for flip in flips.iter().take(LISTED) {
            writeln!(
                f,
                "  {:<10}  {}: {} -> {}",
                flip.label.name(),
                flip.key,
                value(flip.old),
                value(flip.new)
            )?;
        }
        if flips.len() > LISTED {
            writeln!(f, "  ... and {} more (--json lists them all)", flips.len() - LISTED)?;
        }
        only_in(f, "OLD", &self.only.old)?;
        only_in(f, "NEW", &self.only.new)?;
        if self.unchanged() {
            writeln!(f, "no change")?;
        }
        Ok(())
    }
}
