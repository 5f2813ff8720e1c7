//! Reading input files (triangle meshes, contact sets as JSON, TOML and JSON settings) and
//! writing meshes as PLY, every output file atomically.
//!
//! [`load_mesh`] picks the reader by the file's extension: Wavefront OBJ (through `tobj`), STL in
//! its binary and ASCII forms (through `stl_io`), and PLY in its ASCII and binary forms (through
//! `ply-rs-bw`, with every extra per-vertex property kept as a named attribute). Coordinates are
//! scaled to metres by [`LoadOptions::units`] and faces are oriented outward by default.
//!
//! This is the only module that touches the file-format crates.

mod contacts;
mod files;
mod format;
mod load;
mod obj;
mod options;
mod parts;
mod ply;
mod ply_write;
mod stl;

pub use crate::error::MeshFormat;
pub use contacts::load_contacts;
pub(crate) use files::{load_json, load_toml};
pub use files::{partial_path, write_atomically};
pub use load::{load_mesh, load_mesh_from_bytes};
pub use options::{LoadOptions, Orientation, Units, UnknownUnit};
pub use parts::{PartLabels, load_labelled_mesh, load_part_labels};
pub use ply_write::write_ply;
