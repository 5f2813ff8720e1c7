//! Helpers shared by the integration tests (each test crate uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;

/// `path` inside the repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// [`repo`] as a string, for manifests and command lines.
pub fn repo_str(path: &str) -> String {
    repo(path).display().to_string()
}

/// Every float in `column` (plain, list or fixed-size list of float64), nulls skipped.
pub fn floats(column: &ArrayRef) -> Vec<f64> {
    match column.data_type() {
        DataType::Float64 => column.as_primitive::<Float64Type>().iter().flatten().collect(),
        DataType::List(_) => floats(column.as_list::<i32>().values()),
        DataType::FixedSizeList(..) => floats(column.as_fixed_size_list().values()),
        _ => Vec::new(),
    }
}
