//! Geometry hot paths: surflet sampling, k-d tree build, exact surflet-distance nearest neighbour.
//!
//! Uses the YCB power drill (16k faces) from ../shared/objects/ycb/ where present, else a
//! 20k-face icosphere of the same size. Run: `cargo bench --bench stages -- geometry/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{BatchSize, Criterion, Throughput, criterion_group};
use warpgrasp::geometry::{
    Mesh, SampleSize, SamplingConfig, Surflet, SurfletCloud, primitives, sample_surface,
};
use warpgrasp::io::{LoadOptions, load_mesh};

const SAMPLES: usize = 10_000;

fn bench_mesh() -> Mesh {
    let drill = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/objects/ycb/035_power_drill/nontextured.ply");
    match load_mesh(&drill, &LoadOptions::default()) {
        Ok(mesh) => mesh,
        Err(e) => {
            eprintln!("benchmarking an icosphere instead of the YCB drill: {e}");
            primitives::icosphere(0.1, 5)
        }
    }
}

fn surflets(mesh: &Mesh, seed: u64) -> Vec<Surflet> {
    sample_surface(mesh, &SamplingConfig { size: SampleSize::Count(SAMPLES), seed })
        .unwrap()
        .surflets
}

fn geometry(c: &mut Criterion) {
    let mesh = bench_mesh();
    let mut group = c.benchmark_group("geometry");

    group.throughput(Throughput::Elements(SAMPLES as u64));
    group.bench_function("sample_10k_surflets", |b| {
        let config = SamplingConfig { size: SampleSize::Count(SAMPLES), seed: 1 };
        b.iter(|| sample_surface(black_box(&mesh), &config).unwrap())
    });

    let cloud_surflets = surflets(&mesh, 1);
    group.bench_function("kdtree_build_10k", |b| {
        b.iter_batched(|| cloud_surflets.clone(), SurfletCloud::new, BatchSize::SmallInput)
    });

    let cloud = SurfletCloud::new(cloud_surflets);
    let queries = surflets(&mesh, 2);
    group.bench_function("surflet_nn_10k_queries", |b| {
        b.iter(|| {
            queries
                .iter()
                .map(|q| cloud.nearest_surflet(black_box(q)).unwrap().index)
                .sum::<usize>()
        })
    });
    // The hard case: every query normal reversed, so the position-nearest surflets are poor bounds.
    let flipped: Vec<_> = queries.iter().map(|q| Surflet::new(q.point, -q.normal)).collect();
    group.bench_function("surflet_nn_10k_queries_flipped_normals", |b| {
        b.iter(|| {
            flipped
                .iter()
                .map(|q| cloud.nearest_surflet(black_box(q)).unwrap().index)
                .sum::<usize>()
        })
    });
    group.bench_function("euclidean_nn_10k_queries", |b| {
        b.iter(|| {
            queries.iter().map(|q| cloud.k_nearest(black_box(&q.point), 1)[0].index).sum::<usize>()
        })
    });
    group.finish();
}

criterion_group!(benches, geometry);
