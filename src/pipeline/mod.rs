//! The category-wide generator: a manifest's units (source grasp x target object x method) fanned
//! out on rayon's work-stealing pool (variants of a unit in parallel too), rows streamed over a
//! bounded crossbeam channel to one writer, per-unit checkpoints for resumption, one Parquet part
//! file per shard. The only module that uses rayon and crossbeam.

mod manifest;
mod metadata;
mod names;
mod prepare;
mod run;
mod shared;
mod transfer;
mod truth;
mod units;

pub use manifest::{
    EarlyStop, GenerateManifest, Parameters, Physics, SourceObject, TargetObject, ValidateMode,
    load_manifest,
};
pub use metadata::{
    Catalogue, FRICTION, JOINT_NAMES, PHYSICS, VALIDATE, VALIDATE_LIMIT, joint_names,
    metadata_value, read_catalogue, run_metadata,
};
pub use names::unique_names;
pub use run::{GenerateOptions, PerMethod, Summary, UnitReport, generate};
pub use transfer::{Transfer, VariantRun, transfer_one};
pub use units::{Shard, Unit, all_units, stable_hash};
