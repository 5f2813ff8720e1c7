//! Legal but nasty geometry through every stage: target and source meshes made from a real bottle
//! with duplicated vertices, slivers, non-manifold fins, holes, inverted winding, a second closed
//! body, scaled to 1 mm or 10 m, and moved far from the origin. `warpgrasp inspect` must
//! describe each with finite numbers; `warpgrasp generate` (load, surflets, alignment, warp,
//! replanning, quality, simulation) must either handle each or fail its unit with a message; it
//! must never panic, and no float in the database may be NaN or infinite.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use warpgrasp::io::{LoadOptions, load_mesh};

use crate::common::{TestManifest, file_floats, repo_str, trials};

/// What is done to the bottle.
#[derive(Debug, Clone)]
struct Nasty {
    /// Uniform scale (the bottle is about 0.2 m tall).
    scale: f64,
    /// Added to every coordinate (m).
    offset: f64,
    /// Every face gets its own three vertices (no vertex shared).
    unwelded: bool,
    /// Near-zero-area triangles along edges.
    slivers: bool,
    /// Extra triangles on existing edges (edges of three faces).
    fins: bool,
    /// Every seventh face dropped.
    holes: bool,
    /// Every other face reversed (or all when `holes` is off and `unwelded` is on).
    inverted: bool,
    /// A second copy of the bottle beside the first.
    second_body: bool,
}

fn nasty() -> impl Strategy<Value = Nasty> {
    (
        prop::sample::select(vec![0.005, 1.0, 50.0]),
        prop::sample::select(vec![0.0, 1000.0]),
        any::<[bool; 6]>(),
    )
        .prop_map(|(scale, offset, f)| Nasty {
            scale,
            offset,
            unwelded: f[0],
            slivers: f[1],
            fins: f[2],
            holes: f[3],
            inverted: f[4],
            second_body: f[5],
        })
}

/// The default dataset's bottle `name` made nasty, as OBJ text.
fn nasty_obj(name: &str, how: &Nasty) -> String {
    let path = repo_str(&format!("datasets/default/{name}.ply"));
    let mesh = load_mesh(path, &LoadOptions::default()).unwrap();
    let mut vertices: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut faces: Vec<[usize; 3]> =
        mesh.triangles().iter().map(|t| t.map(|i| i as usize)).collect();
    if how.second_body {
        let (n, shift) = (vertices.len(), 0.3);
        vertices.extend(vertices.clone().iter().map(|v| [v[0] + shift, v[1], v[2]]));
        faces.extend(faces.clone().iter().map(|f| f.map(|i| i + n)));
    }
    if how.holes {
        faces = faces.into_iter().enumerate().filter(|(i, _)| i % 7 != 3).map(|(_, f)| f).collect();
    }
    if how.inverted {
        faces.iter_mut().step_by(2).for_each(|f| f.swap(1, 2));
    }
    if how.fins {
        for k in (0..faces.len()).step_by(50) {
            let [a, b, c] = faces[k];
            let tip = vertices[c].map(|x| x * 1.02);
            vertices.push(tip);
            faces.push([a, b, vertices.len() - 1]);
        }
    }
    if how.slivers {
        for k in (0..faces.len()).step_by(40) {
            let [a, b, _] = faces[k];
            let mid = [0, 1, 2].map(|d| 0.5 * (vertices[a][d] + vertices[b][d]) + 1e-9);
            vertices.push(mid);
            faces.push([a, b, vertices.len() - 1]);
        }
    }
    if how.unwelded {
        let old = std::mem::take(&mut vertices);
        for f in &mut faces {
            *f = f.map(|i| {
                vertices.push(old[i]);
                vertices.len() - 1
            });
        }
    }
    let mut obj = String::new();
    for v in &vertices {
        let [x, y, z] = v.map(|x| x * how.scale + how.offset);
        writeln!(obj, "v {x} {y} {z}").unwrap();
    }
    for f in &faces {
        writeln!(obj, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1).unwrap();
    }
    obj
}

/// A small run of the bottle's body grasp from `source` (bottle_00 or a copy of it).
fn manifest(dir: &Path, source: &str, targets: &[PathBuf]) -> PathBuf {
    TestManifest {
        seed: Some(3),
        parameters: "variants = 1\npose_samples = 4\nrealignments = 1",
        category: "bottle",
        source: ("bottle_00", source.to_string()),
        grasps: vec![("body", repo_str("datasets/grasps/bottle_00_body.toml"))],
        targets: targets.iter().map(|t| t.display().to_string()).collect(),
    }
    .write(dir)
}

proptest! {
    // 6 cases each by default, 12 with WARPGRASP_FULL_TESTS.
    #![proptest_config(ProptestConfig {
        cases: trials(6, 12) as u32,
        max_shrink_iters: 8,
        ..ProptestConfig::default()
    })]

    #[test]
    fn nasty_targets_fail_cleanly_or_give_finite_rows(a in nasty(), b in nasty()) {
        let dir = tempfile::tempdir().unwrap();
        let targets: Vec<PathBuf> = [&a, &b]
            .iter()
            .enumerate()
            .map(|(i, how)| {
                let path = dir.path().join(format!("nasty_{i}.obj"));
                std::fs::write(&path, nasty_obj("bottle_01", how)).unwrap();
                path
            })
            .collect();
        // `inspect` reads them all and reports finite numbers (JSON has no NaN: it would be null).
        let inspect = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
            .arg("inspect")
            .args(&targets)
            .arg("--json")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&inspect.stdout);
        prop_assert!(inspect.status.success(), "{a:?} {b:?}: {text}");
        prop_assert!(!text.contains("null") && text.matches("\"area\"").count() == 2, "{text}");

        let manifest = manifest(dir.path(), &repo_str("datasets/default/bottle_00.ply"), &targets);
        generate_fails_cleanly_or_gives_finite_rows(dir.path(), &manifest, &format!("{a:?} {b:?}"))?;
    }

    #[test]
    fn nasty_sources_fail_cleanly_or_give_finite_rows(how in nasty()) {
        // The source grasp's contacts lie on the plain bottle: a copy scaled or moved leaves
        // them off its surface, and the unit fails saying so; a copy in place keeps them.
        let dir = tempfile::tempdir().unwrap();
        let source = dir.path().join("nasty_source.obj");
        std::fs::write(&source, nasty_obj("bottle_00", &how)).unwrap();
        let targets = [PathBuf::from(repo_str("datasets/default/bottle_01.ply"))];
        let manifest = manifest(dir.path(), source.to_str().unwrap(), &targets);
        generate_fails_cleanly_or_gives_finite_rows(dir.path(), &manifest, &format!("{how:?}"))?;
        if how.scale != 1.0 || how.offset != 0.0 {
            let rows = warpgrasp::output::read_rows(dir.path().join("db")).unwrap();
            prop_assert!(rows.iter().all(|r| r.status == warpgrasp::replan::Status::Failed), "{how:?}: {rows:?}");
        }
    }
}

#[test]
fn objects_of_the_wrong_size_fail_their_units_saying_so() {
    let dir = tempfile::tempdir().unwrap();
    let plain = Nasty {
        scale: 1.0,
        offset: 0.0,
        unwelded: false,
        slivers: false,
        fins: false,
        holes: false,
        inverted: false,
        second_body: false,
    };
    let targets: Vec<PathBuf> = [("tiny", 0.005), ("huge", 50.0)]
        .iter()
        .map(|(name, scale)| {
            let path = dir.path().join(format!("{name}.obj"));
            std::fs::write(
                &path,
                nasty_obj("bottle_01", &Nasty { scale: *scale, ..plain.clone() }),
            )
            .unwrap();
            path
        })
        .collect();
    let manifest = warpgrasp::pipeline::load_manifest(manifest(
        dir.path(),
        &repo_str("datasets/default/bottle_00.ply"),
        &targets,
    ))
    .unwrap();
    let options = warpgrasp::pipeline::GenerateOptions {
        out: dir.path().join("db"),
        shard: warpgrasp::pipeline::Shard::ALL,
        resume: false,
        threads: Some(2),
    };
    let summary = warpgrasp::pipeline::generate(&manifest, &options, &|_| {}).unwrap();
    assert_eq!(summary.failed, summary.units);
    for row in warpgrasp::output::read_rows(&summary.part).unwrap() {
        let message = row.message.unwrap();
        let expected = if row.key.pair.target_object == "tiny" {
            ["1.2 mm across", "too small for a hand"]
        } else {
            ["12.31 m across", "parameters.max_surflets"]
        };
        assert!(expected.iter().all(|e| message.contains(e)), "{message}");
    }
}

/// Runs `warpgrasp generate` on `manifest` into `dir/db`: it must finish within a minute with
/// every unit done (exit 0) or some failed as rows with a message (exit 3), and every float in
/// the database must be finite. `case` names the case in failures.
fn generate_fails_cleanly_or_gives_finite_rows(
    dir: &Path,
    manifest: &Path,
    case: &str,
) -> Result<(), TestCaseError> {
    let out = dir.join("db");
    let mut child = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(["generate", manifest.to_str().unwrap()])
        .args(["--out", out.to_str().unwrap(), "-q", "--threads", "2"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A run on two small targets takes about a second; a minute means it is stuck.
    let clock = Instant::now();
    while child.try_wait().unwrap().is_none() && clock.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    let stuck = child.try_wait().unwrap().is_none();
    if stuck {
        child.kill().unwrap();
    }
    let run = child.wait_with_output().unwrap();
    prop_assert!(!stuck, "{case}: still running after a minute");
    let stderr = String::from_utf8_lossy(&run.stderr);
    // 0: every unit ran; 3: some units failed, as rows. Anything else (a panic is 101) fails.
    prop_assert!(matches!(run.status.code(), Some(0 | 3)), "{case}: {stderr}");
    let rows = warpgrasp::output::read_rows(&out).unwrap();
    prop_assert!(!rows.is_empty());
    for row in rows.iter().filter(|r| r.status == warpgrasp::replan::Status::Failed) {
        prop_assert!(row.message.as_ref().is_some_and(|m| m.len() > 10), "{row:?}");
    }
    for (column, v) in file_floats(&out.join("part-0-of-1.parquet")) {
        prop_assert!(v.is_finite(), "{case}: {v} in {column}");
    }
    Ok(())
}
