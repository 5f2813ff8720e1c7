//! Alignment of two 16k-face meshes at the default surflet density: the whole `align`, and the
//! overlap score alone; mean-shift time is reported from `AlignStats`.
//!
//! Uses the YCB power drill against a rigidly moved copy where ../shared/ exists, else two drills
//! of the default dataset. Run: `cargo bench --bench stages -- align/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::cloud;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use warpgrasp::align::{AlignConfig, align, overlap};
use warpgrasp::geometry::SurfletCloud;
use warpgrasp::io::{LoadOptions, load_mesh};

fn pair() -> (SurfletCloud, SurfletCloud) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let load = |p: &Path| load_mesh(p, &LoadOptions::default()).unwrap();
    let drill = root.join("../shared/objects/ycb/035_power_drill/nontextured.ply");
    if drill.exists() {
        let mesh = load(&drill);
        let motion = Isometry3::from_parts(
            Translation3::new(0.05, -0.1, 0.2),
            UnitQuaternion::from_euler_angles(0.7, -0.4, 2.1),
        );
        (cloud(&mesh, 1), cloud(&mesh.transformed(&motion), 2))
    } else {
        eprintln!("YCB drill not found: benchmarking two default-set drills");
        (
            cloud(&load(&root.join("datasets/default/drill_00.ply")), 1),
            cloud(&load(&root.join("datasets/default/drill_01.ply")), 2),
        )
    }
}

fn bench(c: &mut Criterion) {
    let (source, target) = pair();
    let config = AlignConfig::default();
    let result = align(&source, &target, &config).unwrap();
    eprintln!(
        "{} and {} surflets: {} pose samples, {} modes; pose samples {:.1} ms, mean shift {:.1} ms, overlap {:.1} ms",
        source.len(),
        target.len(),
        result.stats.pose_samples,
        result.stats.modes,
        result.stats.pose_time_us as f64 / 1e3,
        result.stats.mean_shift_time_us as f64 / 1e3,
        result.stats.overlap_time_us as f64 / 1e3
    );
    let mut group = c.benchmark_group("align");
    group.sample_size(10);
    group.bench_function("align_16k_faces", |b| {
        b.iter(|| align(black_box(&source), &target, &config).unwrap())
    });
    let paper = AlignConfig { refine_iterations: 0, ..config };
    group.bench_function("align_16k_faces_no_refinement", |b| {
        b.iter(|| align(black_box(&source), &target, &paper).unwrap())
    });
    let subset = &source.surflets()[..config.overlap_points];
    group.bench_function("overlap_600_surflets_at_the_best_mode", |b| {
        b.iter(|| overlap(black_box(subset), &target, &result.transform))
    });
    group.finish();
}

criterion_group!(benches, bench);
