//! The category-wide generator: a manifest's units (source grasp x target object x method) fanned
//! out on rayon's work-stealing pool (variants of a unit in parallel too), rows streamed over a
//! bounded crossbeam channel to one writer, per-unit checkpoints for resumption, one Parquet part
//! file per shard. The only module that uses rayon and crossbeam.

mod configs;
mod hash;
mod manifest;
mod metadata;
mod names;
mod plan;
mod prepare;
mod request;
mod run;
mod shared;
mod transfer;
mod truth;

pub use configs::{StageConfigs, ValidationPlan};
pub use hash::stable_hash;
pub use manifest::{
    ApproachMode, EarlyStop, GenerateManifest, Parameters, Physics, RemovalMode, SourceObject,
    TargetObject, ValidateMode, load_manifest,
};
pub use metadata::{
    Catalogue, FRICTION, JOINT_NAMES, PHYSICS, RunMetadata, VALIDATE, VALIDATE_LIMIT, joint_names,
    keys, metadata_value, read_catalogue,
};
pub use names::unique_names;
pub use plan::{Plan, Shard, ShardError, Unit};
pub use request::{TransferReport, TransferRequest};
pub use run::{GenerateOptions, Generation, PerMethod, Summary, UnitReport, generate};
pub use transfer::{Transfer, VariantRun, transfer_one};
