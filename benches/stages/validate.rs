//! Physics validation: the six-direction test of the committed bottle body grasp on its 20k-face
//! source object (the actuated DLR/HIT II), and the object's simulation body (its triangle mesh
//! and mass properties), built once per object.
//! Run: `cargo bench --bench stages -- validate/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::dlr_hand;
use warpgrasp::hand::{ClosingConfig, Kinematics, ObjectCollider, close_fingers};
use warpgrasp::io::load_mesh;
use warpgrasp::replan::load_source_grasp;
use warpgrasp::validate::{SimObject, ValidateConfig, validate_grasp};

fn validation(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (hand, shapes) = dlr_hand();
    let mesh = load_mesh(root.join("datasets/default/bottle_00.ply"), &Default::default()).unwrap();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let grasp = load_source_grasp(root.join("datasets/grasps/bottle_00_body.toml")).unwrap();
    let q = grasp.joint_vector(&hand).unwrap();
    let closed = close_fingers(
        &hand,
        &shapes,
        &collider,
        &grasp.pose,
        &q,
        &ClosingConfig::default(),
        &mut Kinematics::new(&hand.model),
    );
    let config = ValidateConfig::default();
    let mut group = c.benchmark_group("validate");
    group.sample_size(10);
    group.bench_function("bottle_sim_object", |b| {
        b.iter(|| SimObject::new(black_box(&mesh), &config).unwrap())
    });
    // The default (exact) simulation mesh and the one simplified within 0.5 mm.
    for (name, tolerance) in [("", config.mesh_tolerance), ("_simplified_mesh", 0.0005)] {
        let config = ValidateConfig { mesh_tolerance: tolerance, ..config };
        let object = SimObject::new(&mesh, &config).unwrap();
        group.bench_function(format!("bottle_six_directions{name}"), |b| {
            b.iter(|| {
                validate_grasp(
                    &hand,
                    &shapes,
                    &object,
                    &collider,
                    &grasp.pose,
                    black_box(&closed.q),
                    &config,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, validation);
