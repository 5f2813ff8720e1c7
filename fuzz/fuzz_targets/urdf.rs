//! A URDF plus hand sidecar from arbitrary bytes (split at the first NUL: URDF, then TOML):
//! an error naming the file, or a hand, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let (urdf, sidecar) = (&data[..split], data.get(split + 1..).unwrap_or(&[]));
    let dir = tempfile_dir();
    std::fs::write(dir.join("hand.urdf"), urdf).unwrap();
    let _ = warpgrasp::hand::load_hand(dir.join("hand.urdf"));
    let mut description = b"urdf = \"hand.urdf\"\n".to_vec();
    description.extend_from_slice(sidecar);
    std::fs::write(dir.join("hand.toml"), description).unwrap();
    let _ = warpgrasp::hand::load_hand_description(dir.join("hand.toml"));
});

/// One scratch folder per process.
fn tempfile_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("warpgrasp-fuzz-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
