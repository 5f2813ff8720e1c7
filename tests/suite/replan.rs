//! Grasp replanning (Algorithm 1) and the naive baseline.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::geometry::{Mesh, primitives};
use warpgrasp::hand::*;
use warpgrasp::quality::WrenchFrame;
use warpgrasp::replan::*;

use crate::common::dlr;

fn cylinder(motion: &Isometry3<f64>) -> Mesh {
    let along_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    primitives::cylinder(0.03, 0.25, 64)
        .transformed(&(motion * Isometry3::from_parts(Translation3::new(0.05, 0.0, 0.15), along_y)))
}

/// The DLR hand closed on the cylinder from the identity pose: the source grasp, its targets
/// (its own contacts on links with reference points) and its closed joints.
fn source(
    hand: &Hand,
    shapes: &HandShapes,
    object: &ObjectCollider,
) -> (Vec<ReachTarget>, Vec<f64>) {
    let mut kinematics = Kinematics::new(&hand.model);
    let closing = close_fingers(
        hand,
        shapes,
        object,
        &Isometry3::identity(),
        &hand.open,
        &ClosingConfig::default(),
        &mut kinematics,
    );
    let targets = closing
        .contacts
        .iter()
        .filter_map(|c| {
            Some(ReachTarget {
                point: c.point,
                normal: c.normal,
                reference_point: c.reference_point?,
                weight: 1.0,
            })
        })
        .collect();
    (targets, closing.q)
}

fn scene_parts(motion: &Isometry3<f64>) -> (Hand, HandShapes, Mesh, ObjectCollider) {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let mesh = cylinder(motion);
    let object = ObjectCollider::new(&mesh).unwrap();
    (hand, shapes, mesh, object)
}

/// Fewer samples than the paper's, to keep the suite fast; the stages are the same.
fn quick() -> ReplanConfig {
    ReplanConfig { pose_samples: 20, ..ReplanConfig::default() }
}

#[test]
fn the_reach_gradient_matches_central_differences() {
    let (hand, shapes, _, object) = scene_parts(&Isometry3::identity());
    let (targets, _) = source(&hand, &shapes, &object);
    let start = Isometry3::from_parts(
        Translation3::new(0.01, -0.02, 0.005),
        UnitQuaternion::from_euler_angles(0.1, -0.2, 0.05),
    );
    let config = ReplanConfig::default();
    let problem = ReachProblem::new(&hand, &targets, &start, &config);
    let n = problem.dimension();
    let mut kinematics = Kinematics::new(&hand.model);
    let mut jacobian = vec![Vector3::zeros(); n];
    for trial in 0..5 {
        let x: Vec<f64> = (0..n)
            .map(|i| {
                if i < 3 {
                    0.01 * ((i + trial) as f64).sin()
                } else if i < 6 {
                    0.2 * ((i * 7 + trial) as f64).cos()
                } else {
                    0.3 + 0.1 * ((i + trial) as f64).sin()
                }
            })
            .collect();
        let mut gradient = vec![0.0; n];
        problem.cost(&x, Some(&mut gradient), &mut kinematics, &mut jacobian);
        for k in 0..n {
            let h = 1e-6;
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[k] += h;
            minus[k] -= h;
            let numeric = (problem.cost(&plus, None, &mut kinematics, &mut jacobian)
                - problem.cost(&minus, None, &mut kinematics, &mut jacobian))
                / (2.0 * h);
            let scale = numeric.abs().max(1.0);
            assert!(
                (gradient[k] - numeric).abs() / scale < 1e-5,
                "variable {k}: {} vs {numeric}",
                gradient[k]
            );
        }
    }
}

#[test]
fn the_optimiser_lowers_f_c_and_keeps_joint_limits() {
    let (hand, shapes, _, object) = scene_parts(&Isometry3::identity());
    let (targets, _) = source(&hand, &shapes, &object);
    for start in [
        Isometry3::identity(),
        Isometry3::from_parts(
            Translation3::new(-0.02, 0.01, -0.01),
            UnitQuaternion::from_euler_angles(0.2, 0.1, -0.1),
        ),
    ] {
        let reach = optimise_reach(&hand, &targets, &start, &hand.open, &ReplanConfig::default());
        assert!(reach.cost < 0.5 * reach.initial_cost, "{} -> {}", reach.initial_cost, reach.cost);
        for (i, &v) in reach.q.iter().enumerate() {
            let (lo, hi) = hand.model.joints[hand.model.dofs[i]].limits;
            assert!((lo..=hi).contains(&v), "joint {i} = {v} outside {lo}..{hi}");
        }
        // The mimic distal joints follow by construction: q holds actuated joints only.
        assert_eq!(reach.q.len(), 15);
    }
}

#[test]
fn a_grasp_transferred_onto_its_own_object_is_force_closure_and_near_the_source() {
    let (hand, shapes, mesh, object) = scene_parts(&Isometry3::identity());
    let (targets, q_source) = source(&hand, &shapes, &object);
    let scene = Scene {
        hand: &hand,
        shapes: &shapes,
        object: &object,
        frame: WrenchFrame::of(&mesh.mass_properties()),
    };
    // The source was made by closing the open hand, which the open pre-grasp repeats (the
    // preshaped one curls the fingertips onto the cylinder first: see `Pregrasp::Preshaped`).
    let config =
        ReplanConfig { pregrasp: Pregrasp::Open, selection: Selection::Reference, ..quick() };
    let result = replan(&scene, &targets, &Isometry3::identity(), &config);
    // The source configuration itself scores this (independent of the replanner).
    let mut kinematics = Kinematics::new(&hand.model);
    let closing = close_fingers(
        &hand,
        &shapes,
        &object,
        &Isometry3::identity(),
        &hand.open,
        &ClosingConfig::default(),
        &mut kinematics,
    );
    kinematics.update(&hand.model, &Isometry3::identity(), &q_source);
    let source_f_g =
        functional_distance(&hand, &kinematics, &targets, &closing.contacts, Selection::Reference);
    let feasibility = &result.candidates[0];
    assert_eq!(feasibility.stage, Stage::Feasibility);
    assert_eq!(feasibility.status, Status::Ok, "{feasibility:?}");
    let best = &result.candidates[result.best.unwrap()];
    eprintln!(
        "f_g: source {source_f_g:.4}, feasibility {:.4}, best {:.4} ({:?})",
        feasibility.f_g, best.f_g, best.stage
    );
    assert!(feasibility.f_g < 0.1, "feasibility f_g {}", feasibility.f_g);
    // About 1 cm of mean position error per contact; the source configuration scores 0.016.
    assert!(best.f_g < 0.08, "best f_g {} vs the source's {source_f_g}", best.f_g);
    assert_eq!(result.candidates.len(), 1 + 20 + 9);
}

#[test]
fn a_rigidly_moved_copy_gives_the_same_result_moved() {
    let motion = Isometry3::from_parts(
        Translation3::new(0.3, -0.1, 0.2),
        UnitQuaternion::from_euler_angles(0.5, -0.3, 1.2),
    );
    let mut results = Vec::new();
    for m in [Isometry3::identity(), motion] {
        let (hand, shapes, mesh, object) = scene_parts(&m);
        let mut kinematics = Kinematics::new(&hand.model);
        let closing = close_fingers(
            &hand,
            &shapes,
            &object,
            &m,
            &hand.open,
            &ClosingConfig::default(),
            &mut kinematics,
        );
        let targets: Vec<ReachTarget> = closing
            .contacts
            .iter()
            .filter_map(|c| {
                Some(ReachTarget {
                    point: c.point,
                    normal: c.normal,
                    reference_point: c.reference_point?,
                    weight: 1.0,
                })
            })
            .collect();
        let scene = Scene {
            hand: &hand,
            shapes: &shapes,
            object: &object,
            frame: WrenchFrame::of(&mesh.mass_properties()),
        };
        let config = ReplanConfig { pose_samples: 5, realignments: 3, ..ReplanConfig::default() };
        results.push(replan(&scene, &targets, &m, &config));
    }
    let (a, b) = (&results[0], &results[1]);
    let (ra, rb) = (a.reach.as_ref().unwrap(), b.reach.as_ref().unwrap());
    // The targets come from closing, which stops each link somewhere within its last step of
    // the touch (0.125 to 0.5 mm), so the two closings differ by a step here and there (the
    // distance grids are aligned with each object frame, and the hand's own touches add more
    // thresholds): the two optima differ by 0.2 %.
    assert!((ra.cost - rb.cost).abs() < 1e-2 * ra.cost.max(1.0), "{} vs {}", ra.cost, rb.cost);
    // Collision removal and closing branch on thresholds, so later stages may differ by
    // rounding; the optimum and the feasibility candidate must not.
    let (fa, fb) = (&a.candidates[0], &b.candidates[0]);
    assert_eq!(fa.status, fb.status);
    assert!((fa.f_g - fb.f_g).abs() < 0.1 * fa.f_g.max(1e-3), "{} vs {}", fa.f_g, fb.f_g);
    let moved = motion * ra.pose;
    assert!((moved.translation.vector - rb.pose.translation.vector).norm() < 1e-3);
    assert!(moved.rotation.angle_to(&rb.pose.rotation) < 1e-2);
}

#[test]
fn the_same_seed_gives_the_same_candidates_and_the_naive_method_runs_the_same_stages() {
    let (hand, shapes, mesh, object) = scene_parts(&Isometry3::identity());
    let (targets, q_source) = source(&hand, &shapes, &object);
    let scene = Scene {
        hand: &hand,
        shapes: &shapes,
        object: &object,
        frame: WrenchFrame::of(&mesh.mass_properties()),
    };
    let config = ReplanConfig { pose_samples: 6, realignments: 3, ..ReplanConfig::default() };
    let strip = |r: &Replan| {
        r.candidates.iter().map(|c| (c.status, c.f_g.to_bits(), c.q.clone())).collect::<Vec<_>>()
    };
    assert_eq!(
        strip(&replan(&scene, &targets, &Isometry3::identity(), &config)),
        strip(&replan(&scene, &targets, &Isometry3::identity(), &config))
    );
    let other = ReplanConfig { seed: 1, ..config.clone() };
    assert_ne!(
        strip(&replan(&scene, &targets, &Isometry3::identity(), &config)),
        strip(&replan(&scene, &targets, &Isometry3::identity(), &other))
    );
    let naive = replan_naive(&scene, &Isometry3::identity(), &q_source, &config);
    assert!(naive.reach.is_none());
    assert_eq!(naive.candidates.len(), 1 + 6 + 3);
    // At the source pose with the open hand the naive feasibility candidate is the source grasp.
    assert_eq!(naive.candidates[0].status, Status::Ok);
    assert!(naive.candidates[0].f_g < 1e-9, "joint distance {}", naive.candidates[0].f_g);
}

#[test]
fn sampled_rotations_stay_within_the_angle_and_fill_it_uniformly() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let max = 0.5;
    let angles: Vec<f64> =
        (0..4000).map(|_| sample_rotation_within(&mut rng, max).angle()).collect();
    assert!(angles.iter().all(|&a| a <= max));
    // Uniform on SO(3) restricted to the cap: P(angle <= t) = (t - sin t) / (max - sin max).
    let cdf = |t: f64| (t - t.sin()) / (max - max.sin());
    for t in [0.2, 0.3, 0.4] {
        let fraction = angles.iter().filter(|&&a| a <= t).count() as f64 / angles.len() as f64;
        assert!(
            (fraction - cdf(t)).abs() < 0.03,
            "P(angle <= {t}) = {fraction}, expected {}",
            cdf(t)
        );
    }
}

#[test]
fn f_g_measures_the_reference_point_or_the_capped_contact_distance_as_the_selection_says() {
    let hand = dlr();
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
    let r = &hand.reference_points[0];
    let at = kinematics.point(r.link, &r.point);
    let up = nalgebra::UnitVector3::new_normalize(Vector3::z());
    // The warped contact sits exactly at the reference point, weight 2.
    let target = ReachTarget { point: at, normal: up, reference_point: 0, weight: 2.0 };
    // The link touches 5 mm from it, where the surface normal is tilted by 0.2 rad.
    let tilted =
        nalgebra::UnitVector3::new_normalize(Vector3::new(0.2f64.sin(), 0.0, 0.2f64.cos()));
    let touch = |offset: f64, link: usize| HandContact {
        link,
        point: at + Vector3::new(offset, 0.0, 0.0),
        normal: tilted,
        distance: 0.0,
        reference_point: None,
    };
    let score = |contacts: &[HandContact], selection| {
        functional_distance(&hand, &kinematics, &[target], contacts, selection)
    };
    // Eq. 2: d = e / 4 + theta / 100 + e theta, for a distance e (m) and an angle theta (rad).
    let d = |e: f64, theta: f64| e / 4.0 + theta / 100.0 + e * theta;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    // Eq. 9: the reference point (e = 0) with the contact's normal.
    assert!(close(score(&[touch(0.005, r.link)], Selection::Reference), 2.0 * d(0.0, 0.2)));
    // Contacts: kappa times the distance to the contact, 5 mm.
    assert!(close(score(&[touch(0.005, r.link)], Selection::Contacts), 2.0 * 0.005));
    // Of two contacts of the link, the one nearest the warped point; another link's contact,
    // nearer still, does not count.
    let other = hand.reference_points.iter().find(|p| p.link != r.link).unwrap().link;
    let contacts = [touch(0.009, r.link), touch(0.003, r.link), touch(0.001, other)];
    assert!(close(score(&contacts, Selection::Contacts), 2.0 * 0.003));
    // Beyond the cap, and for a link that touches nothing, the cap.
    assert!(close(score(&[touch(0.05, r.link)], Selection::Contacts), 2.0 * CONTACT_RADIUS));
    assert!(close(score(&[touch(0.001, other)], Selection::Contacts), 2.0 * CONTACT_RADIUS));
    // Eq. 9 for a link that touches nothing: its reference point, facing away.
    assert!(score(&[touch(0.001, other)], Selection::Reference) > 0.0);
}
