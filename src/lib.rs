//! # warpgrasp
//!
//! Functional grasp databases for multi-fingered robot hands, after "Functional power grasps
//! transferred through warping and replanning": a grasp given on a source object is moved to
//! every other object of its category by aligning the two shapes, warping each contact onto the
//! target surface, and replanning a hand configuration that reaches the warped contacts.
//!
//! The library is organised as the pipeline's stages, top to bottom:
//!
//! - [`io`]: triangle meshes from OBJ, STL and PLY files, in metres; contact sets from JSON.
//! - [`geometry`]: meshes, mass properties, surflet sampling and nearest-neighbour search.
//! - [`warp`]: warping source contacts onto the target (Sec. II-B).
//! - [`hand`]: hand models from URDF, forward kinematics and Jacobians, collision, finger
//!   closing and collision removal.
//! - [`quality`]: friction cones, primitive wrenches, the force-closure test, Ferrari-Canny
//!   epsilon and wrench-space volume.
//! - [`output`]: the Parquet database of candidates.
//! - [`pipeline`]: the category-wide generator (`warpgrasp generate`).
//! - [`replan`]: grasp replanning (Sec. III, Algorithm 1) and the naive baseline.
//! - [`validate`]: physics validation of grasps with rapier (six-direction shake test).
//! - [`align`]: global alignment by surflet-pair pose clustering (Sec. II-A).
//! - [`datasets`]: procedural object categories with ground-truth correspondence.
//! - [`judge`]: the functional judge (does a grasp touch where the reference grasp does?).
//! - [`eval`]: source grasps authored from recipes, the paper's tables.
//! - [`diff`]: what changed between two databases (`warpgrasp diff`).
//! - [`render`]: software rendering of meshes to PNG.
//! - [`inspect`]: a summary of one mesh, as `warpgrasp inspect` prints it.
//! - [`contact_quality`]: the quality of one contact set on one object, as `warpgrasp quality`
//!   prints it.
//!
//! Units are metres and radians throughout, in `f64`.
//!
//! ## Example
//!
//! Load a mesh, sample surflets at the paper's density and find the exact nearest surflet under
//! the paper's surflet distance (eq. 2):
//!
//! ```
//! use warpgrasp::geometry::{SamplingConfig, SurfletCloud, sample_surface};
//! use warpgrasp::io::{LoadOptions, Units, load_mesh};
//!
//! let options = LoadOptions { units: Units::Centimetres, ..Default::default() };
//! let mesh = load_mesh("tests/fixtures/cube.obj", &options)?; // a 1 cm cube: 113 surflets
//! let cloud = SurfletCloud::new(sample_surface(&mesh, &SamplingConfig::default())?.surflets);
//! let query = cloud.surflets()[0];
//! let nearest = cloud.nearest_surflet(&query).expect("the cloud is not empty");
//! assert_eq!(nearest.distance, 0.0);
//! # Ok::<(), warpgrasp::Error>(())
//! ```

#![warn(missing_docs)]

pub mod align;
pub mod contact_quality;
pub mod datasets;
pub mod diff;
pub mod error;
pub mod eval;
pub mod geometry;
pub mod hand;
pub mod inspect;
pub mod io;
pub mod judge;
mod named;
pub use named::UnknownName;
pub mod output;
pub mod pipeline;
pub mod profile;
pub mod quality;
pub mod render;
pub mod replan;
pub mod validate;
pub mod warp;

pub use error::{Error, MeshError, MeshFormat, Result};
