//! The Parquet writer (with `read.rs`, the only module that uses arrow and parquet): candidate
//! rows in record batches, column by column as [`COLUMNS`] defines them, zstd-compressed,
//! written to a temporary file and renamed into place when finished, so that a reader never sees
//! a partial file.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::{
    BooleanBuilder, FixedSizeListBuilder, Float64Builder, ListBuilder, StringBuilder,
    StringDictionaryBuilder, UInt16Builder, UInt32Builder,
};
use arrow_array::types::Int32Type;
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

use super::row::CandidateRow;
use super::schema::{COLUMNS, Values};
use crate::error::{Error, Result};

/// Writes candidate rows to one Parquet file, batch by batch; nothing appears at `path` until
/// [`finish`](Self::finish).
pub struct CandidateWriter {
    path: PathBuf,
    partial: PathBuf,
    writer: ArrowWriter<File>,
    schema: Arc<Schema>,
    rows: usize,
}

impl std::fmt::Debug for CandidateWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CandidateWriter")
            .field("path", &self.path)
            .field("rows", &self.rows)
            .finish()
    }
}

fn failed(path: &Path, detail: impl std::fmt::Display) -> Error {
    Error::InvalidFile { path: path.into(), kind: "Parquet output", detail: detail.to_string() }
}

/// The Arrow schema of the candidate table, from [`COLUMNS`].
pub fn candidate_schema() -> Schema {
    let item = |data: DataType| Arc::new(Field::new("item", data, true));
    let triple = || DataType::FixedSizeList(item(DataType::Float64), 3);
    let fields: Vec<Field> = COLUMNS
        .iter()
        .map(|c| {
            let data = match c.values {
                Values::Dictionary(..) => {
                    DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8))
                }
                Values::Text(..) => DataType::Utf8,
                Values::Bool(..) => DataType::Boolean,
                Values::UInt16(..) => DataType::UInt16,
                Values::UInt32(..) => DataType::UInt32,
                Values::Float(..) => DataType::Float64,
                Values::Pose(..) => DataType::FixedSizeList(item(DataType::Float64), 7),
                Values::Floats(..) => DataType::List(item(DataType::Float64)),
                Values::Texts(..) => DataType::List(item(DataType::Utf8)),
                Values::Triples(..) => DataType::List(item(triple())),
            };
            Field::new(c.name, data, c.nullable)
        })
        .collect();
    Schema::new(fields)
}

impl CandidateWriter {
    /// Starts a file at `path` (written to [`crate::io::partial_path`] until finished) with key-value
    /// `metadata` (warpgrasp version, manifest hash, seed, parameters).
    pub fn create(path: impl AsRef<Path>, metadata: &[(String, String)]) -> Result<Self> {
        Self::create_at(path.as_ref(), metadata)
    }

    // The body, not generic over the path type: compiled once, here, not again in every crate
    // that calls it.
    fn create_at(path: &Path, metadata: &[(String, String)]) -> Result<Self> {
        let path = path.to_path_buf();
        let partial = crate::io::partial_path(&path);
        let file = File::create(&partial).map_err(|e| Error::write(&partial, e))?;
        let properties = WriterProperties::builder()
            .set_compression(Compression::ZSTD(ZstdLevel::default()))
            .set_key_value_metadata(Some(
                metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())).collect(),
            ))
            .build();
        let schema = Arc::new(candidate_schema());
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(properties))
            .map_err(|e| failed(&path, e))?;
        Ok(Self { path, partial, writer, schema, rows: 0 })
    }

    /// Appends rows as one record batch.
    pub fn write(&mut self, rows: &[CandidateRow]) -> Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        let batch = record_batch(&self.schema, rows).map_err(|e| failed(&self.path, e))?;
        self.writer.write(&batch).map_err(|e| Error::write(&self.partial, e))?;
        self.rows += rows.len();
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Closes the file and renames it into place; returns the number of rows. On failure the
    /// partial file is removed and nothing appears under the final name.
    pub fn finish(self) -> Result<usize> {
        let Self { path, partial, writer, rows, .. } = self;
        let closed = writer
            .into_inner()
            .map_err(|e| Error::write(&partial, e))
            .and_then(|file| file.sync_all().map_err(|e| Error::write(&partial, e)))
            .and_then(|()| std::fs::rename(&partial, &path).map_err(|e| Error::write(&path, e)));
        if closed.is_err() {
            let _ = std::fs::remove_file(&partial);
        }
        closed.map(|()| rows)
    }

    /// Gives the file up after a failure: removes the partial file.
    pub fn abandon(self) {
        drop(self.writer);
        let _ = std::fs::remove_file(&self.partial);
    }
}

/// Writes `rows` to `path` in one go (atomically, as [`CandidateWriter`]).
pub fn write_candidates(
    path: impl AsRef<Path>,
    rows: &[CandidateRow],
    metadata: &[(String, String)],
) -> Result<usize> {
    let mut writer = CandidateWriter::create(path, metadata)?;
    if let Err(error) = writer.write(rows) {
        writer.abandon();
        return Err(error);
    }
    writer.finish()
}

/// Concatenates Parquet files written by [`CandidateWriter`] (same schema) into `path`, in the
/// given order, one record batch at a time (memory bounded by the largest batch), atomically.
pub fn merge_candidate_files(
    inputs: &[PathBuf],
    path: impl AsRef<Path>,
    metadata: &[(String, String)],
) -> Result<usize> {
    merge_candidate_files_at(inputs, path.as_ref(), metadata)
}

// The body, not generic over the path type: compiled once, here, not again in every crate that
// calls it.
fn merge_candidate_files_at(
    inputs: &[PathBuf],
    path: &Path,
    metadata: &[(String, String)],
) -> Result<usize> {
    let mut writer = CandidateWriter::create(path, metadata)?;
    let copied = inputs.iter().try_for_each(|input| {
        let file = File::open(input).map_err(|source| Error::Io { path: input.clone(), source })?;
        let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
            .and_then(|b| b.build())
            .map_err(|e| failed(input, e))?;
        for batch in reader {
            let batch = batch.map_err(|e| failed(input, e))?;
            writer.rows += batch.num_rows();
            writer.writer.write(&batch).map_err(|e| Error::write(&writer.partial, e))?;
        }
        Ok(())
    });
    match copied {
        Ok(()) => writer.finish(),
        Err(error) => {
            writer.abandon();
            Err(error)
        }
    }
}

fn record_batch(
    schema: &Arc<Schema>,
    rows: &[CandidateRow],
) -> std::result::Result<RecordBatch, arrow_schema::ArrowError> {
    let finite = |v: Option<f64>| v.filter(|v| v.is_finite());
    let columns: Vec<ArrayRef> = COLUMNS
        .iter()
        .map(|c| -> ArrayRef {
            match c.values {
                Values::Dictionary(value, _) => {
                    let mut b = StringDictionaryBuilder::<Int32Type>::new();
                    rows.iter().for_each(|r| b.append_value(value(r)));
                    Arc::new(b.finish())
                }
                Values::Text(value, _) => {
                    let mut b = StringBuilder::new();
                    rows.iter().for_each(|r| b.append_option(value(r)));
                    Arc::new(b.finish())
                }
                Values::Bool(value, _) => {
                    let mut b = BooleanBuilder::with_capacity(rows.len());
                    rows.iter().for_each(|r| b.append_option(value(r)));
                    Arc::new(b.finish())
                }
                Values::UInt16(value, _) => {
                    let mut b = UInt16Builder::with_capacity(rows.len());
                    rows.iter().for_each(|r| b.append_value(value(r)));
                    Arc::new(b.finish())
                }
                Values::UInt32(value, _) => {
                    let mut b = UInt32Builder::with_capacity(rows.len());
                    rows.iter().for_each(|r| b.append_value(value(r)));
                    Arc::new(b.finish())
                }
                Values::Float(value, _) => {
                    let mut b = Float64Builder::with_capacity(rows.len());
                    rows.iter().for_each(|r| b.append_option(finite(value(r))));
                    Arc::new(b.finish())
                }
                Values::Pose(value, _) => {
                    let mut b = FixedSizeListBuilder::new(Float64Builder::new(), 7);
                    for r in rows {
                        b.values().append_slice(&value(r));
                        b.append(true);
                    }
                    Arc::new(b.finish())
                }
                Values::Floats(value, _) => {
                    let mut b = ListBuilder::new(Float64Builder::new());
                    for r in rows {
                        value(r).into_iter().for_each(|v| b.values().append_option(finite(v)));
                        b.append(true);
                    }
                    Arc::new(b.finish())
                }
                Values::Texts(value, _) => {
                    let mut b = ListBuilder::new(StringBuilder::new());
                    for r in rows {
                        value(r).into_iter().for_each(|v| b.values().append_value(v));
                        b.append(true);
                    }
                    Arc::new(b.finish())
                }
                Values::Triples(value, _) => {
                    let mut b =
                        ListBuilder::new(FixedSizeListBuilder::new(Float64Builder::new(), 3));
                    for r in rows {
                        for v in value(r) {
                            b.values().values().append_slice(&v);
                            b.values().append(true);
                        }
                        b.append(true);
                    }
                    Arc::new(b.finish())
                }
            }
        })
        .collect();
    RecordBatch::try_new(schema.clone(), columns)
}
