//! Reading a database back: every row of one part file or a whole output folder, as
//! [`StoredRow`]s, each column found by its name in [`COLUMNS`] and stored as its
//! [`Values`] say, so that no column is named twice.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int32Type, UInt16Type, UInt32Type};
use arrow_array::{Array, RecordBatch};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use super::schema::{COLUMNS, Column, Values};
use super::stored::StoredRow;
use crate::error::{Error, Result};
use crate::named::UnknownName;

/// The part files of `path`: the file itself, or every `part-*.parquet` in the folder, sorted.
pub fn part_files(path: &Path) -> Result<Vec<PathBuf>> {
    if path.is_file() {
        return Ok(vec![path.into()]);
    }
    let entries =
        std::fs::read_dir(path).map_err(|source| Error::Io { path: path.into(), source })?;
    let mut parts: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            name.starts_with("part-") && name.ends_with(".parquet")
        })
        .collect();
    parts.sort();
    if parts.is_empty() {
        return Err(Error::InvalidFile {
            path: path.into(),
            kind: "database",
            detail: "the folder holds no part-*.parquet file; run `warpgrasp generate` into it"
                .into(),
        });
    }
    Ok(parts)
}

/// The key-value metadata of a Parquet file (warpgrasp writes its version, the manifest hash,
/// the seed, the shard and the parameters).
pub fn read_metadata(path: &Path) -> Result<Vec<(String, String)>> {
    let bad = |detail: String| Error::InvalidFile { path: path.into(), kind: "database", detail };
    let handle = File::open(path).map_err(|source| Error::Io { path: path.into(), source })?;
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(handle).map_err(|e| bad(e.to_string()))?;
    let pairs =
        builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    Ok(pairs.into_iter().map(|kv| (kv.key, kv.value.unwrap_or_default())).collect())
}

/// Reads every row of a database (a part file or an output folder).
pub fn read_rows(path: impl AsRef<Path>) -> Result<Vec<StoredRow>> {
    read_rows_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every crate that
// calls it.
fn read_rows_at(path: &Path) -> Result<Vec<StoredRow>> {
    let mut rows = Vec::new();
    each_batch(path, |batch| read_batch(batch, &mut rows).map_err(|e| e.to_string()))?;
    Ok(rows)
}

/// Hands every record batch of the database at `path` (its part files in order) to `visit`; a
/// file that does not read, or a message `visit` returns, is the file's `InvalidFile` error.
pub(super) fn each_batch(
    path: &Path,
    mut visit: impl FnMut(&RecordBatch) -> std::result::Result<(), String>,
) -> Result<()> {
    for file in part_files(path)? {
        let bad =
            |detail: String| Error::InvalidFile { path: file.clone(), kind: "database", detail };
        let handle =
            File::open(&file).map_err(|source| Error::Io { path: file.clone(), source })?;
        let reader = ParquetRecordBatchReaderBuilder::try_new(handle)
            .and_then(|b| b.build())
            .map_err(|e| bad(e.to_string()))?;
        for batch in reader {
            let batch = batch.map_err(|e| bad(e.to_string()))?;
            visit(&batch).map_err(bad)?;
        }
    }
    Ok(())
}

/// What is wrong with a record batch of a database.
#[derive(Debug, thiserror::Error)]
enum BatchError {
    /// A column the reader needs is missing.
    #[error("no column {0:?}: written by an older warpgrasp? regenerate the database")]
    MissingColumn(&'static str),
    /// An enum column holds a name that is none of the enum's.
    #[error("row {row}, column {column}: {source}")]
    BadName { row: usize, column: &'static str, source: UnknownName },
}

/// Appends the rows of `batch` to `rows`: every column the schema stores, looked up by name.
fn read_batch(
    batch: &RecordBatch,
    rows: &mut Vec<StoredRow>,
) -> std::result::Result<(), BatchError> {
    let mut read = vec![StoredRow::unread(); batch.num_rows()];
    for column in COLUMNS.iter().filter(|c| c.values.is_stored()) {
        // A column added since a database was written keeps its placeholder there
        // (`approached` false, `sim_pass_fixed` null).
        let Some(array) = batch.column_by_name(column.name) else {
            if column.added_later {
                continue;
            }
            return Err(BatchError::MissingColumn(column.name));
        };
        store(column, array.as_ref(), &mut read)?;
    }
    rows.extend(read);
    Ok(())
}

/// Stores each value of `column` (its Arrow `array`) in its row of `rows`.
fn store(
    column: &Column,
    array: &dyn Array,
    rows: &mut [StoredRow],
) -> std::result::Result<(), BatchError> {
    match column.values {
        Values::Dictionary(_, Some(store)) => {
            each_text(array, |i, value| {
                store(&mut rows[i], value.unwrap_or_default())
                    .map_err(|source| BatchError::BadName { row: i, column: column.name, source })
            })?
        }
        Values::Text(_, Some(store)) => each_text(array, |i, value| {
            store(&mut rows[i], value);
            Ok(())
        })?,
        Values::Bool(_, Some(store)) => {
            rows.iter_mut().zip(array.as_boolean()).for_each(|(row, v)| store(row, v));
        }
        Values::UInt16(_, Some(store)) => {
            let values = array.as_primitive::<UInt16Type>();
            rows.iter_mut().zip(values).for_each(|(row, v)| store(row, v.unwrap_or(0)));
        }
        Values::UInt32(_, Some(store)) => {
            let values = array.as_primitive::<UInt32Type>();
            rows.iter_mut().zip(values).for_each(|(row, v)| store(row, v.unwrap_or(0)));
        }
        Values::Float(_, Some(store)) => {
            let values = array.as_primitive::<Float64Type>();
            rows.iter_mut().zip(values).for_each(|(row, v)| store(row, v));
        }
        Values::Pose(_, Some(store)) => {
            let poses = array.as_fixed_size_list();
            let v = poses.values().as_primitive::<Float64Type>().values();
            for (i, row) in rows.iter_mut().enumerate() {
                store(row, std::array::from_fn(|k| v[7 * i + k]));
            }
        }
        Values::Floats(_, Some(store)) => {
            let list = array.as_list::<i32>();
            for (i, row) in rows.iter_mut().enumerate() {
                store(row, list.value(i).as_primitive::<Float64Type>().iter().collect());
            }
        }
        Values::Texts(_, Some(store)) => {
            let list = array.as_list::<i32>();
            for (i, row) in rows.iter_mut().enumerate() {
                let items = list.value(i);
                store(
                    row,
                    items.as_string::<i32>().iter().map(|v| v.unwrap_or("").into()).collect(),
                );
            }
        }
        Values::Triples(_, Some(store)) => {
            let list = array.as_list::<i32>();
            for (i, row) in rows.iter_mut().enumerate() {
                let points = list.value(i);
                let values =
                    points.as_fixed_size_list().values().as_primitive::<Float64Type>().clone();
                store(row, values.values().chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect());
            }
        }
        // A column the reader does not keep.
        _ => {}
    }
    Ok(())
}

/// Calls `each` with every row's string of a string column, dictionary-encoded or plain.
fn each_text(
    array: &dyn Array,
    mut each: impl FnMut(usize, Option<&str>) -> std::result::Result<(), BatchError>,
) -> std::result::Result<(), BatchError> {
    match array.data_type() {
        arrow_schema::DataType::Dictionary(..) => {
            let d = array.as_dictionary::<Int32Type>();
            let values = d.values().as_string::<i32>();
            for (i, k) in d.keys().iter().enumerate() {
                each(i, k.map(|k| values.value(k as usize)))?;
            }
        }
        _ => {
            for (i, v) in array.as_string::<i32>().iter().enumerate() {
                each(i, v)?;
            }
        }
    }
    Ok(())
}
