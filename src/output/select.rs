//! Choosing rows of a database as `warpgrasp show --select` does: a [`RowFilter`] parsed from
//! comma-separated `key=value` items (the method warped unless one is given), and
//! [`pick_grasp`], the one grasp of the one transfer the filter leaves.

use super::key::TransferKey;
use super::stored::StoredRow;

/// A `--select` that cannot be used, or rows that do not give one grasp.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SelectError {
    /// An item without `=`.
    #[error("--select item {0:?} is not key=value")]
    NotKeyValue(String),
    /// A key that filters nothing.
    #[error("--select key {0:?}: use source_grasp, target, method or category")]
    UnknownKey(String),
    /// The filter leaves several transfers.
    #[error(
        "--select matches {} transfers; narrow it to one of:\n  {}",
        .0.len(),
        .0.iter().map(TransferKey::select).collect::<Vec<_>>().join("\n  ")
    )]
    ManyTransfers(Vec<TransferKey>),
    /// The candidate index is past the transfer's rows.
    #[error("--candidate {index}: the transfer has {count} candidates")]
    NoCandidate {
        /// The index asked for.
        index: usize,
        /// The transfer's rows.
        count: usize,
    },
    /// The transfer selected no grasp.
    #[error("the transfer has no selected (valid) grasp; pick one with --candidate")]
    NoneSelected,
}

/// What a row's field must equal, by `--select` key.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Filter {
    /// `source_grasp=OBJECT/GRASP`.
    SourceGrasp { object: String, grasp: String },
    /// `source_grasp=GRASP`, of any source object.
    Grasp(String),
    /// `target=NAME`.
    Target(String),
    /// `method=NAME` (by the method's name, so that an unknown one matches nothing).
    Method(String),
    /// `category=NAME`.
    Category(String),
}

impl Filter {
    fn key(&self) -> &'static str {
        match self {
            Self::SourceGrasp { .. } | Self::Grasp(_) => "source_grasp",
            Self::Target(_) => "target",
            Self::Method(_) => "method",
            Self::Category(_) => "category",
        }
    }

    fn parse(key: &str, value: &str) -> Result<Self, SelectError> {
        let value = value.to_string();
        Ok(match key {
            "source_grasp" => match value.split_once('/') {
                Some((object, grasp)) => {
                    Self::SourceGrasp { object: object.into(), grasp: grasp.into() }
                }
                None => Self::Grasp(value),
            },
            "target" => Self::Target(value),
            "method" => Self::Method(value),
            "category" => Self::Category(value),
            _ => return Err(SelectError::UnknownKey(key.into())),
        })
    }

    fn matches(&self, row: &StoredRow) -> bool {
        let pair = &row.key.pair;
        match self {
            Self::SourceGrasp { object, grasp } => {
                pair.source_object == *object && pair.source_grasp == *grasp
            }
            Self::Grasp(grasp) => pair.source_grasp == *grasp,
            Self::Target(target) => pair.target_object == *target,
            Self::Method(method) => row.key.method.name() == method,
            Self::Category(category) => pair.category == *category,
        }
    }
}

/// The rows a `--select` keeps: every filter holds (at most one per key, the last given).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RowFilter {
    filters: Vec<Filter>,
}

impl RowFilter {
    /// Parses comma-separated `key=value` items with keys `source_grasp` (SOURCE/GRASP or GRASP),
    /// `target`, `method` (default warped) and `category`; empty items are ignored.
    pub fn parse(select: &str) -> Result<Self, SelectError> {
        let mut filters = vec![Filter::Method("warped".into())];
        for item in select.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (key, value) =
                item.split_once('=').ok_or_else(|| SelectError::NotKeyValue(item.into()))?;
            let filter = Filter::parse(key, value)?;
            filters.retain(|f| f.key() != key);
            filters.push(filter);
        }
        Ok(Self { filters })
    }

    /// Whether `row` passes every filter.
    pub fn matches(&self, row: &StoredRow) -> bool {
        self.filters.iter().all(|f| f.matches(row))
    }
}

/// The grasp to show among `rows` (in file order), which must all be of one transfer: its
/// `candidate`-th row, or without one its selected row.
pub fn pick_grasp<'a>(
    rows: &[&'a StoredRow],
    candidate: Option<usize>,
) -> Result<&'a StoredRow, SelectError> {
    let mut transfers: Vec<TransferKey> = rows.iter().map(|r| r.key.clone()).collect();
    transfers.dedup();
    if transfers.len() > 1 {
        return Err(SelectError::ManyTransfers(transfers));
    }
    match candidate {
        Some(index) => {
            rows.get(index).copied().ok_or(SelectError::NoCandidate { index, count: rows.len() })
        }
        None => rows.iter().copied().find(|r| r.selected).ok_or(SelectError::NoneSelected),
    }
}
