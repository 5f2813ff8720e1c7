//! The real scanned YCB meshes in ../shared/objects/ycb/ (CC-BY 4.0) load from both PLY and STL
//! with the same triangle counts. Skipped, with a printed reason, where shared/ is absent.

use std::path::{Path, PathBuf};

use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
use warpgrasp::io::{LoadOptions, load_mesh};

const OBJECTS: [&str; 7] = [
    "006_mustard_bottle",
    "019_pitcher_base",
    "021_bleach_cleanser",
    "022_windex_bottle",
    "025_mug",
    "035_power_drill",
    "048_hammer",
];

fn ycb_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/objects/ycb");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: {} not found (the YCB meshes live in shared/)", dir.display());
        None
    }
}

#[test]
fn all_seven_load_from_ply_and_stl_with_the_same_triangles() {
    let Some(dir) = ycb_dir() else { return };
    for object in OBJECTS {
        let load = |ext: &str| {
            let path = dir.join(object).join(format!("nontextured.{ext}"));
            load_mesh(&path, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
        };
        let (ply, stl) = (load("ply"), load("stl"));
        assert_eq!(ply.triangles().len(), stl.triangles().len(), "{object}");
        assert!(ply.triangles().len() > 16_000, "{object}");
        let (mp, ms) = (ply.mass_properties(), stl.mass_properties());
        // STL stores f32 like the PLY: the same surface up to rounding.
        assert!((mp.area / ms.area - 1.0).abs() < 1e-5, "{object}: {} vs {}", mp.area, ms.area);
        assert!((mp.volume / ms.volume - 1.0).abs() < 1e-5, "{object}");
        // Household objects: between 3 cm and 40 cm across, positive volume once oriented.
        let size = mp.bounds.size().max();
        assert!((0.03..0.4).contains(&size), "{object}: {size} m");
        assert!(mp.volume > 0.0, "{object}");
        assert!(ply.attribute("nx").is_some(), "{object}: PLY normals are read as attributes");
    }
}

#[test]
fn sampled_normals_agree_with_the_scanned_vertex_normals() {
    // The scans ship their own per-vertex normals (nx, ny, nz): an independent check that the
    // face orientation, and so the surflet normals, point outward.
    let Some(dir) = ycb_dir() else { return };
    for object in OBJECTS {
        let mesh =
            load_mesh(dir.join(object).join("nontextured.ply"), &LoadOptions::default()).unwrap();
        let config = SamplingConfig { size: SampleSize::Count(2000), seed: 1 };
        let samples = sample_surface(&mesh, &config).unwrap();
        let normals: Vec<_> =
            ["nx", "ny", "nz"].iter().map(|a| samples.interpolate(&mesh, a).unwrap()).collect();
        let agree = samples
            .surflets
            .iter()
            .enumerate()
            .filter(|&(i, s)| {
                s.normal.x * normals[0][i] + s.normal.y * normals[1][i] + s.normal.z * normals[2][i]
                    > 0.0
            })
            .count();
        assert!(
            agree as f64 > 0.97 * samples.surflets.len() as f64,
            "{object}: {agree} of 2000 agree"
        );
    }
}

/// `datasets/ycb.toml` (the default set's source grasps onto the YCB scans, every target a
/// `nontextured.ply` in its own folder) loads with the targets named by their folders, and a
/// reduced run of its mug and bottle transfers gives rows for every target, none failed, the
/// two bottles' rows their own.
#[test]
fn the_ycb_manifest_names_its_targets_by_folder_and_transfers_onto_the_scans() {
    if ycb_dir().is_none() {
        return;
    }
    use warpgrasp::pipeline::{GenerateOptions, Shard, ValidateMode, generate, load_manifest};
    let mut manifest = load_manifest(crate::common::repo("datasets/ycb.toml")).unwrap();
    let names: Vec<&str> = manifest.targets.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "025_mug",
            "035_power_drill",
            "006_mustard_bottle",
            "021_bleach_cleanser",
            "048_hammer",
            "022_windex_bottle"
        ]
    );
    let keep = |category: &str| category == "mug" || category == "bottle";
    manifest.sources.retain(|s| keep(&s.category));
    manifest.targets.retain(|t| keep(&t.category));
    manifest.parameters.variants = 1;
    manifest.parameters.pose_samples = 3;
    manifest.parameters.realignments = 1;
    manifest.parameters.validate = ValidateMode::None;
    let dir = tempfile::tempdir().unwrap();
    let options =
        GenerateOptions { out: dir.path().into(), shard: Shard::ALL, resume: false, threads: None };
    let summary = generate(&manifest, &options, &|_| {}).unwrap();
    assert_eq!(summary.failed, 0, "{summary:?}");
    let rows = warpgrasp::output::read_rows(dir.path()).unwrap();
    for target in ["025_mug", "006_mustard_bottle", "021_bleach_cleanser"] {
        assert!(rows.iter().any(|r| r.target_object == target), "{target}");
    }
    let poses = |target: &str| -> Vec<[u64; 7]> {
        rows.iter()
            .filter(|r| r.target_object == target)
            .map(|r| r.hand_pose.map(f64::to_bits))
            .collect()
    };
    assert_ne!(poses("006_mustard_bottle"), poses("021_bleach_cleanser"));
}
