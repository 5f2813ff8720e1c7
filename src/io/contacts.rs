//! Contact sets as JSON: `[{"point": [x, y, z], "normal": [x, y, z]}, ...]`, in the object frame
//! (m), with outward normals.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};
use crate::quality::Contact;

/// Reads a JSON list of contacts (see the module docs). Errors name the file and, for bad JSON,
/// the line and column.
pub fn load_contacts(path: impl AsRef<Path>) -> Result<Vec<Contact>> {
    load_json(path.as_ref(), "contacts", r#"a list of {"point": [x, y, z], "normal": [x, y, z]}"#)
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_contact_list_and_rejects_bad_json_with_its_position() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("good.json");
        std::fs::write(&good, r#"[{"point": [0, 0, 0.1], "normal": [0, 0, 1]}]"#).unwrap();
        let contacts = load_contacts(&good).unwrap();
        assert_eq!(contacts.len(), 1);
        assert_eq!(contacts[0].point.z, 0.1);
        let bad = dir.path().join("bad.json");
        std::fs::write(&bad, "[{\"point\": [0, 0]}]").unwrap();
        let message = load_contacts(&bad).unwrap_err().to_string();
        assert!(message.contains("bad.json") && message.contains("line 1"), "{message}");
    }
}
