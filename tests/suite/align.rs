//! Alignment against known transforms (rigid copies) and against the datasets' ground truth.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, UnitVector3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use warpgrasp::Error;
use warpgrasp::align::{AlignConfig, align};
use warpgrasp::datasets::{CATEGORIES, GroundTruth, generate_instance};
use warpgrasp::geometry::{
    Mesh, SampleSize, SamplingConfig, Surflet, SurfletCloud, sample_surface,
};
use warpgrasp::io::{LoadOptions, load_mesh};

use crate::common::trials;

fn cloud(mesh: &Mesh, seed: u64) -> SurfletCloud {
    SurfletCloud::new(
        sample_surface(mesh, &SamplingConfig { seed, ..Default::default() }).unwrap().surflets,
    )
}

fn random_motion(rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let angle = rng.random_range(0.0..std::f64::consts::PI);
    let rotation = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
    let translation = Translation3::from(Vector3::from_fn(|_, _| rng.random_range(-0.3..0.3)));
    Isometry3::from_parts(translation, rotation)
}

/// Mean distance (m) from the aligned source samples to the source surface moved by the true
/// motion, measured against a dense sampling (about 0.3 mm spacing error).
fn surface_error(mesh: &Mesh, found: &Isometry3<f64>, truth: &Isometry3<f64>) -> f64 {
    let dense = SurfletCloud::new(
        sample_surface(mesh, &SamplingConfig { size: SampleSize::Count(150_000), seed: 77 })
            .unwrap()
            .surflets,
    );
    let probe =
        sample_surface(mesh, &SamplingConfig { size: SampleSize::Count(400), seed: 78 }).unwrap();
    let back = truth.inverse() * found;
    let sum: f64 =
        probe.surflets.iter().map(|s| dense.k_nearest(&(back * s.point), 1)[0].distance).sum();
    sum / probe.surflets.len() as f64
}

fn meshes_for_rigid_tests() -> Vec<(String, Mesh)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut meshes = Vec::new();
    // The YCB scans beside the default dataset; where ../shared/ is absent, a failure unless
    // WARPGRASP_NO_SHARED is set.
    if let Some(ycb) = crate::common::shared("objects/ycb") {
        let mut dirs: Vec<PathBuf> = std::fs::read_dir(&ycb)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_dir())
            .collect();
        dirs.sort();
        for dir in dirs {
            let mesh = load_mesh(dir.join("nontextured.ply"), &LoadOptions::default()).unwrap();
            meshes.push((dir.file_name().unwrap().to_string_lossy().into_owned(), mesh));
        }
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("datasets/default"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ply"))
        .collect();
    files.sort();
    for file in files {
        let mesh = load_mesh(&file, &LoadOptions::default()).unwrap();
        meshes.push((file.file_stem().unwrap().to_string_lossy().into_owned(), mesh));
    }
    meshes
}

#[test]
fn rigid_copies_under_random_motions_are_recovered() {
    let meshes = meshes_for_rigid_tests();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let (mut within_degree, mut runs) = (0, 0);
    // By default one motion per mesh; 100 motions (about a minute here) with
    // WARPGRASP_FULL_TESTS.
    for k in 0..trials(meshes.len(), 100.max(meshes.len())) {
        let (name, mesh) = &meshes[k % meshes.len()];
        let truth = random_motion(&mut rng);
        let (source, target) =
            (cloud(mesh, k as u64), cloud(&mesh.transformed(&truth), 1000 + k as u64));
        let found = align(&source, &target, &AlignConfig { seed: k as u64, ..Default::default() })
            .unwrap()
            .transform;
        let error = surface_error(mesh, &found, &truth);
        assert!(error < 0.002, "{name}, motion {k}: surface error {:.2} mm", error * 1e3);
        let rotation_error = found.rotation.angle_to(&truth.rotation).to_degrees();
        within_degree += usize::from(
            rotation_error < 1.0
                && (found.translation.vector - truth.translation.vector).norm() < 0.002,
        );
        runs += 1;
    }
    // Exactly within 2 mm and 1 degree unless the object is symmetric (bottles, the pitcher),
    // where a turn about the axis fits as well; the surface error above covers those.
    println!("{within_degree} of {runs} within 2 mm and 1 degree of the truth");
    assert!(within_degree * 10 >= runs * 7, "{within_degree} of {runs}");
}

/// Median and 90th percentile (m) of the distance between aligned source points and their true
/// correspondents, for instance pairs of a category.
fn category_errors(category: &warpgrasp::datasets::Category, pairs: u32) -> Vec<f64> {
    let mut errors = Vec::new();
    for pair in 0..pairs {
        let (a, b) = (
            generate_instance(category, 3, 2 * pair),
            generate_instance(category, 3, 2 * pair + 1),
        );
        let found = align(&cloud(&a.mesh, 1), &cloud(&b.mesh, 2), &AlignConfig::default())
            .unwrap()
            .transform;
        let (ga, gb) = (GroundTruth::new(&a.mesh).unwrap(), GroundTruth::new(&b.mesh).unwrap());
        let probe =
            sample_surface(&a.mesh, &SamplingConfig { size: SampleSize::Count(300), seed: 5 })
                .unwrap();
        for (s, o) in probe.surflets.iter().zip(&probe.origins) {
            if let Some(target) = ga.correspond(o.face, o.barycentric, &gb) {
                errors.push((found * s.point - target.point).norm());
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    errors
}

#[test]
fn different_instances_of_a_category_align_near_their_true_correspondents() {
    let mut medians = Vec::new();
    for category in &CATEGORIES {
        let errors = category_errors(category, 3);
        let (median, p90) = (errors[errors.len() / 2], errors[errors.len() * 9 / 10]);
        println!(
            "{}: median {:.1} mm, 90th percentile {:.1} mm",
            category.name,
            median * 1e3,
            p90 * 1e3
        );
        medians.push(median);
    }
    medians.sort_by(f64::total_cmp);
    // The stated bound: across categories, the median of the per-category medians is under
    // 15 mm. Single pairs of near-symmetric objects (bottles turned about their axis, joysticks
    // turned half round) can be far from their ground truth while overlapping as well.
    assert!(medians[medians.len() / 2] < 0.015, "{medians:?}");
}

#[test]
fn one_millimetre_of_point_noise_and_ten_degrees_of_normal_noise_still_align() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mesh =
        load_mesh(root.join("datasets/default/drill_00.ply"), &LoadOptions::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let truth = random_motion(&mut rng);
    let clean = sample_surface(
        &mesh.transformed(&truth),
        &SamplingConfig { seed: 9, ..Default::default() },
    )
    .unwrap();
    let gauss = |rng: &mut ChaCha8Rng| {
        // Box-Muller.
        let (u, v): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    let noisy: Vec<Surflet> = clean
        .surflets
        .iter()
        .map(|s| {
            let offset = Vector3::from_fn(|_, _| 0.001 * gauss(&mut rng));
            let tilt = Vector3::from_fn(|_, _| gauss(&mut rng)).normalize() * 10f64.to_radians();
            let normal = UnitQuaternion::from_scaled_axis(
                tilt - s.normal.into_inner() * tilt.dot(&s.normal),
            ) * s.normal;
            Surflet::new(s.point + offset, UnitVector3::new_normalize(normal.into_inner()))
        })
        .collect();
    let found = align(&cloud(&mesh, 1), &SurfletCloud::new(noisy), &AlignConfig::default())
        .unwrap()
        .transform;
    let error = surface_error(&mesh, &found, &truth);
    assert!(error < 0.002, "surface error {:.2} mm", error * 1e3);
}

#[test]
fn empty_tiny_and_collinear_clouds_are_clear_errors() {
    let line: Vec<Surflet> = (0..200)
        .map(|i| Surflet::new(nalgebra::Point3::new(i as f64 * 0.001, 0.0, 0.0), Vector3::z_axis()))
        .collect();
    let line = SurfletCloud::new(line);
    let empty = SurfletCloud::new(Vec::new());
    let config = AlignConfig::default();
    for (source, target) in [(&empty, &line), (&line, &empty), (&line, &line)] {
        match align(source, target, &config) {
            Err(Error::CannotAlign { detail }) => assert!(!detail.is_empty()),
            other => panic!("expected CannotAlign, got {other:?}"),
        }
    }
    let bad = AlignConfig { keep_fraction: 0.0, ..Default::default() };
    assert!(matches!(align(&line, &line, &bad), Err(Error::InvalidParameter { .. })));
}

#[test]
fn the_same_seed_gives_the_same_alignment() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let load = |name: &str| {
        load_mesh(root.join("datasets/default").join(name), &LoadOptions::default()).unwrap()
    };
    let (a, b) = (cloud(&load("hammer_00.ply"), 1), cloud(&load("hammer_01.ply"), 2));
    let config = AlignConfig { seed: 5, ..Default::default() };
    let (first, second) = (align(&a, &b, &config).unwrap(), align(&a, &b, &config).unwrap());
    assert_eq!(first.transform, second.transform);
    assert_eq!(first.modes, second.modes);
}
