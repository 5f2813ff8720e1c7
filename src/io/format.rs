//! Which reader a file goes to. ([`MeshFormat`] itself is defined beside the error that names
//! it, `error.rs`, the lowest layer, so that the error type imports nothing above it.)

use std::path::Path;

use crate::error::{Error, MeshFormat, Result};

impl MeshFormat {
    /// The format for a path's extension (case-insensitive), or [`Error::UnknownFormat`].
    pub fn from_path(path: &Path) -> Result<Self> {
        let extension =
            path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
        match extension.as_str() {
            "obj" => Ok(Self::Obj),
            "stl" => Ok(Self::Stl),
            "ply" => Ok(Self::Ply),
            _ => Err(Error::UnknownFormat { path: path.to_path_buf(), extension }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_picks_the_format_case_insensitively() {
        assert_eq!(MeshFormat::from_path(Path::new("a/b.OBJ")).unwrap(), MeshFormat::Obj);
        assert_eq!(MeshFormat::from_path(Path::new("x.stl")).unwrap(), MeshFormat::Stl);
        assert_eq!(MeshFormat::from_path(Path::new("x.Ply")).unwrap(), MeshFormat::Ply);
    }

    #[test]
    fn unknown_or_missing_extension_is_an_error_naming_the_file() {
        for name in ["mesh.off", "mesh"] {
            let message = MeshFormat::from_path(Path::new(name)).unwrap_err().to_string();
            assert!(message.starts_with(name), "{message}");
            assert!(message.contains(".obj, .stl and .ply"), "{message}");
        }
    }
}

/// What a mesh reader found malformed, in the parser's words (on one line where it is a
/// third-party message).
#[derive(Debug)]
pub(super) struct Malformed(pub(super) String);

impl From<String> for Malformed {
    fn from(detail: String) -> Self {
        Self(detail)
    }
}

impl From<&str> for Malformed {
    fn from(detail: &str) -> Self {
        Self(detail.into())
    }
}
