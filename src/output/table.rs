//! A database read back whole: every column of every row as typed [`Cell`]s, whatever the
//! schema holds, for the exact comparison of two databases (`warpgrasp diff --exact`). Unlike
//! [`read_rows`](super::read_rows), which reads the columns the evaluation needs into
//! `StoredRow`s, this reads the columns the files have, so a column added to the schema is
//! compared without anyone remembering to.

use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{
    Float32Type, Float64Type, Int8Type, Int16Type, Int32Type, Int64Type, UInt8Type, UInt16Type,
    UInt32Type, UInt64Type,
};
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;

use super::read::each_batch;
use crate::error::Result;

/// The columns that identify a row: the transfer's key and the variant (a
/// [`RowIds`](super::RowIds)), then the candidate's stage and sample.
pub const ROW_ID_COLUMNS: [&str; 8] = [
    "category",
    "source_object",
    "source_grasp",
    "target_object",
    "method",
    "variant",
    "stage",
    "sample",
];

/// One value of a database, exactly as stored: two cells are equal exactly when the values are
/// (floats bit for bit, so -0.0 and 0.0 differ and a NaN equals the same NaN).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Cell {
    /// A null.
    Null,
    /// A boolean.
    Bool(bool),
    /// A signed integer.
    Int(i64),
    /// An unsigned integer.
    UInt(u64),
    /// A float, by its bits (a 32-bit float widened to 64 bits first).
    Float(u64),
    /// A string (a dictionary string shares its dictionary's copy).
    Text(Arc<str>),
    /// A list (or fixed-size list) of cells.
    List(Vec<Cell>),
}

impl std::fmt::Display for Cell {
    /// Floats in Rust's shortest round-trip form, strings quoted, lists bracketed, `null`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cell::Null => f.write_str("null"),
            Cell::Bool(b) => write!(f, "{b}"),
            Cell::Int(i) => write!(f, "{i}"),
            Cell::UInt(u) => write!(f, "{u}"),
            Cell::Float(bits) => write!(f, "{:?}", f64::from_bits(*bits)),
            Cell::Text(s) => write!(f, "{s:?}"),
            Cell::List(items) => {
                f.write_str("[")?;
                for (k, item) in items.iter().enumerate() {
                    if k > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str("]")
            }
        }
    }
}

/// Every row of a database, every column but those left out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The column names, in file order.
    pub columns: Vec<String>,
    /// The rows in file order (part files in name order), each one cell per column.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// The index of column `name`, if the table has it.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// Reads every row of the database at `path` (a part file or an output folder), every column
/// but those named in `leave_out`. The part files must have the same columns.
pub fn read_table(path: impl AsRef<Path>, leave_out: &[&str]) -> Result<Table> {
    read_table_at(path.as_ref(), leave_out)
}

fn read_table_at(path: &Path, leave_out: &[&str]) -> Result<Table> {
    let mut table: Option<Table> = None;
    each_batch(path, |batch| {
        let schema = batch.schema();
        let kept: Vec<usize> = (0..batch.num_columns())
            .filter(|&c| !leave_out.contains(&schema.field(c).name().as_str()))
            .collect();
        let names: Vec<String> = kept.iter().map(|&c| schema.field(c).name().clone()).collect();
        let table = table.get_or_insert_with(|| Table { columns: names.clone(), rows: vec![] });
        if table.columns != names {
            return Err(format!(
                "its columns {names:?} are not those of the database's first part file {:?}",
                table.columns
            ));
        }
        let columns: Vec<Vec<Cell>> = kept
            .iter()
            .zip(&names)
            .map(|(&c, name)| cells(batch.column(c)).map_err(|e| format!("column {name}: {e}")))
            .collect::<std::result::Result<_, _>>()?;
        for i in 0..batch.num_rows() {
            table.rows.push(columns.iter().map(|c| c[i].clone()).collect());
        }
        Ok(())
    })?;
    Ok(table.unwrap_or_default())
}

/// A column of a type that no warpgrasp database has.
#[derive(Debug, thiserror::Error)]
#[error("a column of type {0} is not compared yet (written by another program?)")]
struct UnknownType(DataType);

/// Every value of `column` as a cell; a type no database column has is an error, not a skipped
/// column.
fn cells(column: &ArrayRef) -> std::result::Result<Vec<Cell>, UnknownType> {
    let n = column.len();
    macro_rules! primitive {
        ($t:ty, $cell:expr) => {{
            let values = column.as_primitive::<$t>();
            (0..n)
                .map(|i| if values.is_null(i) { Cell::Null } else { $cell(values.value(i)) })
                .collect()
        }};
    }
    let lists = |offsets: Vec<(usize, usize)>,
                 values: &ArrayRef|
     -> std::result::Result<Vec<Cell>, UnknownType> {
        let items = cells(values)?;
        Ok(offsets
            .into_iter()
            .enumerate()
            .map(|(i, (start, end))| {
                if column.is_null(i) { Cell::Null } else { Cell::List(items[start..end].to_vec()) }
            })
            .collect())
    };
    Ok(match column.data_type() {
        DataType::Boolean => {
            let values = column.as_boolean();
            (0..n)
                .map(|i| if values.is_null(i) { Cell::Null } else { Cell::Bool(values.value(i)) })
                .collect()
        }
        DataType::Int8 => primitive!(Int8Type, |v| Cell::Int(v as i64)),
        DataType::Int16 => primitive!(Int16Type, |v| Cell::Int(v as i64)),
        DataType::Int32 => primitive!(Int32Type, |v| Cell::Int(v as i64)),
        DataType::Int64 => primitive!(Int64Type, Cell::Int),
        DataType::UInt8 => primitive!(UInt8Type, |v| Cell::UInt(v as u64)),
        DataType::UInt16 => primitive!(UInt16Type, |v| Cell::UInt(v as u64)),
        DataType::UInt32 => primitive!(UInt32Type, |v| Cell::UInt(v as u64)),
        DataType::UInt64 => primitive!(UInt64Type, Cell::UInt),
        DataType::Float32 => primitive!(Float32Type, |v: f32| Cell::Float((v as f64).to_bits())),
        DataType::Float64 => primitive!(Float64Type, |v: f64| Cell::Float(v.to_bits())),
        DataType::Utf8 => {
            let values = column.as_string::<i32>();
            (0..n)
                .map(|i| {
                    if values.is_null(i) { Cell::Null } else { Cell::Text(values.value(i).into()) }
                })
                .collect()
        }
        DataType::LargeUtf8 => {
            let values = column.as_string::<i64>();
            (0..n)
                .map(|i| {
                    if values.is_null(i) { Cell::Null } else { Cell::Text(values.value(i).into()) }
                })
                .collect()
        }
        DataType::Dictionary(key, _) if **key == DataType::Int32 => {
            let dictionary = column.as_dictionary::<Int32Type>();
            let values = cells(dictionary.values())?;
            dictionary
                .keys()
                .iter()
                .map(|k| k.and_then(|k| values.get(k as usize).cloned()).unwrap_or(Cell::Null))
                .collect()
        }
        DataType::List(_) => {
            let list = column.as_list::<i32>();
            let offsets =
                list.offsets().windows(2).map(|w| (w[0] as usize, w[1] as usize)).collect();
            lists(offsets, list.values())?
        }
        DataType::LargeList(_) => {
            let list = column.as_list::<i64>();
            let offsets =
                list.offsets().windows(2).map(|w| (w[0] as usize, w[1] as usize)).collect();
            lists(offsets, list.values())?
        }
        DataType::FixedSizeList(_, size) => {
            let list = column.as_fixed_size_list();
            let size = *size as usize;
            let offsets =
                (0..n).map(|i| (list.value_offset_at(i), list.value_offset_at(i) + size)).collect();
            lists(offsets, list.values())?
        }
        other => return Err(UnknownType(other.clone())),
    })
}
