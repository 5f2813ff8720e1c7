//! Helpers shared by the integration tests' modules.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use arrow_array::cast::AsArray;
use arrow_array::types::Float64Type;
use arrow_array::{Array, ArrayRef};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

mod database;
mod hands;
pub use database::{Table, assert_same_rows, assert_same_tables, table};
pub use hands::{dlr, write_hand};

/// The `warpgrasp` binary run with `args` from the repository root, as a user runs it.
pub fn warpgrasp(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// `default` trials, or `full` when `WARPGRASP_FULL_TESTS` is set (to anything but `0`): the
/// statistical tests whose full counts take the longest run reduced in the default suite.
pub fn trials(default: usize, full: usize) -> usize {
    let full_run = std::env::var_os("WARPGRASP_FULL_TESTS").is_some_and(|v| v != "0");
    if full_run { full } else { default }
}

/// The Python with NumPy, SciPy, pandas, pyarrow and matplotlib that `scripts/setup.sh`
/// installs: `WARPGRASP_PYTHON` where that exists, else `target/pyenv/bin/python` where that
/// exists. Each test that needs it decides what its absence means.
pub fn python() -> Option<PathBuf> {
    let from_env = std::env::var_os("WARPGRASP_PYTHON").map(PathBuf::from);
    let local = repo("target/pyenv/bin/python");
    from_env.filter(|p| p.exists()).or_else(|| local.exists().then_some(local))
}

/// The opt-out of the tests that need `../shared/` (the real meshes and hands beside the
/// repository, which CI has): set to anything but `0`, a test that finds its file missing passes
/// without running, saying so; unset, it fails.
pub const NO_SHARED: &str = "WARPGRASP_NO_SHARED";

/// Whether the opt-out variable `var` is set (to anything but `0`).
pub fn opted_out(var: &str) -> bool {
    std::env::var_os(var).is_some_and(|v| v != "0")
}

/// What a test does when something it needs is `missing` (a sentence saying what and why):
/// fails, saying so and naming the opt-out `var`, unless `var` is set; then it prints that the
/// test did not run, and the caller returns.
pub fn unavailable(var: &str, missing: &str) {
    if opted_out(var) {
        eprintln!("not run: {missing} ({var} is set)");
    } else {
        panic!("{missing}; set {var}=1 to run the suite without the tests that need it");
    }
}

/// `path` inside `../shared/` beside the repository, where it exists; where it does not, the
/// test fails (see [`unavailable`]) unless [`NO_SHARED`] is set, and then this is `None`.
pub fn shared(path: &str) -> Option<PathBuf> {
    let full = repo("../shared").join(path);
    if full.exists() {
        return Some(full);
    }
    unavailable(NO_SHARED, &format!("{} is missing (it lives in ../shared/)", full.display()));
    None
}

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

/// Every float of the Parquet file at `path`, with the name of its column, nulls skipped.
pub fn file_floats(path: &Path) -> Vec<(String, f64)> {
    let file = std::fs::File::open(path).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file).unwrap().build().unwrap();
    let mut found = Vec::new();
    for batch in reader {
        let batch = batch.unwrap();
        for (field, column) in batch.schema().fields().iter().zip(batch.columns()) {
            found.extend(floats(column).into_iter().map(|v| (field.name().clone(), v)));
        }
    }
    found
}

/// A one-category `generate` manifest for tests, with the DLR/HIT hand.
pub struct TestManifest<'a> {
    /// The top-level seed; `None` for the default.
    pub seed: Option<u64>,
    /// The lines of `[parameters]`, verbatim.
    pub parameters: &'a str,
    /// The category of source and targets.
    pub category: &'a str,
    /// The source object's name and mesh path.
    pub source: (&'a str, String),
    /// The source grasps: name and file.
    pub grasps: Vec<(&'a str, String)>,
    /// The target mesh paths.
    pub targets: Vec<String>,
}

impl TestManifest<'_> {
    /// Writes the manifest as `dir/manifest.toml` and returns its path.
    pub fn write(&self, dir: &Path) -> PathBuf {
        let list = |items: Vec<String>| items.join(", ");
        let grasps = list(
            self.grasps.iter().map(|(n, f)| format!("{{ name = {n:?}, file = {f:?} }}")).collect(),
        );
        let targets = list(self.targets.iter().map(|t| format!("{t:?}")).collect());
        let seed = self.seed.map(|s| format!("seed = {s}\n")).unwrap_or_default();
        let text = format!(
            "hand = {hand:?}\n{seed}[parameters]\n{parameters}\n[[source]]\nname = {name:?}\n\
             category = {category:?}\nmesh = {mesh:?}\ngrasps = [{grasps}]\n[[target]]\n\
             category = {category:?}\nmeshes = [{targets}]\n",
            hand = repo_str("datasets/hands/dlr_hit2/dlr_hit2.toml"),
            parameters = self.parameters.trim(),
            name = self.source.0,
            category = self.category,
            mesh = self.source.1,
        );
        let path = dir.join("manifest.toml");
        std::fs::write(&path, text).unwrap();
        path
    }
}
