//! Whole files in and out: TOML and JSON read into serde types with errors that name the file,
//! and atomic writes (a temporary file beside the target, renamed over it once complete), so
//! that a reader never sees half a file and an interrupted write loses nothing.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// Reads a TOML file into `T`. Errors name the file and what it should hold (`kind`); a parse
/// error keeps the parser's position on one line.
pub(crate) fn load_toml<T: DeserializeOwned>(path: &Path, kind: &'static str) -> Result<T> {
    let text =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
    toml::from_str(&text).map_err(|e| Error::InvalidFile {
        path: path.into(),
        kind,
        detail: e.to_string().trim().replace('\n', " "),
    })
}

/// Reads a JSON file into `T`. Errors name the file, say what it should hold (`kind`, `expected`)
/// and, for bad JSON, give the line and column.
pub(crate) fn load_json<T: DeserializeOwned>(
    path: &Path,
    kind: &'static str,
    expected: &str,
) -> Result<T> {
    let text =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
    serde_json::from_str(&text).map_err(|e| Error::InvalidFile {
        path: path.into(),
        kind,
        detail: format!("{e}; expected {expected}"),
    })
}

/// The temporary file an atomic write of `path` goes to: `.NAME.partial` beside it (a
/// dot-file, which pyarrow and pandas skip when they read a folder).
pub fn partial_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Writes `bytes` to [`partial_path`]`(path)`, then renames it over `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let temporary = partial_path(path);
    let written = std::fs::File::create(&temporary)
        .and_then(|mut file| file.write_all(bytes).and_then(|()| file.sync_all()))
        .and_then(|()| std::fs::rename(&temporary, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        Error::write(path, e)
    })
}
