//! Cross-check of epsilon, volume and force closure against SciPy's ConvexHull, an independent
//! implementation (tests/scipy_hull.py). scripts/setup.sh installs NumPy and SciPy; without them
//! this test fails and says so.

use std::path::Path;
use std::process::Command;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
use warpgrasp::io::{LoadOptions, load_mesh};
use warpgrasp::quality::{
    Contact, QualityConfig, Wrench, WrenchFrame, epsilon, force_closure, hull_quality,
    primitive_wrenches,
};

#[derive(serde::Deserialize)]
struct Reference {
    epsilon: f64,
    volume: f64,
    inside: bool,
}

fn scipy(sets: &[Vec<Wrench>]) -> Vec<Reference> {
    let dir = tempfile::tempdir().unwrap();
    let (input, output) = (dir.path().join("sets.json"), dir.path().join("out.json"));
    let sets: Vec<Vec<[f64; 6]>> =
        sets.iter().map(|s| s.iter().map(|w| (*w).into()).collect()).collect();
    std::fs::write(&input, serde_json::to_string(&serde_json::json!({ "sets": sets })).unwrap())
        .unwrap();
    let python = crate::common::python().map_or("python3".into(), |p| p.display().to_string());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scipy_hull.py");
    let run = Command::new(&python).arg(&script).arg(&input).arg(&output).output();
    let run = run.unwrap_or_else(|e| panic!("cannot run {python}: {e}; run scripts/setup.sh"));
    assert!(
        run.status.success(),
        "the SciPy reference failed (run scripts/setup.sh to install NumPy and SciPy):\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap()
}

fn random_sets() -> Vec<Vec<Wrench>> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    (0..200)
        .map(|i| {
            let n = rng.random_range(10..80);
            // A third of the sets are shifted so that the origin is often outside.
            let shift = if i % 3 == 0 { rng.random_range(0.0..1.5) } else { 0.0 };
            (0..n)
                .map(|_| {
                    Wrench::from_fn(|row, _| {
                        rng.random_range(-1.0..1.0) + if row == 0 { shift } else { 0.0 }
                    })
                })
                .collect()
        })
        .collect()
}

fn mesh_sets() -> Vec<Vec<Wrench>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut meshes = vec![root.join("datasets/demo/bottle.obj")];
    // Where ../shared/ is absent, a failure unless WARPGRASP_NO_SHARED is set.
    if let Some(drill) = crate::common::shared("objects/ycb/035_power_drill/nontextured.ply") {
        meshes.push(drill);
    }
    let mut sets = Vec::new();
    for (m, path) in meshes.iter().enumerate() {
        let mesh = load_mesh(path, &LoadOptions::default()).unwrap();
        let frame = WrenchFrame::of(&mesh.mass_properties());
        for seed in 0..25 {
            let count = 3 + (seed as usize % 13); // 3 to 15 contacts
            let config =
                SamplingConfig { size: SampleSize::Count(count), seed: 100 * m as u64 + seed };
            let contacts: Vec<Contact> = sample_surface(&mesh, &config)
                .unwrap()
                .surflets
                .iter()
                .map(|&s| Contact::from(s))
                .collect();
            let mut wrenches = Vec::new();
            primitive_wrenches(&contacts, &frame, &QualityConfig::default(), &mut wrenches);
            sets.push(wrenches);
        }
    }
    sets
}

#[test]
fn epsilon_volume_and_force_closure_match_scipy() {
    let sets: Vec<_> = random_sets().into_iter().chain(mesh_sets()).collect();
    let reference = scipy(&sets);
    let (mut fc_sets, mut not_fc) = (0, 0);
    for (i, (set, r)) in sets.iter().zip(&reference).enumerate() {
        let hull = hull_quality(set).unwrap();
        let fc = force_closure(set);
        assert_eq!(fc.fc, r.inside, "set {i}: LP says {fc:?}, SciPy's hull says {}", r.inside);
        assert!(
            (hull.volume / r.volume - 1.0).abs() < 1e-9,
            "set {i}: volume {} vs {}",
            hull.volume,
            r.volume
        );
        if r.inside {
            fc_sets += 1;
            assert!(
                (hull.epsilon / r.epsilon - 1.0).abs() < 1e-9,
                "set {i}: {} vs {}",
                hull.epsilon,
                r.epsilon
            );
            let fast = epsilon(set).unwrap();
            assert!(
                (fast / r.epsilon - 1.0).abs() < 1e-9,
                "set {i}: subset {fast} vs {}",
                r.epsilon
            );
        } else {
            not_fc += 1;
        }
    }
    // Both outcomes must be exercised for the agreement to mean anything.
    assert!(fc_sets > 50 && not_fc > 20, "{fc_sets} FC and {not_fc} non-FC sets");
}
