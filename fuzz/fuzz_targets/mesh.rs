//! The mesh readers on arbitrary bytes: the first byte picks OBJ, STL (binary or ASCII, told
//! apart by content) or PLY (ASCII or binary), the rest is the file. An error or a valid mesh
//! (finite vertices, at least one triangle), never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use warpgrasp::io::{LoadOptions, MeshFormat, load_mesh_from_bytes};

fuzz_target!(|data: &[u8]| {
    let Some((&pick, file)) = data.split_first() else { return };
    let format = [MeshFormat::Obj, MeshFormat::Stl, MeshFormat::Ply][usize::from(pick % 3)];
    let name = std::path::Path::new("fuzz-input");
    if let Ok(mesh) = load_mesh_from_bytes(file, format, name, &LoadOptions::default()) {
        assert!(mesh.vertices().iter().all(|p| p.iter().all(|c| c.is_finite())));
        assert!(!mesh.triangles().is_empty());
    }
});
