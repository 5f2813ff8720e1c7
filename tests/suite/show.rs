//! `warpgrasp show`: the .glb parses back as glTF with one named node per part, positions and
//! normals everywhere and bounds that hold the object and the hand; the PNG has the asked size,
//! is not empty, is the same bytes every time, and draws the object inside the region its
//! projected vertices span; `--sheet` writes a contact sheet.

use std::path::{Path, PathBuf};
use std::process::Command;

use warpgrasp::geometry::Aabb;
use warpgrasp::io::load_mesh;
use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};
use warpgrasp::render::{Camera, grasp_scene};

use crate::common::{TestManifest, repo_str};

/// A one-transfer database (the drill trigger grasp onto drill_03) in `dir`/db.
fn database(dir: &Path) -> PathBuf {
    let manifest = TestManifest {
        seed: None,
        parameters: "variants = 1\npose_samples = 6\nrealignments = 1\nnaive = false\nvalidate = \"none\"",
        category: "drill",
        source: ("drill_00", repo_str("datasets/default/drill_00.ply")),
        grasps: vec![("trigger", repo_str("datasets/grasps/drill_00_trigger.toml"))],
        targets: vec![repo_str("datasets/default/drill_03.ply")],
    }
    .write(dir);
    let out = dir.join("db");
    let options =
        GenerateOptions { out: out.clone(), shard: Shard::ALL, resume: false, threads: Some(2) };
    generate(&load_manifest(&manifest).unwrap(), &options, &|_| {}).unwrap();
    out
}

fn show(args: &[&str]) {
    let run =
        Command::new(env!("CARGO_BIN_EXE_warpgrasp")).arg("show").args(args).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
}

#[test]
fn show_writes_a_valid_glb_and_a_faithful_png() {
    let dir = tempfile::tempdir().unwrap();
    let db = database(dir.path());
    let db = db.to_str().unwrap();
    let select = "source_grasp=drill_00/trigger,target=drill_03";

    let glb = dir.path().join("grasp.glb");
    show(&[db, "--select", select, "--out", glb.to_str().unwrap()]);
    let gltf = gltf::Gltf::from_slice(&std::fs::read(&glb).unwrap()).unwrap();
    let names: Vec<String> = gltf.nodes().map(|n| n.name().unwrap_or("").to_string()).collect();
    assert!(names.contains(&"object".to_string()), "{names:?}");
    assert!(names.contains(&"palm".to_string()), "{names:?}");
    assert!(names.iter().any(|n| n.starts_with("contact 0 (")), "{names:?}");
    assert!(names.iter().any(|n| n.starts_with("warped 0 (")), "{names:?}");
    // Every link with collision shapes (the DLR model: palm plus 3 per finger) is a node.
    let links = names.iter().filter(|n| !n.contains(' ') && *n != "object").count();
    assert_eq!(links, 16, "{names:?}");
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for mesh in gltf.meshes() {
        for primitive in mesh.primitives() {
            assert!(primitive.get(&gltf::Semantic::Normals).is_some());
            let bounds = primitive.bounding_box();
            for i in 0..3 {
                lo[i] = lo[i].min(f64::from(bounds.min[i]));
                hi[i] = hi[i].max(f64::from(bounds.max[i]));
            }
        }
    }
    let object = load_mesh(repo_str("datasets/default/drill_03.ply"), &Default::default()).unwrap();
    let b = object.bounds();
    for i in 0..3 {
        // The object's box lies within the scene's, which the hand enlarges by under 25 cm.
        assert!(lo[i] <= b.min[i] + 1e-6 && hi[i] >= b.max[i] - 1e-6, "axis {i}");
        assert!(hi[i] - lo[i] < b.max[i] - b.min[i] + 0.5, "axis {i}");
    }

    let (png, again) = (dir.path().join("grasp.png"), dir.path().join("again.png"));
    show(&[db, "--select", select, "--out", png.to_str().unwrap(), "--size", "320x240"]);
    show(&[db, "--select", select, "--out", again.to_str().unwrap(), "--size", "320x240"]);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(bytes, std::fs::read(&again).unwrap(), "the same scene gives the same bytes");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), (320, 240));
    let drawn = pixels.chunks(3).filter(|p| p != &[255, 255, 255]).count();
    assert!(drawn > 320 * 240 / 20, "only {drawn} pixels drawn");

    let sheet = dir.path().join("sheet.png");
    show(&[db, "--sheet", "--out", sheet.to_str().unwrap(), "--size", "120x120"]);
    assert!(std::fs::metadata(&sheet).unwrap().len() > 0);
}

#[test]
fn the_object_is_drawn_where_its_vertices_project() {
    let object = load_mesh(repo_str("datasets/default/mug_00.ply"), &Default::default()).unwrap();
    let scene = grasp_scene(&object, None, &[], &[]);
    let (w, h) = (200, 160);
    let image = scene.render(w, h, [255, 255, 255]);
    let bounds: Aabb = scene.bounds();
    let camera = Camera::fit(&bounds, (0, 0), (w, h));
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in object.vertices() {
        let (x, y, _) = camera.project(p);
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    let mut inside = 0;
    for y in 0..h {
        for x in 0..w {
            if image.get(x, y) == [255, 255, 255] {
                continue;
            }
            let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
            assert!(
                fx >= x0 - 1.0 && fx <= x1 + 1.0 && fy >= y0 - 1.0 && fy <= y1 + 1.0,
                "pixel {x},{y} outside"
            );
            inside += 1;
        }
    }
    // A mug fills a good part of its projected box.
    assert!(inside as f64 > 0.4 * (x1 - x0) * (y1 - y0), "{inside}");
}

/// `transfer --out` writes the rows `generate` writes for the same grasp, target and method
/// (the truth columns included), and `show` draws its file without a manifest.
#[test]
fn a_transfer_file_holds_the_rows_of_generate_and_shows_without_a_manifest() {
    let dir = tempfile::tempdir().unwrap();
    // Named as `transfer` names them: file stems.
    let manifest = TestManifest {
        seed: Some(7),
        parameters: "variants = 1\npose_samples = 6\nrealignments = 1\nnaive = false\nvalidate = \"none\"",
        category: "drill",
        source: ("drill_00", repo_str("datasets/default/drill_00.ply")),
        grasps: vec![("drill_00_trigger", repo_str("datasets/grasps/drill_00_trigger.toml"))],
        targets: vec![repo_str("datasets/default/drill_03.ply")],
    }
    .write(dir.path());
    let db = dir.path().join("db");
    let options =
        GenerateOptions { out: db.clone(), shard: Shard::ALL, resume: false, threads: Some(2) };
    generate(&load_manifest(&manifest).unwrap(), &options, &|_| {}).unwrap();
    let file = dir.path().join("t.parquet");
    let file_arg = file.to_str().unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(["transfer", "--source", "datasets/default/drill_00.ply"])
        .args(["--grasp", "datasets/grasps/drill_00_trigger.toml"])
        .args(["--target", "datasets/default/drill_03.ply", "--category", "drill"])
        .args(["--variants", "1", "--pose-samples", "6", "--realignments", "1", "--seed", "7"])
        .args(["--validate", "none", "--out", file_arg])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(run.status.code().is_some_and(|c| c == 0 || c == 3), "{run:?}");
    let rows = |path: &Path| {
        let mut rows = warpgrasp::output::read_rows(path).unwrap();
        rows.iter_mut().for_each(|r| r.time_us = 0);
        rows
    };
    let (generated, transferred) = (rows(&db), rows(&file));
    assert_eq!(transferred.len(), 1 + 6 + 1);
    assert!(generated.iter().any(|r| r.functional.is_some()), "the judge labels the rows");
    assert_eq!(transferred, generated);
    let png = dir.path().join("t.png");
    show(&[file_arg, "--out", png.to_str().unwrap(), "--size", "160x120"]);
    assert!(std::fs::metadata(&png).unwrap().len() > 0);
}

/// `show` draws the Allegro and LEAP hands with their own collision shapes, meshes included: at
/// a grasp-like configuration (every closing joint halfway) each link with URDF collision shapes
/// is one named mesh, and its bounding box is the union of its shapes' boxes computed here from
/// the URDF alone (box corners; the mesh files' own vertices, scaled and placed), within the
/// hull simplification's 0.1 mm inward for the LEAP fingertips' scanned meshes.
#[test]
fn allegro_and_leap_hands_are_drawn_with_their_own_collision_shapes_meshes_included() {
    use nalgebra::{Isometry3, Point3};
    use warpgrasp::geometry::primitives::icosphere;
    use warpgrasp::hand::{
        CollisionGeometry, HULL_TOLERANCE, HandShapes, Kinematics, load_hand_description,
    };
    for description in [
        "datasets/hands/allegro/allegro_hand_right.toml",
        "datasets/hands/leap/leap_hand_right.toml",
    ] {
        let hand = load_hand_description(crate::common::repo(description)).unwrap();
        let shapes = HandShapes::new(&hand).unwrap();
        let model = &hand.model;
        let mut q = hand.open.clone();
        for finger in &hand.fingers {
            for (&j, &c) in finger.joints.iter().zip(&finger.closing) {
                let joint = &model.joints[j];
                if let (Some(dof), true) = (joint.dof, c != 0.0) {
                    q[dof] = 0.5 * (joint.limits.0 + joint.limits.1);
                }
            }
        }
        let pose = Isometry3::identity();
        let object = icosphere(0.01, 1);
        let scene = grasp_scene(&object, Some((&hand, &shapes, &pose, &q)), &[], &[]);
        let mut kinematics = Kinematics::new(model);
        kinematics.update(model, &pose, &q);
        let mut drawn_meshes = 0;
        for (link, collisions) in model.collisions.iter().enumerate() {
            if collisions.is_empty() {
                continue;
            }
            let name = &model.links[link];
            let drawn: Vec<_> = scene.meshes.iter().filter(|m| &m.name == name).collect();
            assert_eq!(drawn.len(), 1, "{description}: link {name}");
            let drawn = Aabb::from_points(drawn[0].mesh.vertices()).unwrap();
            let mut points: Vec<Point3<f64>> = Vec::new();
            let mut tolerance = 1e-9;
            for c in collisions {
                let frame = kinematics.link_pose(link) * c.origin;
                match &c.geometry {
                    CollisionGeometry::Box { half_extents: h } => {
                        for i in 0..8 {
                            let s = |k: usize| if i & (1 << k) != 0 { 1.0 } else { -1.0 };
                            points.push(frame * Point3::new(s(0) * h.x, s(1) * h.y, s(2) * h.z));
                        }
                    }
                    CollisionGeometry::Mesh { path, scale, .. } => {
                        let mesh = load_mesh(path, &Default::default()).unwrap();
                        points.extend(
                            mesh.vertices()
                                .iter()
                                .map(|v| frame * Point3::from(v.coords.component_mul(scale))),
                        );
                        tolerance = HULL_TOLERANCE + 1e-9;
                        drawn_meshes += 1;
                    }
                    other => panic!("{description}: {name} has a {other:?}, not drawn here"),
                }
            }
            let expected = Aabb::from_points(&points).unwrap();
            for k in 0..3 {
                let (lo, hi) = (drawn.min[k] - expected.min[k], expected.max[k] - drawn.max[k]);
                assert!(
                    (-1e-9..=tolerance).contains(&lo) && (-1e-9..=tolerance).contains(&hi),
                    "{description}: link {name} axis {k}: drawn {drawn:?}, shapes {expected:?}"
                );
            }
        }
        assert_eq!(drawn_meshes, 4, "{description}: the four fingertip meshes");
    }
}
