//! Source contacts: where the source grasp touches the source object, and with what.

use std::path::Path;

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::Result;

fn one() -> f64 {
    1.0
}

/// A contact of the source grasp, in the source object frame: the point (m), the object's
/// outward normal, the hand link that touched it (if known) and its weight kappa.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceContact {
    /// The contact point (m).
    pub point: Point3<f64>,
    /// The object's outward normal there (normalised on use).
    pub normal: Vector3<f64>,
    /// The hand link that made the contact.
    #[serde(default)]
    pub link: Option<String>,
    /// The weight kappa of eqs. 7 and 9. Default 1.
    #[serde(default = "one")]
    pub weight: f64,
}

/// Reads source contacts as a JSON list of `{"point": [x, y, z], "normal": [x, y, z], "link":
/// "name", "weight": 1.0}` (link and weight optional).
pub fn load_source_contacts(path: impl AsRef<Path>) -> Result<Vec<SourceContact>> {
    crate::io::load_json(
        path.as_ref(),
        "contacts",
        r#"a list of {"point": [x, y, z], "normal": [x, y, z], "link": "...", "weight": 1.0}"#,
    )
}
