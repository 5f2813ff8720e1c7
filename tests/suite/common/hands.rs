//! Hands for the tests: the repository's DLR/HIT II hand, and small hands a test writes from
//! its own URDF and description.

use std::path::Path;

use warpgrasp::hand::{Hand, load_hand_description};

use super::repo;

/// The DLR/HIT II hand of `datasets/hands/`.
pub fn dlr() -> Hand {
    load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap()
}

/// The hand of `urdf` and `description` (whose `urdf` names `NAME.urdf`), written into `dir`
/// as `NAME.urdf` and `NAME.toml` and loaded.
pub fn write_hand(dir: &Path, name: &str, urdf: &str, description: &str) -> Hand {
    std::fs::write(dir.join(format!("{name}.urdf")), urdf).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, description).unwrap();
    load_hand_description(path).unwrap()
}
