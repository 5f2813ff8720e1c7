//! Grasp recipes (`RECIPE.toml`): a source grasp described in a category's canonical part terms,
//! which `warpgrasp author` turns into a concrete source grasp on one instance.
//!
//! ```toml
//! # Trigger grasp: the index fingertip on the trigger, the other fingers round the grip.
//! hand = "../hands/dlr_hit2/dlr_hit2.toml"   # relative to this file
//! object = "../default/drill_00.ply"         # optional: a dataset instance (PLY + JSON sidecar)
//!
//! [[contact]]
//! link = "index_distal"     # the hand link that should touch
//! part = "trigger"          # the category part it should touch
//! at = [0.012, 0.0, 0.152]  # canonical frame (m): the part's surface point nearest to this
//! weight = 3.0              # kappa; default 1
//! key = true                # the judge requires this link on this part; default false
//! ```

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::Deserialize;

use crate::error::{Error, Result};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecipeFile {
    hand: String,
    #[serde(default)]
    object: Option<String>,
    #[serde(default)]
    contact: Vec<ContactFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    link: String,
    part: String,
    at: [f64; 3],
    #[serde(default = "one")]
    weight: f64,
    #[serde(default)]
    key: bool,
}

fn one() -> f64 {
    1.0
}

/// One contact of a recipe.
#[derive(Debug, Clone, PartialEq)]
pub struct RecipeContact {
    /// The hand link that should touch.
    pub link: String,
    /// The category part it should touch.
    pub part: String,
    /// Where, in the canonical frame (m): the part's surface point nearest to this.
    pub at: Point3<f64>,
    /// Its weight kappa.
    pub weight: f64,
    /// Whether the judge requires this link on this part.
    pub key: bool,
}

/// A grasp recipe, paths resolved against its folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    /// The file it was read from.
    pub path: PathBuf,
    /// The hand description.
    pub hand: PathBuf,
    /// The source object: a dataset instance's PLY (its sidecar is the `.json` beside it), if
    /// the recipe names one (a recipe for several instances leaves it to the caller).
    pub object: Option<PathBuf>,
    /// The contacts, at least one.
    pub contacts: Vec<RecipeContact>,
}

/// Reads a recipe. Errors name the file and the contact at fault.
pub fn load_recipe(path: impl AsRef<Path>) -> Result<Recipe> {
    load_recipe_at(path.as_ref())
}

// The body, not generic over the path type: compiled once, here, not again in every
// crate that calls it.
fn load_recipe_at(path: &Path) -> Result<Recipe> {
    let file: RecipeFile = crate::io::load_toml(path, "recipe")?;
    let bad = |detail: String| Error::InvalidFile { path: path.into(), kind: "recipe", detail };
    if file.contact.is_empty() {
        return Err(bad("it has no [[contact]]; give at least one".into()));
    }
    for (i, c) in file.contact.iter().enumerate() {
        if !c.at.iter().all(|v| v.is_finite()) {
            return Err(bad(format!("contact {} ({}): `at` is not finite", i + 1, c.link)));
        }
        if !(c.weight.is_finite() && c.weight > 0.0) {
            return Err(bad(format!(
                "contact {} ({}): weight {} must be positive",
                i + 1,
                c.link,
                c.weight
            )));
        }
        if file.contact[..i].iter().any(|d| d.link == c.link) {
            return Err(bad(format!(
                "contact {}: link {:?} appears twice; give each link one contact",
                i + 1,
                c.link
            )));
        }
    }
    let folder = path.parent().unwrap_or(Path::new("."));
    Ok(Recipe {
        path: path.into(),
        hand: folder.join(&file.hand),
        object: file.object.map(|o| folder.join(o)),
        contacts: file
            .contact
            .into_iter()
            .map(|c| RecipeContact {
                link: c.link,
                part: c.part,
                at: Point3::from(c.at),
                weight: c.weight,
                key: c.key,
            })
            .collect(),
    })
}
