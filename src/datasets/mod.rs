//! Procedural object categories whose every surface point knows where it corresponds on every
//! other member of its category: an automatic judge for warping and functional grasps.
//!
//! A category ([`Category`]) is a template (a smooth union of named parts, meshed once by
//! [`surface_nets()`]) and a family of smooth deformations with bounded parameters (part
//! proportions, cross-section shape, bend, taper, twist). An [`Instance`] is the template
//! deformed by sampled parameters and placed in a random rigid pose; each of its vertices carries
//! its part label and its canonical (template) position as the vertex attributes `part`, `cx`,
//! `cy`, `cz`. [`GroundTruth`] maps points between instances through those attributes.

mod categories;
mod category;
mod correspond;
mod deform;
mod folder;
mod instance;
mod manifest;
mod sdf;
mod surface_nets;
mod template;

pub use categories::CATEGORIES;
pub use category::{Category, GLOBAL_PARAMETERS, ParameterRange, Symmetry};
pub use correspond::{GroundTruth, SurfacePoint};
pub use folder::{CategoryInstances, load_dataset_folder};
pub use instance::{Instance, InstanceInfo, generate_instance};
pub use manifest::{DatasetManifest, DatasetSet};
pub use surface_nets::surface_nets;
pub use template::{Template, template};

/// The category called `name`, or an error listing the known ones.
pub fn category(name: &str) -> crate::Result<&'static Category> {
    CATEGORIES.iter().find(|c| c.name == name).ok_or_else(|| crate::Error::InvalidParameter {
        name: "category",
        detail: format!(
            "{name:?} is not a category; known: {}",
            CATEGORIES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
        ),
    })
}
