//! What several stages' benchmarks load: surflet clouds at the default density and the DLR/HIT
//! II hand with its collision shapes.

use std::path::Path;

use warpgrasp::geometry::{Mesh, SamplingConfig, SurfletCloud, sample_surface};
use warpgrasp::hand::{Hand, HandShapes, load_hand_description};

/// `mesh`'s surflets at the default density, sampled with `seed`.
pub fn cloud(mesh: &Mesh, seed: u64) -> SurfletCloud {
    SurfletCloud::new(
        sample_surface(mesh, &SamplingConfig { seed, ..Default::default() }).unwrap().surflets,
    )
}

/// The DLR/HIT II hand of `datasets/hands/` and its collision shapes.
pub fn dlr_hand() -> (Hand, HandShapes) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let hand = load_hand_description(root.join("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    (hand, shapes)
}
