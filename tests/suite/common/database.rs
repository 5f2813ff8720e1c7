//! The one comparison of databases: every column but `time_us`, every row, read straight from
//! the Parquet files (not through the library's reader, which reads only the columns the
//! evaluation needs), so that a column added to the schema is compared without anyone
//! remembering to.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::Array;
use arrow_array::cast::AsArray;
use arrow_array::types::{
    Float32Type, Float64Type, Int32Type, Int64Type, UInt8Type, UInt16Type, UInt32Type, UInt64Type,
};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// The one column that differs from run to run: the time each candidate took.
pub const RUN_TIME_COLUMN: &str = "time_us";

/// A database's rows, each cell as text that is equal exactly when the values are (floats in
/// Rust's shortest round-trip form, so -0.0 and 0.0 differ; strings quoted; lists bracketed;
/// nulls `null`), without `time_us`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The column names, in file order, `time_us` left out.
    pub columns: Vec<String>,
    /// The rows, sorted (so a database split over shards compares with one part file).
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The index of column `name` (panics naming it where there is none).
    pub fn index(&self, name: &str) -> usize {
        self.columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name:?} in {:?}", self.columns))
    }

    /// Column `name` of every row.
    pub fn column(&self, name: &str) -> Vec<&str> {
        let i = self.index(name);
        self.rows.iter().map(|r| r[i].as_str()).collect()
    }

    /// The rows whose column `name` holds the string `value` (its cell is `value` quoted).
    pub fn rows_where(&self, name: &str, value: &str) -> Table {
        let (i, cell) = (self.index(name), format!("{value:?}"));
        Table {
            columns: self.columns.clone(),
            rows: self.rows.iter().filter(|r| r[i] == cell).cloned().collect(),
        }
    }

    /// How many rows there are.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

/// The part files of a database: `path` itself if it is a file, else the `*.parquet` files at
/// the top of the folder (as pandas reads a dataset: the checkpoints under `.units/` are not
/// rows of the database).
fn parts(path: &Path) -> Vec<PathBuf> {
    if path.is_file() {
        return vec![path.into()];
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "parquet"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} holds no Parquet file", path.display());
    files
}

/// Every row of the database at `path` (a part file or an output folder), every column but
/// `time_us`; the part files must agree on their columns.
pub fn table(path: &Path) -> Table {
    let mut columns: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for file in parts(path) {
        let reader = ParquetRecordBatchReaderBuilder::try_new(File::open(&file).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
            .build()
            .unwrap();
        for batch in reader {
            let batch = batch.unwrap();
            let schema = batch.schema();
            let kept: Vec<usize> = (0..batch.num_columns())
                .filter(|&c| schema.field(c).name() != RUN_TIME_COLUMN)
                .collect();
            let names: Vec<String> = kept.iter().map(|&c| schema.field(c).name().clone()).collect();
            match &columns {
                None => columns = Some(names),
                Some(known) => assert_eq!(known, &names, "{}: other columns", file.display()),
            }
            for i in 0..batch.num_rows() {
                rows.push(kept.iter().map(|&c| cell(batch.column(c).as_ref(), i)).collect());
            }
        }
    }
    rows.sort();
    Table { columns: columns.unwrap_or_default(), rows }
}

/// Asserts that the databases at `a` and `b` hold the same rows with the same values in every
/// column but `time_us`; a difference names its row (by its leading id columns) and column.
/// Returns the number of rows, so that callers can require some.
pub fn assert_same_rows(a: &Path, b: &Path) -> usize {
    let (left, right) = (table(a), table(b));
    assert_same_tables(&left, &right, &format!("{} against {}", a.display(), b.display()))
}

/// [`assert_same_rows`] on tables already read (`what` says which, in the message).
pub fn assert_same_tables(left: &Table, right: &Table, what: &str) -> usize {
    assert_eq!(left.columns, right.columns, "{what}: other columns");
    // The ids: category .. sample, where a database has them.
    let ids = |row: &[String]| -> String {
        let id_columns = ["source_grasp", "target_object", "method", "variant", "stage", "sample"];
        id_columns
            .iter()
            .filter_map(|c| left.columns.iter().position(|n| n == c).map(|i| row[i].as_str()))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (k, (l, r)) in left.rows.iter().zip(&right.rows).enumerate() {
        if l != r {
            let c = (0..l.len()).find(|&c| l[c] != r[c]).unwrap();
            panic!(
                "{what}: sorted row {k} ({}) against ({}) differs first in column {}: {} against {}",
                ids(l),
                ids(r),
                left.columns[c],
                l[c],
                r[c]
            );
        }
    }
    assert_eq!(left.rows.len(), right.rows.len(), "{what}: other row counts");
    left.rows.len()
}

/// Row `i` of `column` as text (see [`Table`]); a type this does not know yet is a failure, not
/// a skipped column.
fn cell(column: &dyn Array, i: usize) -> String {
    if column.is_null(i) {
        return "null".into();
    }
    macro_rules! primitive {
        ($t:ty) => {
            format!("{:?}", column.as_primitive::<$t>().value(i))
        };
    }
    let list = |items: &dyn Array| -> String {
        let cells: Vec<String> = (0..items.len()).map(|k| cell(items, k)).collect();
        format!("[{}]", cells.join(", "))
    };
    match column.data_type() {
        DataType::Boolean => column.as_boolean().value(i).to_string(),
        DataType::UInt8 => primitive!(UInt8Type),
        DataType::UInt16 => primitive!(UInt16Type),
        DataType::UInt32 => primitive!(UInt32Type),
        DataType::UInt64 => primitive!(UInt64Type),
        DataType::Int32 => primitive!(Int32Type),
        DataType::Int64 => primitive!(Int64Type),
        DataType::Float32 => primitive!(Float32Type),
        DataType::Float64 => primitive!(Float64Type),
        DataType::Utf8 => format!("{:?}", column.as_string::<i32>().value(i)),
        DataType::LargeUtf8 => format!("{:?}", column.as_string::<i64>().value(i)),
        DataType::Dictionary(key, _) if **key == DataType::Int32 => {
            let d = column.as_dictionary::<Int32Type>();
            cell(d.values().as_ref(), d.keys().value(i) as usize)
        }
        DataType::List(_) => list(column.as_list::<i32>().value(i).as_ref()),
        DataType::LargeList(_) => list(column.as_list::<i64>().value(i).as_ref()),
        DataType::FixedSizeList(..) => list(column.as_fixed_size_list().value(i).as_ref()),
        other => panic!("a column of type {other} is not compared yet: add it to common::cell"),
    }
}
