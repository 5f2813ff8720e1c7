//! The exact comparison (`warpgrasp diff --exact`): the check that a change left a database as
//! it was. Rows are matched by their ids ([`ROW_ID_COLUMNS`]); every other column but the
//! run time (`time_us`, which measures the machine) must hold the same value, floats bit for
//! bit and lists item for item, read from the files whatever their schema ([`read_table`]).

use std::collections::BTreeMap;
use std::fmt::{self, Display, Formatter};
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::report::Side;
use crate::error::{Error, Result};
use crate::output::{Cell, ROW_ID_COLUMNS, Table, read_table};

/// The column the exact comparison leaves out: the time each candidate took.
pub const RUN_TIME_COLUMN: &str = "time_us";

/// One difference the exact comparison found.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Difference {
    /// The row, by its ids (`category/source_object/source_grasp -> target_object (method)
    /// variant V, stage, sample S`).
    pub row: String,
    /// The column (`None`: the row is in one database only).
    pub column: Option<String>,
    /// The value in OLD (`None`: not there).
    pub old: Option<String>,
    /// The value in NEW.
    pub new: Option<String>,
}

/// What the exact comparison found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactReport {
    /// The OLD database.
    pub old: PathBuf,
    /// The NEW database.
    pub new: PathBuf,
    /// Rows in each.
    pub rows: Side<usize>,
    /// The columns compared (those both have, `time_us` left out).
    pub columns: usize,
    /// The columns left out.
    pub ignored: Vec<String>,
    /// Columns only one database has.
    pub only_columns: Side<Vec<String>>,
    /// Rows (by their ids) only one database has.
    pub only_rows: Side<usize>,
    /// Per column, the rows both hold that differ in it (columns in file order, only those
    /// that differ).
    pub differing: Vec<(String, usize)>,
    /// The first differences, rows in id order, at most the limit asked for.
    pub first: Vec<Difference>,
}

impl ExactReport {
    /// Whether the databases are equal: the same columns, the same row ids, the same values.
    pub fn equal(&self) -> bool {
        self.only_columns.old.is_empty()
            && self.only_columns.new.is_empty()
            && self.only_rows.old == 0
            && self.only_rows.new == 0
            && self.differing.is_empty()
    }
}

/// Compares the databases at `old` and `new` exactly (see the module's docs), listing at most
/// `limit` differences.
pub fn compare_exact(old: &Path, new: &Path, limit: usize) -> Result<ExactReport> {
    let ignored = [RUN_TIME_COLUMN];
    let (old_table, new_table) = (read_table(old, &ignored)?, read_table(new, &ignored)?);
    let (old_ids, new_ids) = (by_id(&old_table, old)?, by_id(&new_table, new)?);
    let only = |a: &Table, b: &Table| -> Vec<String> {
        a.columns.iter().filter(|c| b.index(c).is_none()).cloned().collect()
    };
    // The columns both have, in OLD's order, ids left out (they matched).
    let compared: Vec<(usize, usize)> = old_table
        .columns
        .iter()
        .enumerate()
        .filter_map(|(i, c)| new_table.index(c).map(|j| (i, j)))
        .collect();
    let mut counts = vec![0usize; compared.len()];
    let mut first = Vec::new();
    let mut only_rows = Side { old: 0, new: 0 };
    let mut note = |difference: Difference| {
        if first.len() < limit {
            first.push(difference);
        }
    };
    let mut old_iter = old_ids.iter().peekable();
    let mut new_iter = new_ids.iter().peekable();
    loop {
        let order = match (old_iter.peek(), new_iter.peek()) {
            (None, None) => break,
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (Some(a), Some(b)) => a.0.cmp(b.0),
        };
        match order {
            std::cmp::Ordering::Less => {
                let (id, _) = old_iter.next().expect("peeked");
                only_rows.old += 1;
                note(Difference {
                    row: row_name(id),
                    column: None,
                    old: Some("row".into()),
                    new: None,
                });
            }
            std::cmp::Ordering::Greater => {
                let (id, _) = new_iter.next().expect("peeked");
                only_rows.new += 1;
                note(Difference {
                    row: row_name(id),
                    column: None,
                    old: None,
                    new: Some("row".into()),
                });
            }
            std::cmp::Ordering::Equal => {
                let ((id, a), (_, b)) =
                    (old_iter.next().expect("peeked"), new_iter.next().expect("peeked"));
                let (a, b) = (&old_table.rows[*a], &new_table.rows[*b]);
                for (k, &(i, j)) in compared.iter().enumerate() {
                    if a[i] != b[j] {
                        counts[k] += 1;
                        note(Difference {
                            row: row_name(id),
                            column: Some(old_table.columns[i].clone()),
                            old: Some(a[i].to_string()),
                            new: Some(b[j].to_string()),
                        });
                    }
                }
            }
        }
    }
    let differing = compared
        .iter()
        .zip(counts)
        .filter(|(_, n)| *n > 0)
        .map(|(&(i, _), n)| (old_table.columns[i].clone(), n))
        .collect();
    Ok(ExactReport {
        old: old.into(),
        new: new.into(),
        rows: Side { old: old_table.rows.len(), new: new_table.rows.len() },
        columns: compared.len(),
        ignored: ignored.map(String::from).to_vec(),
        only_columns: Side { old: only(&old_table, &new_table), new: only(&new_table, &old_table) },
        only_rows,
        differing,
        first,
    })
}

/// The rows of `table` by their ids, in id order; a row whose ids another row has too is kept
/// under its ids and a running number, so duplicates compare in file order.
fn by_id(table: &Table, path: &Path) -> Result<BTreeMap<(Vec<Cell>, usize), usize>> {
    let ids: Vec<usize> = ROW_ID_COLUMNS
        .iter()
        .map(|c| {
            table.index(c).ok_or_else(|| Error::InvalidFile {
                path: path.into(),
                kind: "database",
                detail: format!("no column {c:?}: not a warpgrasp database?"),
            })
        })
        .collect::<Result<_>>()?;
    let mut rows = BTreeMap::new();
    let mut seen: BTreeMap<Vec<Cell>, usize> = BTreeMap::new();
    for (index, row) in table.rows.iter().enumerate() {
        let id: Vec<Cell> = ids.iter().map(|&c| row[c].clone()).collect();
        let count = seen.entry(id.clone()).or_default();
        rows.insert((id, *count), index);
        *count += 1;
    }
    Ok(rows)
}

/// A row's name from its id cells (in [`ROW_ID_COLUMNS`] order).
fn row_name((id, duplicate): &(Vec<Cell>, usize)) -> String {
    let text = |cell: &Cell| match cell {
        Cell::Text(s) => s.to_string(),
        other => other.to_string(),
    };
    let [category, source_object, source_grasp, target, method, variant, stage, sample] =
        std::array::from_fn(|k| id.get(k).map(text).unwrap_or_default());
    let copy = if *duplicate > 0 { format!(" (copy {duplicate})") } else { String::new() };
    format!(
        "{category}/{source_object}/{source_grasp} -> {target} ({method}) variant {variant}, \
         {stage}, sample {sample}{copy}"
    )
}

/// How many characters of a value the human listing shows.
const SHOWN: usize = 100;

impl Display for ExactReport {
    /// "equal" with the counts, or the differing columns and the first differences.
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let ignoring = self.ignored.join(", ");
        if self.equal() {
            return writeln!(
                f,
                "{} rows, {} columns: equal (ignoring {ignoring})",
                self.rows.old, self.columns
            );
        }
        writeln!(
            f,
            "different: OLD {} ({} rows), NEW {} ({} rows), {} columns compared (ignoring \
             {ignoring})",
            self.old.display(),
            self.rows.old,
            self.new.display(),
            self.rows.new,
            self.columns
        )?;
        for (which, columns) in [("OLD", &self.only_columns.old), ("NEW", &self.only_columns.new)] {
            if !columns.is_empty() {
                writeln!(f, "  columns only in {which}: {}", columns.join(", "))?;
            }
        }
        if self.only_rows.old + self.only_rows.new > 0 {
            writeln!(
                f,
                "  rows only in OLD: {}, only in NEW: {}",
                self.only_rows.old, self.only_rows.new
            )?;
        }
        if !self.differing.is_empty() {
            let columns: Vec<String> =
                self.differing.iter().map(|(c, n)| format!("{c} ({n})")).collect();
            writeln!(f, "  differing columns (rows): {}", columns.join(", "))?;
        }
        if !self.first.is_empty() {
            writeln!(f, "  first differences:")?;
        }
        // Long lists cut short (the JSON has them whole).
        let short = |value: &Option<String>| {
            let text = value.as_deref().unwrap_or("-");
            match text.char_indices().nth(SHOWN) {
                Some((end, _)) => format!("{}...", &text[..end]),
                None => text.to_string(),
            }
        };
        for d in &self.first {
            match &d.column {
                Some(column) => {
                    writeln!(f, "    {}: {column}: {} -> {}", d.row, short(&d.old), short(&d.new))?
                }
                None => writeln!(
                    f,
                    "    {}: only in {}",
                    d.row,
                    if d.old.is_some() { "OLD" } else { "NEW" }
                )?,
            }
        }
        Ok(())
    }
}
