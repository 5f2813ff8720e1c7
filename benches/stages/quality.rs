//! Grasp-quality hot paths: the force-closure LP and the qhull epsilon, on contact sets sampled
//! from the demo bottle, as a function of the number of wrenches.
//!
//! Run: `bash scripts/bench-quality.sh`, which also times SciPy on the same wrench sets
//! (written to target/quality-bench-sets.json) for the speed ratio.

use std::hint::black_box;
use std::path::Path;

use criterion::{BenchmarkId, Criterion, criterion_group};
use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
use warpgrasp::io::{LoadOptions, load_mesh};
use warpgrasp::quality::{
    Contact, QualityConfig, Wrench, WrenchFrame, epsilon, force_closure, hull_quality,
    primitive_wrenches,
};

/// The first force-closure contact set of `count` contacts sampled from the bottle.
fn fc_wrenches(count: usize) -> Vec<Wrench> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mesh = load_mesh(root.join("datasets/demo/bottle.obj"), &LoadOptions::default()).unwrap();
    let frame = WrenchFrame::of(&mesh.mass_properties());
    (0..)
        .find_map(|seed| {
            let config = SamplingConfig { size: SampleSize::Count(count), seed };
            let contacts: Vec<Contact> = sample_surface(&mesh, &config)
                .unwrap()
                .surflets
                .iter()
                .map(|&s| Contact::from(s))
                .collect();
            let mut w = Vec::new();
            primitive_wrenches(&contacts, &frame, &QualityConfig::default(), &mut w);
            force_closure(&w).fc.then_some(w)
        })
        .unwrap()
}

fn quality(c: &mut Criterion) {
    let counts = [4, 8, 12, 15];
    let sets: Vec<_> = counts.iter().map(|&n| fc_wrenches(n)).collect();
    let json: Vec<Vec<[f64; 6]>> =
        sets.iter().map(|s| s.iter().map(|w| (*w).into()).collect()).collect();
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/quality-bench-sets.json");
    std::fs::write(out, serde_json::to_string(&json).unwrap()).unwrap();

    let mut group = c.benchmark_group("quality");
    for (n, wrenches) in counts.iter().zip(&sets) {
        let label = format!("{n}x8");
        group.bench_with_input(BenchmarkId::new("force_closure", &label), wrenches, |b, w| {
            b.iter(|| force_closure(black_box(w)))
        });
        group.bench_with_input(BenchmarkId::new("epsilon_volume", &label), wrenches, |b, w| {
            b.iter(|| hull_quality(black_box(w)).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("epsilon", &label), wrenches, |b, w| {
            b.iter(|| epsilon(black_box(w)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, quality);
