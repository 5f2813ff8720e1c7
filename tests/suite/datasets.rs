//! The procedural categories against their own definitions: closed and outward meshes of the
//! documented size, consistent ground truth, real (non-rigid) shape variation, and the committed
//! default set regenerating byte for byte.

use std::path::Path;

use nalgebra::{Matrix3, Point3, Vector3};
use warpgrasp::datasets::{CATEGORIES, DatasetManifest, GroundTruth, generate_instance, template};
use warpgrasp::geometry::{Mesh, SampleSize, SamplingConfig, sample_surface};

use crate::common::trials;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn instances_are_closed_outward_unfolded_and_of_documented_size_over_many_seeds() {
    // 100 seeds per category with WARPGRASP_FULL_TESTS, 30 by default.
    let seeds = trials(30, 100) as u64;
    for category in &CATEGORIES {
        let template = template(category);
        assert!(template.mesh.topology().is_watertight(), "{} template", category.name);
        for seed in 0..seeds {
            let instance = generate_instance(category, seed, 0);
            let mesh = &instance.mesh;
            let topology = mesh.topology();
            assert!(topology.is_watertight(), "{} seed {seed}: {topology:?}", category.name);
            assert_eq!(topology.components, 1);
            assert_eq!(mesh.repairs().degenerate_faces, 0, "{} seed {seed}", category.name);
            let mass = mesh.mass_properties();
            assert!(mass.volume > 0.0, "{} seed {seed}: volume {}", category.name, mass.volume);
            let extent = mass.bounds.size().max();
            let (lo, hi) = category.size;
            assert!((lo..=hi).contains(&extent), "{} seed {seed}: {extent} m", category.name);
            // No fold: every face keeps its orientation relative to the template, up to the
            // pose's rotation and a bounded bend (a fold would turn a normal around).
            let rotation = instance.info.pose().rotation;
            for f in 0..mesh.triangles().len() {
                let n = mesh.scaled_normal(f).normalize();
                let n0 = rotation * template.mesh.scaled_normal(f).normalize();
                assert!(n.dot(&n0) > 0.0, "{} seed {seed}: face {f} folded", category.name);
            }
        }
    }
}

/// Surface points of `mesh` away from part borders: all three corners of their face share a part.
fn interior_samples(mesh: &Mesh, count: usize, seed: u64) -> Vec<(u32, [f64; 3])> {
    let part = mesh.attribute("part").unwrap();
    let samples =
        sample_surface(mesh, &SamplingConfig { size: SampleSize::Count(count), seed }).unwrap();
    samples
        .origins
        .iter()
        .filter(|o| {
            let t = mesh.triangles()[o.face as usize];
            t.iter().all(|&v| part[v as usize] == part[t[0] as usize])
        })
        .map(|o| (o.face, o.barycentric))
        .collect()
}

#[test]
fn mapping_a_to_b_and_back_returns_to_the_start_with_the_same_part() {
    for category in &CATEGORIES {
        let (a, b) = (generate_instance(category, 5, 0), generate_instance(category, 5, 1));
        let (ga, gb) = (GroundTruth::new(&a.mesh).unwrap(), GroundTruth::new(&b.mesh).unwrap());
        for (face, bary) in interior_samples(&a.mesh, 500, 1) {
            let start_point = point_at(&a.mesh, face, bary);
            let (part, _) = ga.canonical_at(face, bary);
            let on_b = ga.correspond(face, bary, &gb).expect("a correspondent on B");
            assert_eq!(gb.canonical_at(on_b.face, on_b.barycentric).0, part, "{}", category.name);
            assert!(ga.canonical_distance((face, bary), &gb, (on_b.face, on_b.barycentric)) < 1e-3);
            let back = gb.correspond(on_b.face, on_b.barycentric, &ga).expect("back on A");
            let error = (back.point - start_point).norm();
            assert!(error < 1e-3, "{}: round trip off by {error} m", category.name);
        }
    }
}

fn point_at(mesh: &Mesh, face: u32, bary: [f64; 3]) -> Point3<f64> {
    let [p, q, r] = mesh.corners(face as usize);
    Point3::from(p.coords * bary[0] + q.coords * bary[1] + r.coords * bary[2])
}

/// RMS residual (m) of the best rigid motion (Kabsch) taking `from` onto `to`.
fn kabsch_residual(from: &[Point3<f64>], to: &[Point3<f64>]) -> f64 {
    let n = from.len() as f64;
    let (ca, cb) = (
        from.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n,
        to.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n,
    );
    let h: Matrix3<f64> =
        from.iter().zip(to).map(|(a, b)| (a.coords - ca) * (b.coords - cb).transpose()).sum();
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut d = Matrix3::identity();
    d[(2, 2)] = (v_t.transpose() * u.transpose()).determinant().signum();
    let r = v_t.transpose() * d * u.transpose();
    let sum: f64 = from
        .iter()
        .zip(to)
        .map(|(a, b)| (r * (a.coords - ca) + cb - b.coords).norm_squared())
        .sum();
    (sum / n).sqrt()
}

#[test]
fn instances_differ_by_more_than_a_rigid_motion() {
    // The floor: after the best rigid alignment on true correspondences, at least 80 % of pairs
    // keep an RMS residual above 3 mm, so the datasets test warping and not only alignment.
    const FLOOR: f64 = 0.003;
    for category in &CATEGORIES {
        let instances: Vec<_> = (0..5).map(|i| generate_instance(category, 9, i)).collect();
        let truths: Vec<_> = instances.iter().map(|i| GroundTruth::new(&i.mesh).unwrap()).collect();
        let mut residuals = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                if i == j {
                    continue;
                }
                let (from, to): (Vec<_>, Vec<_>) = interior_samples(&instances[i].mesh, 400, 2)
                    .into_iter()
                    .filter_map(|(face, bary)| {
                        let b = truths[i].correspond(face, bary, &truths[j])?;
                        Some((point_at(&instances[i].mesh, face, bary), b.point))
                    })
                    .unzip();
                residuals.push(kabsch_residual(&from, &to));
            }
        }
        residuals.sort_by(f64::total_cmp);
        let above = residuals.iter().filter(|&&r| r > FLOOR).count();
        println!(
            "{}: rigid residual median {:.1} mm, max {:.1} mm",
            category.name,
            1e3 * residuals[residuals.len() / 2],
            1e3 * residuals[residuals.len() - 1]
        );
        assert!(
            above * 5 >= residuals.len() * 4,
            "{}: {above} of {} pairs above {FLOOR} m",
            category.name,
            residuals.len()
        );
    }
}

#[test]
fn the_committed_default_set_regenerates_byte_for_byte() {
    let manifest = DatasetManifest::load(root().join("datasets/default.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let written = manifest.write(dir.path()).unwrap();
    assert_eq!(written.len(), 25);
    for ply in &written {
        for file in [ply.clone(), ply.with_extension("json")] {
            let name = file.file_name().unwrap();
            let committed = std::fs::read(root().join("datasets/default").join(name))
                .unwrap_or_else(|e| panic!("{name:?} is not committed: {e}"));
            assert!(
                std::fs::read(&file).unwrap() == committed,
                "{name:?} differs from the committed file"
            );
        }
    }
}

#[test]
fn a_manifest_with_an_unknown_category_names_the_file_and_the_choices() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "[[set]]\ncategory = \"teapot\"\ncount = 1\nseed = 0\n").unwrap();
    let message = DatasetManifest::load(&path).unwrap_err().to_string();
    assert!(
        message.contains("bad.toml") && message.contains("teapot") && message.contains("drill"),
        "{message}"
    );
}

#[test]
fn a_prefixed_set_writes_the_same_instances_under_prefixed_names() {
    let text = |prefix: &str| {
        format!("[[set]]\ncategory = \"mug\"\ncount = 2\nseed = 2\nprefix = \"{prefix}\"\n")
    };
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plain.toml"), text("")).unwrap();
    std::fs::write(dir.path().join("dev.toml"), text("dev_")).unwrap();
    let plain = DatasetManifest::load(dir.path().join("plain.toml"))
        .unwrap()
        .write(&dir.path().join("plain"))
        .unwrap();
    let prefixed = DatasetManifest::load(dir.path().join("dev.toml"))
        .unwrap()
        .write(&dir.path().join("dev"))
        .unwrap();
    let names: Vec<_> =
        prefixed.iter().map(|p| p.file_name().unwrap().to_str().unwrap().to_owned()).collect();
    assert_eq!(names, ["dev_mug_00.ply", "dev_mug_01.ply"]);
    for (a, b) in plain.iter().zip(&prefixed) {
        let options = warpgrasp::io::LoadOptions::default();
        let (ma, mb) = (
            warpgrasp::io::load_mesh(a, &options).unwrap(),
            warpgrasp::io::load_mesh(b, &options).unwrap(),
        );
        assert_eq!(ma.vertices(), mb.vertices());
        assert_eq!(ma.triangles(), mb.triangles());
        let sidecar = |p: &Path| std::fs::read(p.with_extension("json")).unwrap();
        assert!(sidecar(a) == sidecar(b), "{b:?}'s sidecar differs");
    }
    std::fs::write(dir.path().join("bad.toml"), text("../up")).unwrap();
    let message = DatasetManifest::load(dir.path().join("bad.toml")).unwrap_err().to_string();
    assert!(message.contains("bad.toml") && message.contains("../up"), "{message}");
}
