//! Warping one contact at the paper's density, all three alphas together, pruned and brute force.
//! Run: `cargo bench --bench stages -- warp/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::cloud;
use nalgebra::Isometry3;
use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
use warpgrasp::io::{LoadOptions, load_mesh};
use warpgrasp::warp::{SourceContact, WarpConfig, WarpSearch, warp_contacts};

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let load = |name: &str| {
        load_mesh(root.join("datasets/default").join(name), &LoadOptions::default()).unwrap()
    };
    let (a, b) = (load("drill_00.ply"), load("drill_01.ply"));
    let (source, target) = (cloud(&a, 1), cloud(&b, 2));
    let contacts: Vec<SourceContact> =
        sample_surface(&a, &SamplingConfig { size: SampleSize::Count(15), seed: 4 })
            .unwrap()
            .surflets
            .iter()
            .map(|s| SourceContact {
                point: s.point,
                normal: s.normal.into_inner(),
                link: None,
                weight: 1.0,
            })
            .collect();
    // The instances share a canonical frame before their poses; use the true relative pose.
    let info = |name: &str| {
        warpgrasp::datasets::InstanceInfo::load(root.join("datasets/default").join(name)).unwrap()
    };
    let alignment: Isometry3<f64> =
        info("drill_01.json").pose() * info("drill_00.json").pose().inverse();
    let pruned = WarpConfig::default();
    let result = warp_contacts(&source, &target, &alignment, &contacts, &pruned).unwrap();
    eprintln!(
        "15 contacts: {} candidates, {} assignments begun ({:.1} % skipped), {} solved to the end",
        result.stats.candidates,
        result.stats.assignments,
        100.0 * result.stats.skipped_fraction,
        result.stats.completed
    );
    let mut group = c.benchmark_group("warp");
    group.sample_size(10);
    group.bench_function("one_contact_pruned", |bch| {
        bch.iter(|| {
            warp_contacts(&source, &target, &alignment, black_box(&contacts[..1]), &pruned).unwrap()
        })
    });
    group.bench_function("fifteen_contacts_pruned", |bch| {
        bch.iter(|| {
            warp_contacts(&source, &target, &alignment, black_box(&contacts), &pruned).unwrap()
        })
    });
    let brute = WarpConfig { search: WarpSearch::BruteForce, ..pruned.clone() };
    group.bench_function("one_contact_brute_force", |bch| {
        bch.iter(|| {
            warp_contacts(&source, &target, &alignment, black_box(&contacts[..1]), &brute).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
