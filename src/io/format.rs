//! Which reader a file goes to.

use std::fmt;
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// A mesh file format warpgrasp reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    /// Wavefront OBJ (polygons are triangulated as fans).
    Obj,
    /// STL, binary or ASCII (told apart by content).
    Stl,
    /// Stanford PLY, ASCII or binary of either endianness.
    Ply,
}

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

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Obj => "OBJ",
            Self::Stl => "STL",
            Self::Ply => "PLY",
        })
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
