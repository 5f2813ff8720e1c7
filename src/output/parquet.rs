//! The Parquet writer (the only module that uses arrow and parquet): candidate rows in record
//! batches, zstd-compressed, written to a temporary file and renamed into place when finished,
//! so that a reader never sees a partial file.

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

/// The Arrow schema of the candidate table (documented column by column in the README).
pub fn candidate_schema() -> Schema {
    let dictionary = || DataType::Dictionary(Box::new(DataType::Int32), Box::new(DataType::Utf8));
    let triple =
        || DataType::FixedSizeList(Arc::new(Field::new("item", DataType::Float64, true)), 3);
    let list = |item: DataType| DataType::List(Arc::new(Field::new("item", item, true)));
    Schema::new(vec![
        Field::new("category", dictionary(), false),
        Field::new("source_object", dictionary(), false),
        Field::new("source_grasp", dictionary(), false),
        Field::new("target_object", dictionary(), false),
        Field::new("method", dictionary(), false),
        Field::new("variant", DataType::UInt32, false),
        Field::new("stage", dictionary(), false),
        Field::new("sample", DataType::UInt32, false),
        Field::new("status", dictionary(), false),
        Field::new("message", DataType::Utf8, true),
        Field::new("selected", DataType::Boolean, false),
        Field::new(
            "hand_pose",
            DataType::FixedSizeList(Arc::new(Field::new("item", DataType::Float64, true)), 7),
            false,
        ),
        Field::new("joints", list(DataType::Float64), false),
        Field::new("n_contacts", DataType::UInt16, false),
        Field::new("contact_links", list(DataType::Utf8), false),
        Field::new("contact_points", list(triple()), false),
        Field::new("contact_normals", list(triple()), false),
        Field::new("fc", DataType::Boolean, false),
        Field::new("epsilon", DataType::Float64, true),
        Field::new("volume", DataType::Float64, true),
        Field::new("f_c", DataType::Float64, true),
        Field::new("f_g", DataType::Float64, true),
        Field::new("overlap", DataType::Float64, true),
        Field::new("warp_distance", DataType::Float64, true),
        Field::new("removal_translation", DataType::Float64, false),
        Field::new("removal_rotation", DataType::Float64, false),
        Field::new("time_us", DataType::UInt32, false),
        Field::new("source_epsilon", DataType::Float64, true),
        Field::new("functional", DataType::Boolean, true),
        Field::new("judge_share", DataType::Float64, true),
        Field::new("keys_ok", DataType::Boolean, true),
        Field::new("judge_errors", list(DataType::Float64), false),
        Field::new("judge_weights", list(DataType::Float64), false),
        Field::new("align_error", DataType::Float64, true),
        Field::new("warp_error", DataType::Float64, true),
        Field::new("sim_pass", DataType::Boolean, true),
        Field::new("sim_max_disp", DataType::Float64, true),
        Field::new("sim_max_rot", DataType::Float64, true),
        Field::new("sim_penetration", DataType::Float64, true),
        Field::new("warped_links", list(DataType::Utf8), false),
        Field::new("warped_points", list(triple()), false),
        Field::new("warped_normals", list(triple()), false),
    ])
}

impl CandidateWriter {
    /// Starts a file at `path` (written as `path` + `.partial` until finished) with key-value
    /// `metadata` (warpgrasp version, manifest hash, seed, parameters).
    pub fn create(path: impl AsRef<Path>, metadata: &[(String, String)]) -> Result<Self> {
        Self::create_at(path.as_ref(), metadata)
    }

    // The body, not generic over the path type: compiled once, here, not again in every crate
    // that calls it.
    fn create_at(path: &Path, metadata: &[(String, String)]) -> Result<Self> {
        let path = path.to_path_buf();
        let mut partial = path.clone().into_os_string();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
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
    let dictionary = |value: &dyn Fn(&CandidateRow) -> &str| -> ArrayRef {
        let mut b = StringDictionaryBuilder::<Int32Type>::new();
        for r in rows {
            b.append_value(value(r));
        }
        Arc::new(b.finish())
    };
    let float = |value: &dyn Fn(&CandidateRow) -> Option<f64>| -> ArrayRef {
        let mut b = Float64Builder::with_capacity(rows.len());
        for r in rows {
            b.append_option(value(r).filter(|v| v.is_finite()));
        }
        Arc::new(b.finish())
    };
    let uint32 = |value: &dyn Fn(&CandidateRow) -> u32| -> ArrayRef {
        let mut b = UInt32Builder::with_capacity(rows.len());
        for r in rows {
            b.append_value(value(r));
        }
        Arc::new(b.finish())
    };
    let boolean = |value: &dyn Fn(&CandidateRow) -> bool| -> ArrayRef {
        let mut b = BooleanBuilder::with_capacity(rows.len());
        for r in rows {
            b.append_value(value(r));
        }
        Arc::new(b.finish())
    };
    let optional_boolean = |value: &dyn Fn(&CandidateRow) -> Option<bool>| -> ArrayRef {
        let mut b = BooleanBuilder::with_capacity(rows.len());
        for r in rows {
            b.append_option(value(r));
        }
        Arc::new(b.finish())
    };
    let floats = |value: &dyn Fn(&CandidateRow) -> Vec<Option<f64>>| -> ArrayRef {
        let mut b = ListBuilder::new(Float64Builder::new());
        for r in rows {
            for v in value(r) {
                b.values().append_option(v.filter(|v| v.is_finite()));
            }
            b.append(true);
        }
        Arc::new(b.finish())
    };
    let mut warped_links = ListBuilder::new(StringBuilder::new());
    let mut warped_points = ListBuilder::new(FixedSizeListBuilder::new(Float64Builder::new(), 3));
    let mut warped_normals = ListBuilder::new(FixedSizeListBuilder::new(Float64Builder::new(), 3));
    for r in rows {
        for (link, point, normal) in &r.warped {
            warped_links.values().append_value(link);
            warped_points.values().values().append_slice(point.coords.as_slice());
            warped_points.values().append(true);
            warped_normals.values().values().append_slice(normal.as_slice());
            warped_normals.values().append(true);
        }
        warped_links.append(true);
        warped_points.append(true);
        warped_normals.append(true);
    }
    let mut message = StringBuilder::new();
    let mut pose = FixedSizeListBuilder::new(Float64Builder::new(), 7);
    let mut joints = ListBuilder::new(Float64Builder::new());
    let mut n_contacts = UInt16Builder::with_capacity(rows.len());
    let mut links = ListBuilder::new(StringBuilder::new());
    let mut points = ListBuilder::new(FixedSizeListBuilder::new(Float64Builder::new(), 3));
    let mut normals = ListBuilder::new(FixedSizeListBuilder::new(Float64Builder::new(), 3));
    for r in rows {
        let c = &r.candidate;
        message.append_option(r.message.as_deref());
        let t = c.pose.translation.vector;
        let q = c.pose.rotation.quaternion();
        pose.values().append_slice(&[t.x, t.y, t.z, q.w, q.i, q.j, q.k]);
        pose.append(true);
        joints.values().append_slice(&c.q);
        joints.append(true);
        n_contacts.append_value(c.contacts.len().min(u16::MAX as usize) as u16);
        for link in &r.contact_links {
            links.values().append_value(link);
        }
        links.append(true);
        for contact in &c.contacts {
            points.values().values().append_slice(contact.point.coords.as_slice());
            points.values().append(true);
            normals.values().values().append_slice(contact.normal.as_slice());
            normals.values().append(true);
        }
        points.append(true);
        normals.append(true);
    }
    let columns: Vec<ArrayRef> = vec![
        dictionary(&|r| &r.ids.category),
        dictionary(&|r| &r.ids.source_object),
        dictionary(&|r| &r.ids.source_grasp),
        dictionary(&|r| &r.ids.target_object),
        dictionary(&|r| r.ids.method.name()),
        uint32(&|r| r.ids.variant),
        dictionary(&|r| r.candidate.stage.name()),
        uint32(&|r| r.candidate.sample as u32),
        dictionary(&|r| r.candidate.status.name()),
        Arc::new(message.finish()),
        boolean(&|r| r.selected),
        Arc::new(pose.finish()),
        Arc::new(joints.finish()),
        Arc::new(n_contacts.finish()),
        Arc::new(links.finish()),
        Arc::new(points.finish()),
        Arc::new(normals.finish()),
        boolean(&|r| r.candidate.fc),
        float(&|r| r.candidate.epsilon),
        float(&|r| r.candidate.volume),
        float(&|r| Some(r.candidate.f_c)),
        float(&|r| Some(r.candidate.f_g)),
        float(&|r| Some(r.overlap)),
        float(&|r| r.warp_distance),
        float(&|r| Some(r.candidate.removal_translation)),
        float(&|r| Some(r.candidate.removal_rotation)),
        uint32(&|r| r.candidate.time_us.min(u32::MAX as u64) as u32),
        float(&|r| r.source_epsilon),
        optional_boolean(&|r| r.truth.functional),
        float(&|r| r.truth.judge_share),
        optional_boolean(&|r| r.truth.keys_ok),
        floats(&|r| r.truth.judge_errors.clone()),
        floats(&|r| r.truth.judge_weights.iter().map(|&w| Some(w)).collect()),
        float(&|r| r.truth.align_error),
        float(&|r| r.truth.warp_error),
        optional_boolean(&|r| r.validation.as_ref().map(|v| v.pass)),
        float(&|r| r.validation.as_ref().map(|v| v.max_displacement)),
        float(&|r| r.validation.as_ref().map(|v| v.max_rotation)),
        float(&|r| r.validation.as_ref().map(|v| v.penetration)),
        Arc::new(warped_links.finish()),
        Arc::new(warped_points.finish()),
        Arc::new(warped_normals.finish()),
    ];
    RecordBatch::try_new(schema.clone(), columns)
}
