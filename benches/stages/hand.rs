//! Hand kinematics and collision: forward kinematics of a whole hand (the Allegro, 22 joints,
//! 16 DOF) and one point Jacobian; finger closing and collision removal of the DLR/HIT hand
//! around a 16k-face YCB mesh (the mustard bottle). Run: `cargo bench --bench stages -- hand/`. Parts skip
//! where ../shared/ is absent.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::dlr_hand;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::hand::{
    ClosingConfig, Kinematics, ObjectCollider, Push, RemovalConfig, close_fingers, load_hand,
    point_jacobian, remove_collisions,
};

fn kinematics(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/hands/allegro_hand/allegro_hand_right.urdf");
    let Ok(model) = load_hand(&path) else {
        eprintln!("skipped: {} not found", path.display());
        return;
    };
    let mut kinematics = Kinematics::new(&model);
    let q: Vec<f64> = (0..model.dof()).map(|i| 0.1 * i as f64).collect();
    let pose = Isometry3::translation(0.0, 0.0, 0.2);
    // Two configurations in turn, differing in the hand pose and every joint: an update keeps
    // the poses of links that did not move, so the same configuration twice would cost nothing.
    let other_q: Vec<f64> = q.iter().map(|v| v + 0.01).collect();
    let other_pose = Isometry3::translation(0.0, 0.001, 0.2);
    let configurations = [(pose, q.clone()), (other_pose, other_q)];
    let mut turn = 0;
    c.bench_function("hand/allegro_forward_kinematics", |b| {
        b.iter(|| {
            turn ^= 1;
            let (pose, q) = &configurations[turn];
            kinematics.update(&model, black_box(pose), black_box(q))
        })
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

fn collision(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mesh_path = root.join("../shared/objects/ycb/006_mustard_bottle/nontextured.ply");
    let Ok(mesh) = warpgrasp::io::load_mesh(&mesh_path, &Default::default()) else {
        eprintln!("skipped: {} not found", mesh_path.display());
        return;
    };
    let (hand, shapes) = dlr_hand();
    let object = ObjectCollider::new(&mesh).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    let centre = mesh.bounds().centre();
    // Palm (its front is +x, fingers along +z) facing the bottle's side, fingers along its axis,
    // 2 cm into it; removal pushes it out, closing wraps the fingers.
    let penetrating = Isometry3::from_parts(
        Translation3::new(centre.x - 0.04, centre.y, centre.z - 0.08),
        UnitQuaternion::identity(),
    );
    let removal_config = RemovalConfig::default();
    let removal = remove_collisions(
        &hand,
        &shapes,
        &object,
        &penetrating,
        &hand.open,
        &Push::Free,
        &removal_config,
        &mut kinematics,
    );
    assert!(removal.resolved);
    let config = ClosingConfig::default();
    let closing =
        close_fingers(&hand, &shapes, &object, &removal.pose, &hand.open, &config, &mut kinematics);
    eprintln!(
        "removal moved the palm {:.1} mm in {} iterations; closing made {} contacts in {} iterations",
        removal.translation * 1000.0,
        removal.iterations,
        closing.contacts.len(),
        closing.iterations
    );
    c.bench_function("hand/dlr_close_fingers_ycb16k", |b| {
        b.iter(|| {
            close_fingers(
                &hand,
                &shapes,
                &object,
                black_box(&removal.pose),
                &hand.open,
                &config,
                &mut kinematics,
            )
        })
    });
    c.bench_function("hand/dlr_remove_collisions_ycb16k", |b| {
        b.iter(|| {
            remove_collisions(
                &hand,
                &shapes,
                &object,
                black_box(&penetrating),
                &hand.open,
                &Push::Free,
                &removal_config,
                &mut kinematics,
            )
        })
    });
    c.bench_function("hand/collider_build_ycb16k", |b| {
        b.iter(|| ObjectCollider::new(black_box(&mesh)))
    });
}

criterion_group!(benches, kinematics, collision);
