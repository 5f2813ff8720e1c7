//! Rendering: one 800x600 picture of a grasp (a 20k-face default-set drill with the DLR/HIT II
//! hand and contact markers), and its .glb bytes. Run: `cargo bench --bench stages -- render/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::dlr_hand;
use warpgrasp::hand::{ClosingConfig, ObjectCollider};
use warpgrasp::io::load_mesh;
use warpgrasp::render::{Marker, glb, grasp_scene};
use warpgrasp::replan::load_source_grasp;

fn render(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (hand, shapes) = dlr_hand();
    let mesh = load_mesh(root.join("datasets/default/drill_00.ply"), &Default::default()).unwrap();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let grasp = load_source_grasp(root.join("datasets/grasps/drill_00_trigger.toml")).unwrap();
    let (q, contacts) =
        grasp.contacts(&hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
    let markers: Vec<Marker> = contacts
        .iter()
        .map(|c| Marker {
            link: c.link.clone().unwrap_or_default(),
            point: c.point,
            normal: nalgebra::UnitVector3::try_new(c.normal, 1e-9),
        })
        .collect();
    eprintln!("{} object faces", mesh.triangles().len());
    let mut group = c.benchmark_group("render");
    group.sample_size(20);
    group.bench_function("grasp_png_800x600", |b| {
        b.iter(|| {
            let scene =
                grasp_scene(&mesh, Some((&hand, &shapes, &grasp.pose, &q)), &markers, &markers);
            black_box(scene.render(800, 600, [255, 255, 255]))
        })
    });
    let scene = grasp_scene(&mesh, Some((&hand, &shapes, &grasp.pose, &q)), &markers, &markers);
    group.bench_function("grasp_glb", |b| b.iter(|| glb(black_box(&scene)).unwrap()));
    group.finish();
}

criterion_group!(benches, render);
