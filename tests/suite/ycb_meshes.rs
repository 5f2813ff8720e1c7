//! The real scanned YCB meshes in ../shared/objects/ycb/ (CC-BY 4.0) load from both PLY and STL
//! with the same triangle counts. Where shared/ is absent they fail, unless `WARPGRASP_NO_SHARED` is set.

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

/// The YCB meshes' folder; where it is absent, a failure, or `None` with `WARPGRASP_NO_SHARED`
/// set.
fn ycb_dir() -> Option<PathBuf> {
    crate::common::shared("objects/ycb")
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
        assert!(rows.iter().any(|r| r.key.pair.target_object == target), "{target}");
    }
    let poses = |target: &str| -> Vec<[u64; 7]> {
        rows.iter()
            .filter(|r| r.key.pair.target_object == target)
            .map(|r| r.hand_pose.map(f64::to_bits))
            .collect()
    };
    assert_ne!(poses("006_mustard_bottle"), poses("021_bleach_cleanser"));

    // The labelled scans' key-contact verdicts, against a brute-force reference: a key holds
    // when a contact on its link has, as its nearest vertex of the scan, one its sidecar labels
    // with the key's part (the source grasps' keys: body grasps the middle fingertip on the
    // body, the mug's handle grasp the index fingertip on the handle, the neck grasp the index
    // fingertip on the neck).
    let mut judged = 0;
    for target in &manifest.targets {
        let parts = target.parts.as_ref().expect("every YCB target is labelled");
        let labels = warpgrasp::io::load_part_labels(parts).unwrap();
        let raw_vertices = load_mesh(&target.mesh, &LoadOptions::default()).unwrap();
        let vertices = raw_vertices.vertices();
        assert_eq!(vertices.len(), labels.vertex_parts.len(), "no vertex of the scans is dropped");
        for r in rows.iter().filter(|r| r.key.pair.target_object == target.name) {
            assert_eq!(r.functional, None, "{target:?}: no ground truth, no functional verdict");
            if r.joints.is_empty() || r.contact_links.is_empty() {
                continue;
            }
            let (link, part) = match r.key.pair.source_grasp.as_str() {
                "handle" => ("index_distal", "handle"),
                "neck" => ("index_distal", "neck"),
                _ => ("middle_distal", "body"),
            };
            let expected = r.contact_links.iter().zip(&r.contact_points).any(|(l, p)| {
                let p = nalgebra::Point3::from(*p);
                let nearest = (0..vertices.len())
                    .min_by(|&a, &b| {
                        (vertices[a] - p)
                            .norm_squared()
                            .total_cmp(&(vertices[b] - p).norm_squared())
                    })
                    .unwrap();
                l == link && labels.parts[labels.vertex_parts[nearest] as usize] == part
            });
            assert_eq!(
                r.keys_ok,
                Some(expected),
                "{} {}: {r:?}",
                target.name,
                r.key.pair.source_grasp
            );
            judged += 1;
        }
    }
    assert!(judged > 20, "{judged} rows judged");

    // The report says that nothing is judged functional, and leaves out the tables that could
    // only count zeros; it counts the stable selected grasps as the rows have them.
    let evaluation = warpgrasp::eval::evaluate(&rows, &Default::default());
    let report = tempfile::tempdir().unwrap();
    warpgrasp::eval::write_report(&evaluation, Path::new("ycb.toml"), &[], report.path(), None)
        .unwrap();
    let text = std::fs::read_to_string(report.path().join("report.md")).unwrap();
    use warpgrasp::replan::{Method, Status};
    let stable = |method: Method| {
        rows.iter()
            .filter(|r| r.selected && r.key.method == method && r.status == Status::Ok)
            .count()
    };
    let transfers = evaluation.transfers.len();
    let line = format!(
        "Stable (collision-free force closure) selected grasps: {}/{transfers} with warps, \
         {}/{transfers} naive",
        stable(Method::Warped),
        stable(Method::Naive)
    );
    assert!(text.contains("No target has ground truth") && text.contains(&line), "{text}");
    assert!(!text.contains("All categories:") && !text.contains("**Table I:"), "{text}");
    assert!(text.contains("**Table III:") && text.contains("| with warps, stable |"), "{text}");
    assert!(!text.contains("| with warps |") && !text.contains("functional and holds"), "{text}");
    let keys = text.split("Key contacts on their parts").nth(1).expect("the key-contact table");
    assert!(keys.contains("| with warps, selected grasp |"), "{keys}");
}

/// A part-label sidecar that does not fit its mesh (too few vertices, a part index without a
/// name) is a clear error naming the file.
#[test]
fn a_sidecar_that_does_not_fit_is_refused_naming_it() {
    let Some(dir) = ycb_dir() else { return };
    let mug = dir.join("025_mug/nontextured.ply");
    let tmp = tempfile::tempdir().unwrap();
    let short = tmp.path().join("short.json");
    std::fs::write(&short, r#"{"parts": ["body"], "vertex_parts": [0, 0, 0]}"#).unwrap();
    let error =
        warpgrasp::io::load_labelled_mesh(&mug, &short, &LoadOptions::default()).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("short.json") && message.contains("labels 3 vertices"), "{message}");
    let bad = tmp.path().join("bad.json");
    std::fs::write(&bad, r#"{"parts": ["body"], "vertex_parts": [0, 1]}"#).unwrap();
    let message = warpgrasp::io::load_part_labels(&bad).unwrap_err().to_string();
    assert!(message.contains("bad.json") && message.contains("vertex 1 has part 1"), "{message}");
}
