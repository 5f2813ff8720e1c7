//! Contact sets as JSON: `[{"point": [x, y, z], "normal": [x, y, z]}, ...]`, in the object frame
//! (m), with outward normals.

use std::path::Path;

use super::files::load_json;
use crate::error::Result;
use crate::quality::Contact;

/// Reads a JSON list of contacts (see the module docs). Errors name the file and, for bad JSON,
/// the line and column.
pub fn load_contacts(path: impl AsRef<Path>) -> Result<Vec<Contact>> {
    load_json(path.as_ref(), "contacts", r#"a list of {"point": [x, y, z], "normal": [x, y, z]}"#)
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
