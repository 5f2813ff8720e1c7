//! Reading a database back: the columns the evaluation needs, from one part file or a whole
//! output folder.

use std::fs::File;
use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, Int32Type, UInt32Type};
use arrow_array::{Array, RecordBatch};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::Serialize;

use super::key::TransferKey;
use crate::error::{Error, Result};
use crate::named::UnknownName;
use crate::replan::{Method, Stage, Status};

impl StoredRow {
    /// The transfer the row belongs to.
    pub fn key(&self) -> TransferKey {
        TransferKey {
            category: self.category.clone(),
            source_object: self.source_object.clone(),
            source_grasp: self.source_grasp.clone(),
            target_object: self.target_object.clone(),
            method: self.method,
        }
    }

    /// The hand pose (hand frame in the target frame).
    pub fn pose(&self) -> Isometry3<f64> {
        let [x, y, z, w, i, j, k] = self.hand_pose;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
        )
    }
}

/// One stored candidate row, reduced to its ids, outcome and ground-truth columns.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StoredRow {
    /// The category.
    pub category: String,
    /// The source object's name.
    pub source_object: String,
    /// The source grasp's name.
    pub source_grasp: String,
    /// The target object's name.
    pub target_object: String,
    /// How the grasp was transferred.
    pub method: Method,
    /// The contact variant.
    pub variant: u32,
    /// The stage that produced it.
    pub stage: Stage,
    /// The index within the stage.
    pub sample: u32,
    /// The candidate's status.
    pub status: Status,
    /// Why, where the status is not ok.
    pub message: Option<String>,
    /// Whether it won its (grasp, target, method).
    pub selected: bool,
    /// Force closure.
    pub fc: bool,
    /// Epsilon quality.
    pub epsilon: Option<f64>,
    /// The selection score: f_g (eq. 9), or with `selection = "contacts"` the capped contact
    /// distances; naive: the joint distance. Null where nothing was scored.
    pub f_g: Option<f64>,
    /// The source grasp's epsilon.
    pub source_epsilon: Option<f64>,
    /// The judge's verdict.
    pub functional: Option<bool>,
    /// Whether the key contacts lie on their parts.
    pub keys_ok: Option<bool>,
    /// Per source contact, the canonical distance to the nearest same-link contact (m).
    pub judge_errors: Vec<Option<f64>>,
    /// The source contacts' weights.
    pub judge_weights: Vec<f64>,
    /// The alignment's mean ground-truth error (m).
    pub align_error: Option<f64>,
    /// The variant's mean warp error (m).
    pub warp_error: Option<f64>,
    /// Time spent on the candidate (microseconds).
    pub time_us: u32,
    /// Whether it held in the physics validation (null where not simulated).
    pub sim_pass: Option<bool>,
    /// The hand pose: x, y, z (m), quaternion w, x, y, z.
    pub hand_pose: [f64; 7],
    /// The joints after closing (rad).
    pub joints: Vec<f64>,
    /// Per contact: its link.
    pub contact_links: Vec<String>,
    /// Per contact: the object point (m).
    pub contact_points: Vec<[f64; 3]>,
    /// Per contact: the outward normal.
    pub contact_normals: Vec<[f64; 3]>,
    /// Per warped contact: its link.
    pub warped_links: Vec<String>,
    /// Per warped contact: the target point (m).
    pub warped_points: Vec<[f64; 3]>,
    /// Per warped contact: the outward normal.
    pub warped_normals: Vec<[f64; 3]>,
}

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
            read_batch(&batch, &mut rows).map_err(|e| bad(e.to_string()))?;
        }
    }
    Ok(rows)
}

/// What is wrong with a record batch of a database.
#[derive(Debug, thiserror::Error)]
enum BatchError {
    /// A column the reader needs is missing.
    #[error("no column {0:?}: written by an older warpgrasp? regenerate the database")]
    MissingColumn(String),
    /// An enum column holds a name that is none of the enum's.
    #[error("row {row}, column {column}: {source}")]
    BadName { row: usize, column: &'static str, source: UnknownName },
}

/// Row `i` of a dictionary column of enum names (`Method`, `Stage`, `Status`), parsed back.
fn parsed<T: std::str::FromStr<Err = UnknownName>>(
    column: &'static str,
    values: &[Option<String>],
    i: usize,
) -> std::result::Result<T, BatchError> {
    let name = values[i].as_deref().unwrap_or_default();
    name.parse().map_err(|source| BatchError::BadName { row: i, column, source })
}

fn read_batch(
    batch: &RecordBatch,
    rows: &mut Vec<StoredRow>,
) -> std::result::Result<(), BatchError> {
    let column = |name: &str| {
        batch.column_by_name(name).ok_or_else(|| BatchError::MissingColumn(name.to_string()))
    };
    let text = |name: &str| -> std::result::Result<Vec<Option<String>>, BatchError> {
        let c = column(name)?;
        Ok(match c.data_type() {
            arrow_schema::DataType::Dictionary(..) => {
                let d = c.as_dictionary::<Int32Type>();
                let values = d.values().as_string::<i32>();
                d.keys().iter().map(|k| k.map(|k| values.value(k as usize).to_string())).collect()
            }
            _ => c.as_string::<i32>().iter().map(|v| v.map(str::to_string)).collect(),
        })
    };
    let float = |name: &str| -> std::result::Result<Vec<Option<f64>>, BatchError> {
        Ok(column(name)?.as_primitive::<Float64Type>().iter().collect())
    };
    let boolean = |name: &str| -> std::result::Result<Vec<Option<bool>>, BatchError> {
        Ok(column(name)?.as_boolean().iter().collect())
    };
    let uint = |name: &str| -> std::result::Result<Vec<u32>, BatchError> {
        Ok(column(name)?.as_primitive::<UInt32Type>().iter().map(|v| v.unwrap_or(0)).collect())
    };
    let floats = |name: &str| -> std::result::Result<Vec<Vec<Option<f64>>>, BatchError> {
        let list = column(name)?.as_list::<i32>();
        Ok((0..list.len())
            .map(|i| list.value(i).as_primitive::<Float64Type>().iter().collect())
            .collect())
    };
    let strings = |name: &str| -> std::result::Result<Vec<Vec<String>>, BatchError> {
        let list = column(name)?.as_list::<i32>();
        Ok((0..list.len())
            .map(|i| {
                list.value(i)
                    .as_string::<i32>()
                    .iter()
                    .map(|v| v.unwrap_or("").to_string())
                    .collect()
            })
            .collect())
    };
    let triples = |name: &str| -> std::result::Result<Vec<Vec<[f64; 3]>>, BatchError> {
        let list = column(name)?.as_list::<i32>();
        Ok((0..list.len())
            .map(|i| {
                let points = list.value(i);
                let values =
                    points.as_fixed_size_list().values().as_primitive::<Float64Type>().clone();
                values.values().chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
            })
            .collect())
    };
    let poses = {
        let c = column("hand_pose")?.as_fixed_size_list();
        let values = c.values().as_primitive::<Float64Type>();
        let v = values.values();
        (0..c.len()).map(|i| std::array::from_fn::<f64, 7, _>(|k| v[7 * i + k])).collect::<Vec<_>>()
    };
    let joints = floats("joints")?;
    let (contact_links, contact_points) = (strings("contact_links")?, triples("contact_points")?);
    let (warped_links, warped_points) = (strings("warped_links")?, triples("warped_points")?);
    let (contact_normals, warped_normals) =
        (triples("contact_normals")?, triples("warped_normals")?);
    let [category, source_object, source_grasp, target_object, method, stage, status, message] = [
        "category",
        "source_object",
        "source_grasp",
        "target_object",
        "method",
        "stage",
        "status",
        "message",
    ]
    .map(text);
    let (variant, sample, time_us) = (uint("variant")?, uint("sample")?, uint("time_us")?);
    let sim_pass = boolean("sim_pass")?;
    let f_g = float("f_g")?;
    let (selected, functional, keys_ok) =
        (boolean("selected")?, boolean("functional")?, boolean("keys_ok")?);
    let fc = boolean("fc")?;
    let (epsilon, source_epsilon) = (float("epsilon")?, float("source_epsilon")?);
    let (align_error, warp_error) = (float("align_error")?, float("warp_error")?);
    let (errors, weights) = (floats("judge_errors")?, floats("judge_weights")?);
    let (category, source_object, source_grasp, target_object) =
        (category?, source_object?, source_grasp?, target_object?);
    let (method, stage, status, message) = (method?, stage?, status?, message?);
    for i in 0..batch.num_rows() {
        let owned = |v: &[Option<String>]| v[i].clone().unwrap_or_default();

        rows.push(StoredRow {
            category: owned(&category),
            source_object: owned(&source_object),
            source_grasp: owned(&source_grasp),
            target_object: owned(&target_object),
            method: parsed("method", &method, i)?,
            variant: variant[i],
            stage: parsed("stage", &stage, i)?,
            sample: sample[i],
            status: parsed("status", &status, i)?,
            message: message[i].clone(),
            selected: selected[i].unwrap_or(false),
            fc: fc[i].unwrap_or(false),
            epsilon: epsilon[i],
            f_g: f_g[i],
            source_epsilon: source_epsilon[i],
            functional: functional[i],
            keys_ok: keys_ok[i],
            judge_errors: errors[i].clone(),
            judge_weights: weights[i].iter().map(|w| w.unwrap_or(0.0)).collect(),
            align_error: align_error[i],
            warp_error: warp_error[i],
            time_us: time_us[i],
            sim_pass: sim_pass[i],
            hand_pose: poses[i],
            joints: joints[i].iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
            contact_links: contact_links[i].clone(),
            contact_points: contact_points[i].clone(),
            contact_normals: contact_normals[i].clone(),
            warped_links: warped_links[i].clone(),
            warped_points: warped_points[i].clone(),
            warped_normals: warped_normals[i].clone(),
        });
    }
    Ok(())
}
