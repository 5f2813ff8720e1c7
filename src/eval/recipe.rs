//! Grasp recipes (`RECIPE.toml`): a source grasp described in a category's canonical part terms,
//! which `warpgrasp author` turns into a concrete source grasp on one instance.
//!
//! ```toml
//! # Trigger grasp: the index fingertip on the trigger, the other fingers round the grip.
//! hand = "../hands/dlr_hit2/dlr_hit2.toml"   # relative to this file; `author --hand` overrides
//! object = "../default/drill_00.ply"         # optional: a dataset instance (PLY + JSON sidecar)
//!
//! [[contact]]
//! finger = "index"          # the role that should touch: a finger of the hand description
//! segment = "distal"        # and its proximal, medial or distal segment (or `link = "..."`,
//!                           # or `palm = true` for the palm)
//! part = "trigger"          # the category part it should touch
//! at = [0.012, 0.0, 0.152]  # canonical frame (m): the part's surface point nearest to this
//! weight = 3.0              # kappa; default 1
//! key = true                # the judge requires this link on this part; default false
//! ```
//!
//! A contact names a role (finger and segment), which every hand maps to its own link, so one
//! recipe authors a source grasp for any hand; or the palm (`palm = true`), which every hand
//! has; or a link by name, for one hand only. A power grasp's recipe names the palm and the
//! proximal and medial segments where the object meets them, besides the fingertips. A role
//! whose finger the hand lacks (the little finger of a four-finger hand) is left out of that
//! hand's grasp, with its weight: the other contacts keep theirs, so the reach and the judge
//! weigh what remains as the recipe does; a key contact cannot be left out (authoring fails).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::hand::{Role, Segment};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecipeFile {
    #[serde(default)]
    hand: Option<String>,
    #[serde(default)]
    object: Option<String>,
    #[serde(default)]
    contact: Vec<ContactFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    #[serde(default)]
    link: Option<String>,
    #[serde(default)]
    finger: Option<String>,
    #[serde(default)]
    segment: Option<String>,
    #[serde(default)]
    palm: bool,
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

/// Which hand link a recipe contact is for.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ContactLink {
    /// A role, which each hand maps to its own link.
    Role(Role),
    /// The palm, whichever link each hand's description names.
    Palm,
    /// A link of one hand, by its URDF name.
    Link(String),
}

impl std::fmt::Display for ContactLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Role(role) => role.fmt(f),
            Self::Palm => f.write_str("palm"),
            Self::Link(name) => name.fmt(f),
        }
    }
}

/// One contact of a recipe.
#[derive(Debug, Clone, PartialEq)]
pub struct RecipeContact {
    /// The hand link that should touch.
    pub link: ContactLink,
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
    /// The hand description, if the recipe names one (`author --hand` may give another).
    pub hand: Option<PathBuf>,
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
    let mut contacts: Vec<RecipeContact> = Vec::new();
    for (i, c) in file.contact.into_iter().enumerate() {
        let link = match (c.link, c.finger, c.segment) {
            (None, None, None) if c.palm => ContactLink::Palm,
            _ if c.palm => {
                return Err(bad(format!(
                    "contact {}: `palm = true` names the palm; give no `finger`, `segment` or \
                     `link` with it",
                    i + 1
                )));
            }
            (Some(link), None, None) => ContactLink::Link(link),
            (None, Some(finger), Some(segment)) => {
                let segment: Segment =
                    segment.parse().map_err(|e: crate::hand::UnknownSegment| {
                        bad(format!("contact {}: {e}", i + 1))
                    })?;
                ContactLink::Role(Role { finger, segment })
            }
            _ => {
                return Err(bad(format!(
                    "contact {}: give either `finger` and `segment` (a role), `palm = true` \
                     or `link`",
                    i + 1
                )));
            }
        };
        if !c.at.iter().all(|v| v.is_finite()) {
            return Err(bad(format!("contact {} ({link}): `at` is not finite", i + 1)));
        }
        if !(c.weight.is_finite() && c.weight > 0.0) {
            return Err(bad(format!(
                "contact {} ({link}): weight {} must be positive",
                i + 1,
                c.weight
            )));
        }
        if contacts.iter().any(|d| d.link == link) {
            return Err(bad(format!(
                "contact {}: {link} appears twice; give each link one contact",
                i + 1
            )));
        }
        contacts.push(RecipeContact {
            link,
            part: c.part,
            at: Point3::from(c.at),
            weight: c.weight,
            key: c.key,
        });
    }
    let folder = path.parent().unwrap_or(Path::new("."));
    Ok(Recipe {
        path: path.into(),
        hand: file.hand.map(|h| folder.join(h)),
        object: file.object.map(|o| folder.join(o)),
        contacts,
    })
}
