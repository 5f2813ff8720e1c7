//! The contacts JSON reader from arbitrary bytes: an error naming the file, or contacts with
//! finite values, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("warpgrasp-fuzz-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("contacts.json");
    std::fs::write(&path, data).unwrap();
    let _ = warpgrasp::io::load_contacts(&path);
    let _ = warpgrasp::warp::load_source_contacts(&path);
});
