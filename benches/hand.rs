//! Forward kinematics of a whole hand (the Allegro, 22 joints, 16 DOF) and one point Jacobian.
//! Run: `cargo bench --bench hand`. Skips where ../shared/hands/ is absent.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3, Vector3};
use warpgrasp::hand::{Kinematics, load_hand, point_jacobian};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/hands/allegro_hand/allegro_hand_right.urdf");
    let Ok(model) = load_hand(&path) else {
        eprintln!("skipped: {} not found", path.display());
        return;
    };
    let mut kinematics = Kinematics::new(&model);
    let q: Vec<f64> = (0..model.dof()).map(|i| 0.1 * i as f64).collect();
    let pose = Isometry3::translation(0.0, 0.0, 0.2);
    c.bench_function("hand/allegro_forward_kinematics", |b| {
        b.iter(|| kinematics.update(&model, black_box(&pose), black_box(&q)))
    });
    kinematics.update(&model, &pose, &q);
    let tip = model.links.len() - 1;
    let mut out = vec![Vector3::zeros(); 6 + model.dof()];
    c.bench_function("hand/allegro_point_jacobian", |b| {
        b.iter(|| {
            point_jacobian(
                &model,
                &kinematics,
                tip,
                black_box(&Point3::new(0.0, 0.0, 0.02)),
                &mut out,
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
