//! The comparison of two databases: rows matched by their ids, transfers by their keys, each
//! transfer's counts and selected grasp gathered once per database, then summed per category
//! and method into a [`DiffReport`].

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use super::report::{DiffReport, Flip, GroupDiff, Label, LabelChange, OnlyIn, RowCounts, Side};
use crate::error::Result;
use crate::output::{RowIds, StoredRow, TransferKey, read_rows};
use crate::replan::{Method, Stage, Status};

/// Compares the databases at `old` and `new` (part files or output folders).
pub fn diff_databases(old: &Path, new: &Path) -> Result<DiffReport> {
    let (old_rows, new_rows) = (read_rows(old)?, read_rows(new)?);
    let mut report = diff(&old_rows, &new_rows);
    (report.old, report.new) = (old.into(), new.into());
    Ok(report)
}

/// Compares the rows of an OLD database with those of a NEW one (see [`DiffReport`]).
pub fn diff(old: &[StoredRow], new: &[StoredRow]) -> DiffReport {
    let (old_transfers, new_transfers) = (transfers(old), transfers(new));
    let mut groups: BTreeMap<GroupKey, Side<Tally>> = BTreeMap::new();
    for (side, transfers) in [(Which::Old, &old_transfers), (Which::New, &new_transfers)] {
        for (key, transfer) in transfers {
            for group in group_keys(key) {
                let tally = groups.entry(group).or_default();
                let tally = match side {
                    Which::Old => &mut tally.old,
                    Which::New => &mut tally.new,
                };
                tally.add(transfer);
            }
        }
    }
    let mut changes: BTreeMap<GroupKey, Changes> = BTreeMap::new();
    for (key, old_transfer) in &old_transfers {
        let Some(new_transfer) = new_transfers.get(key) else { continue };
        for group in group_keys(key) {
            changes.entry(group).or_default().add(key, old_transfer, new_transfer);
        }
    }
    // Groups of one category first (categories in name order, warped before naive), then the
    // totals per method, then everything.
    let mut keys: Vec<GroupKey> = groups.keys().cloned().collect();
    keys.sort_by_key(|(category, method)| {
        (category.is_none(), category.clone(), method.is_none(), *method == Some(Method::Naive))
    });
    if !keys.contains(&(None, None)) {
        keys.push((None, None));
    }
    let groups = keys
        .into_iter()
        .map(|key| {
            let tally = groups.remove(&key).unwrap_or_default();
            let change = changes.remove(&key).unwrap_or_default();
            group_diff(key, tally, change)
        })
        .collect();
    DiffReport {
        old: Default::default(),
        new: Default::default(),
        rows: row_counts(old, new),
        groups,
        only: Side {
            old: only_in(&old_transfers, &new_transfers),
            new: only_in(&new_transfers, &old_transfers),
        },
    }
}

#[derive(Clone, Copy)]
enum Which {
    Old,
    New,
}

/// (category, method); `None` for all of them.
type GroupKey = (Option<String>, Option<Method>);

/// The groups a transfer counts in: its category and method, its method, everything.
fn group_keys(key: &TransferKey) -> [GroupKey; 3] {
    [(Some(key.pair.category.clone()), Some(key.method)), (None, Some(key.method)), (None, None)]
}

/// A transfer's selected grasp: its row's ids, pose, joints and labels.
#[derive(Debug, Clone, PartialEq)]
struct Selected {
    id: (u32, Stage, u32, bool),
    pose: Vec<u64>,
    joints: Vec<u64>,
    labels: [Option<bool>; 4],
}

/// What one database holds of one transfer.
#[derive(Debug, Clone, Default)]
struct Transfer {
    failed: bool,
    candidates: usize,
    valid: usize,
    time_us: u64,
    selected: Option<Selected>,
}

impl Transfer {
    fn label(&self, label: Label) -> Option<bool> {
        let index = Label::ALL.iter().position(|&l| l == label).expect("a label");
        self.selected.as_ref().and_then(|s| s.labels[index])
    }
}

/// Every transfer of a database by its key. A transfer with more than one selected row (not
/// one warpgrasp writes) keeps the first.
fn transfers(rows: &[StoredRow]) -> BTreeMap<TransferKey, Transfer> {
    let mut transfers: BTreeMap<TransferKey, Transfer> = BTreeMap::new();
    for row in rows {
        let transfer = transfers.entry(row.key.clone()).or_default();
        match row.status {
            Status::Failed => transfer.failed = true,
            // Neither is a computed candidate: skipped by an early stop, or the approach twin
            // of a pose whose hand could not approach.
            Status::Skipped | Status::NoApproach => {}
            status => {
                transfer.candidates += 1;
                transfer.valid += usize::from(status == Status::Ok);
                transfer.time_us += u64::from(row.time_us);
            }
        }
        if row.selected && transfer.selected.is_none() {
            let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect();
            transfer.selected = Some(Selected {
                id: (row.variant, row.stage, row.sample, row.approached),
                pose: bits(&row.hand_pose),
                joints: bits(&row.joints),
                labels: Label::ALL.map(|l| l.of(row)),
            });
        }
    }
    transfers
}

/// Whether both transfers selected the same grasp (row, pose and joints), or neither any.
fn same_grasp(old: &Transfer, new: &Transfer) -> bool {
    match (&old.selected, &new.selected) {
        (Some(a), Some(b)) => a.id == b.id && a.pose == b.pose && a.joints == b.joints,
        (None, None) => true,
        _ => false,
    }
}

/// The sums of one group in one database.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    transfers: usize,
    failed: usize,
    candidates: usize,
    valid: usize,
    time_us: u64,
    selected: usize,
    /// Per label: selected grasps with it true, and with it not null.
    labels: [(usize, usize); 4],
}

impl Tally {
    fn add(&mut self, transfer: &Transfer) {
        self.transfers += 1;
        self.failed += usize::from(transfer.failed);
        self.candidates += transfer.candidates;
        self.valid += transfer.valid;
        self.time_us += transfer.time_us;
        self.selected += usize::from(transfer.selected.is_some());
        for (k, &label) in Label::ALL.iter().enumerate() {
            let value = transfer.label(label);
            self.labels[k].0 += usize::from(value == Some(true));
            self.labels[k].1 += usize::from(value.is_some());
        }
    }

    /// Transfers whose selected grasp has `label` true over the transfers; `None` where no
    /// selected grasp has a value.
    fn rate(&self, label: Label) -> Option<f64> {
        let (yes, known) = self.labels[Label::ALL.iter().position(|&l| l == label)?];
        (known > 0 && self.transfers > 0).then(|| yes as f64 / self.transfers as f64)
    }

    fn time_per_candidate(&self) -> Option<f64> {
        (self.candidates > 0).then(|| self.time_us as f64 / self.candidates as f64)
    }
}

/// What changed in one group's transfers that both databases hold.
#[derive(Debug, Clone, Default)]
struct Changes {
    common: usize,
    changed: usize,
    /// The candidates and their time of these transfers, in each database.
    time: Side<(usize, u64)>,
    /// Per label: lost, gained, flips.
    labels: [(usize, usize, Vec<Flip>); 4],
}

impl Changes {
    fn add(&mut self, key: &TransferKey, old: &Transfer, new: &Transfer) {
        self.common += 1;
        self.time.old.0 += old.candidates;
        self.time.old.1 += old.time_us;
        self.time.new.0 += new.candidates;
        self.time.new.1 += new.time_us;
        self.changed += usize::from(!same_grasp(old, new));
        for (k, &label) in Label::ALL.iter().enumerate() {
            let (was, is) = (old.label(label), new.label(label));
            let (lost, gained, flips) = &mut self.labels[k];
            *lost += usize::from(was == Some(true) && is != Some(true));
            *gained += usize::from(is == Some(true) && was != Some(true));
            if was != is {
                flips.push(Flip { key: key.clone(), label, old: was, new: is });
            }
        }
    }
}

fn group_diff((category, method): GroupKey, tally: Side<Tally>, changes: Changes) -> GroupDiff {
    let side = |f: &dyn Fn(&Tally) -> usize| Side { old: f(&tally.old), new: f(&tally.new) };
    let time = Side { old: tally.old.time_per_candidate(), new: tally.new.time_per_candidate() };
    let labels = Label::ALL
        .iter()
        .zip(changes.labels)
        .enumerate()
        .map(|(k, (&label, (lost, gained, flips)))| LabelChange {
            label,
            selected: side(&|t| t.labels[k].0),
            lost,
            gained,
            flips,
        })
        .collect();
    GroupDiff {
        category,
        method,
        transfers: side(&|t| t.transfers),
        common: changes.common,
        failed: side(&|t| t.failed),
        candidates: side(&|t| t.candidates),
        valid: side(&|t| t.valid),
        selected: side(&|t| t.selected),
        changed: changes.changed,
        labels,
        success_rate: Side {
            old: tally.old.rate(Label::Functional),
            new: tally.new.rate(Label::Functional),
        },
        hold_rate: Side {
            old: tally.old.rate(Label::SimPass),
            new: tally.new.rate(Label::SimPass),
        },
        time_ratio: time_ratio(&changes.time),
        time_per_candidate_us: time,
    }
}

/// NEW's time per candidate over OLD's, of the same transfers (`None` without candidates or
/// time on either side).
fn time_ratio(time: &Side<(usize, u64)>) -> Option<f64> {
    let per =
        |(candidates, us): (usize, u64)| (candidates > 0).then(|| us as f64 / candidates as f64);
    match (per(time.old), per(time.new)) {
        (Some(old), Some(new)) if old > 0.0 => Some(new / old),
        _ => None,
    }
}

/// The rows matched by their ids ([`RowIds`], stage, sample, approached).
fn row_counts(old: &[StoredRow], new: &[StoredRow]) -> RowCounts {
    let id = |row: &StoredRow| {
        (
            RowIds { key: row.key.clone(), variant: row.variant },
            row.stage,
            row.sample,
            row.approached,
        )
    };
    let statuses: HashMap<_, Status> = old.iter().map(|row| (id(row), row.status)).collect();
    let (mut matched, mut status_changed) = (0, 0);
    let mut seen = std::collections::HashSet::new();
    for row in new {
        let row_id = id(row);
        if let Some(&status) = statuses.get(&row_id)
            && seen.insert(row_id)
        {
            matched += 1;
            status_changed += usize::from(status != row.status);
        }
    }
    RowCounts { old: old.len(), new: new.len(), matched, status_changed }
}

/// What `these` hold that `others` do not: objects, grasps, transfers.
fn only_in(
    these: &BTreeMap<TransferKey, Transfer>,
    others: &BTreeMap<TransferKey, Transfer>,
) -> OnlyIn {
    let objects = |transfers: &BTreeMap<TransferKey, Transfer>| -> BTreeSet<String> {
        transfers
            .keys()
            .flat_map(|k| {
                [&k.pair.source_object, &k.pair.target_object]
                    .map(|o| format!("{}/{o}", k.pair.category))
            })
            .collect()
    };
    let grasps = |transfers: &BTreeMap<TransferKey, Transfer>| -> BTreeSet<String> {
        transfers
            .keys()
            .map(|k| {
                format!("{}/{}/{}", k.pair.category, k.pair.source_object, k.pair.source_grasp)
            })
            .collect()
    };
    let (other_objects, other_grasps) = (objects(others), grasps(others));
    OnlyIn {
        objects: objects(these).difference(&other_objects).cloned().collect(),
        grasps: grasps(these).difference(&other_grasps).cloned().collect(),
        transfers: these.keys().filter(|k| !others.contains_key(*k)).cloned().collect(),
    }
}
