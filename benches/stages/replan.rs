//! Replanning one contact variant of the DLR/HIT hand (Algorithm 1, all 110 candidates at the
//! paper's h_p = 100, h_r = 9) on the demo bottle, and the stage times.
//! Run: `cargo bench --bench stages -- replan/`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group};

use crate::fixtures::dlr_hand;
use warpgrasp::hand::ObjectCollider;
use warpgrasp::io::load_mesh;
use warpgrasp::quality::WrenchFrame;
use warpgrasp::replan::{ReachTarget, ReplanConfig, Scene, Status, load_source_grasp, replan};

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (hand, shapes) = dlr_hand();
    let mesh = load_mesh(root.join("datasets/demo/bottle.obj"), &Default::default()).unwrap();
    let object = ObjectCollider::new(&mesh).unwrap();
    let grasp = load_source_grasp(root.join("datasets/demo/bottle_grasp.toml")).unwrap();
    let config = ReplanConfig::default();
    let (_, contacts) = grasp.contacts(&hand, &shapes, &object, &config.closing).unwrap();
    // The identity transfer: the source contacts are the targets.
    let targets: Vec<ReachTarget> = contacts
        .iter()
        .filter_map(|c| {
            let link = hand.model.link(c.link.as_deref()?)?;
            Some(ReachTarget {
                point: c.point,
                normal: nalgebra::UnitVector3::new_normalize(c.normal),
                reference_point: hand.reference_points.iter().position(|r| r.link == link)?,
                weight: c.weight,
            })
        })
        .collect();
    let scene = Scene {
        hand: &hand,
        shapes: &shapes,
        object: &object,
        frame: WrenchFrame::of(&mesh.mass_properties()),
    };
    let result = replan(&scene, &targets, &grasp.pose, &config);
    let ok = result.candidates.iter().filter(|c| c.status == Status::Ok).count();
    eprintln!(
        "{} candidates, {ok} FC; stage times (ms): reach {:.1}, feasibility {:.1}, sampling {:.0}, realignment {:.0}",
        result.candidates.len(),
        result.times.reach_us as f64 / 1e3,
        result.times.feasibility_us as f64 / 1e3,
        result.times.sampling_us as f64 / 1e3,
        result.times.realignment_us as f64 / 1e3
    );
    let mut group = c.benchmark_group("replan");
    group.sample_size(10);
    group.bench_function("dlr_one_variant_bottle", |b| {
        b.iter(|| replan(&scene, black_box(&targets), &grasp.pose, &config))
    });
    group.finish();
}

criterion_group!(benches, bench);
