//! The TOML inputs (source grasp, generation manifest, recipe) from arbitrary bytes: an error
//! naming the file and the key, or a value, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("warpgrasp-fuzz-toml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("input.toml");
    std::fs::write(&path, data).unwrap();
    let _ = warpgrasp::replan::load_source_grasp(&path);
    let _ = warpgrasp::pipeline::load_manifest(&path);
    let _ = warpgrasp::eval::load_recipe(&path);
});
