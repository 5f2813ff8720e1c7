//! Transfers between instances of each category of the default dataset: a force-closure source
//! grasp is found on instance 0 by trying hand poses around it, then transferred (align, warp,
//! replan with 20 pose samples, at most 2 variants) onto instances 1 and 2 (about 20 s); a
//! transfer counts when its best force-closure candidate touches the warped contacts (half
//! their weight within 15 mm on the same link), not merely when one exists. `--nocapture`
//! prints each pair and the time per variant.

use std::path::Path;

use nalgebra::{Isometry3, Translation3, Vector3};
use rand::SeedableRng;
use warpgrasp::align::{AlignConfig, align};
use warpgrasp::geometry::{Mesh, SamplingConfig, SurfletCloud, sample_surface};
use warpgrasp::hand::*;
use warpgrasp::io::load_mesh;
use warpgrasp::quality::{Contact, QualityConfig, QualityEvaluator, WrenchFrame};
use warpgrasp::replan::*;
use warpgrasp::warp::{SourceContact, WarpConfig, warp_contacts};

use crate::common::trials;

/// The hand-frame point a grasped object's centre sits at in a DLR power grasp (between the
/// palm's front and the curled fingers, as in the cylinder tests).
const GRASP_CENTRE: [f64; 3] = [0.05, 0.0, 0.15];

/// A force-closure grasp of `mesh` by trying orientations about its centre of mass: the hand's
/// grasp centre on the object's, pushed out of collision with the hand open, fingers closed.
fn find_source_grasp(
    hand: &Hand,
    shapes: &HandShapes,
    mesh: &Mesh,
    object: &ObjectCollider,
) -> Option<(Isometry3<f64>, Vec<SourceContact>)> {
    let centre = mesh.mass_properties().centre_of_mass;
    let mut evaluator =
        QualityEvaluator::new(WrenchFrame::of(&mesh.mass_properties()), QualityConfig::default());
    let mut kinematics = Kinematics::new(&hand.model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..60 {
        let rotation = sample_rotation_within(&mut rng, std::f64::consts::PI);
        let pose = Isometry3::from_parts(
            Translation3::from(centre.coords - rotation * Vector3::from(GRASP_CENTRE)),
            rotation,
        );
        let removal = remove_collisions(
            hand,
            shapes,
            object,
            &pose,
            &hand.open,
            &Push::Free,
            &RemovalConfig::default(),
            &mut kinematics,
        );
        if !removal.resolved {
            continue;
        }
        let closing = close_fingers(
            hand,
            shapes,
            object,
            &removal.pose,
            &removal.q,
            &ClosingConfig::default(),
            &mut kinematics,
        );
        let with_reference =
            closing.contacts.iter().filter(|c| c.reference_point.is_some()).count();
        let contacts: Vec<Contact> =
            closing.contacts.iter().map(|c| Contact::new(c.point, c.normal.into_inner())).collect();
        if with_reference >= 4 && evaluator.evaluate(&contacts).fc {
            let source = closing
                .contacts
                .iter()
                .map(|c| SourceContact {
                    point: c.point,
                    normal: c.normal.into_inner(),
                    link: Some(hand.model.links[c.link].clone()),
                    weight: 1.0,
                })
                .collect();
            return Some((removal.pose, source));
        }
    }
    None
}

/// How close (m) a candidate's contact must be to a warped contact to touch it: the functional
/// judge's radius.
const CLOSE: f64 = 0.015;
/// The share of the warped contacts' weight a transferred grasp must touch: the judge's.
const CLOSE_SHARE: f64 = 0.5;

/// The share of the weight of `targets` (the warped contacts a variant's replanning aimed at)
/// that a contact of `contacts` on the target's link lies within [`CLOSE`] of.
fn share_near(hand: &Hand, targets: &[ReachTarget], contacts: &[CandidateContact]) -> f64 {
    let total: f64 = targets.iter().map(|t| t.weight).sum();
    let touched: f64 = targets
        .iter()
        .filter(|t| {
            let link = hand.reference_points[t.reference_point].link;
            contacts.iter().any(|c| c.link == link && (c.point - t.point).norm() <= CLOSE)
        })
        .map(|t| t.weight)
        .sum();
    if total > 0.0 { touched / total + 0.0 } else { 0.0 }
}

#[test]
fn most_category_pairs_transfer_to_a_force_closure_grasp_at_the_warped_contacts() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let hand = load_hand_description(root.join("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let config = ReplanConfig { pose_samples: 20, ..ReplanConfig::default() };
    let (mut pairs, mut fc, mut no_source) = (0, 0, Vec::new());
    let mut variant_times = Vec::new();
    for category in
        ["spray_bottle", "joystick", "shovel_handle", "drill", "mug", "bottle", "hammer"]
    {
        let path = |i: usize| root.join(format!("datasets/default/{category}_{i:02}.ply"));
        let source_mesh = load_mesh(path(0), &Default::default()).unwrap();
        let source_object = ObjectCollider::new(&source_mesh).unwrap();
        let Some((pose, contacts)) =
            find_source_grasp(&hand, &shapes, &source_mesh, &source_object)
        else {
            no_source.push(category);
            continue;
        };
        let cloud = |mesh: &Mesh, seed| {
            SurfletCloud::new(
                sample_surface(mesh, &SamplingConfig { seed, ..Default::default() })
                    .unwrap()
                    .surflets,
            )
        };
        let source = cloud(&source_mesh, 0);
        // Onto one target per category by default, two with WARPGRASP_FULL_TESTS.
        for i in 1..=trials(1, 2) {
            let target_mesh = load_mesh(path(i), &Default::default()).unwrap();
            let target = cloud(&target_mesh, 1);
            let alignment = align(&source, &target, &AlignConfig::default()).unwrap();
            let warp = warp_contacts(
                &source,
                &target,
                &alignment.transform,
                &contacts,
                &WarpConfig::default(),
            )
            .unwrap();
            let object = ObjectCollider::new(&target_mesh).unwrap();
            let scene = Scene {
                hand: &hand,
                shapes: &shapes,
                object: &object,
                frame: WrenchFrame::of(&target_mesh.mass_properties()),
            };
            let start = alignment.transform * pose;
            // A transfer succeeds when the best (lowest f_g) valid candidate of one of the first
            // two variants touches where the warped contacts are: CLOSE_SHARE of their weight
            // within CLOSE of a contact of the candidate on the same link.
            let mut shares = Vec::new();
            let found = warp.variants.iter().take(2).any(|variant| {
                let targets = variant_targets(&hand, &warp, variant);
                let clock = std::time::Instant::now();
                let replanned = replan(&scene, &targets, &start, &config);
                variant_times.push(clock.elapsed().as_secs_f64());
                let Some(best) = replanned.best else { return false };
                let share = share_near(&hand, &targets, &replanned.candidates[best].contacts);
                shares.push(share);
                share >= CLOSE_SHARE
            });
            pairs += 1;
            fc += usize::from(found);
            eprintln!(
                "{category} 0 -> {i}: {} (shares of the warped contacts' weight touched: {shares:.2?})",
                match (found, shares.is_empty()) {
                    (true, _) => "FC, at the warped contacts",
                    (false, false) => "FC, but away from the warped contacts",
                    (false, true) => "no FC grasp",
                }
            );
        }
    }
    let mean = variant_times.iter().sum::<f64>() / variant_times.len() as f64;
    eprintln!(
        "{} variants replanned, {mean:.3} s each on average (30 candidates)",
        variant_times.len()
    );
    eprintln!(
        "{fc}/{pairs} pairs transferred to a force-closure grasp at the warped contacts; no source grasp found for {no_source:?}"
    );
    assert!(no_source.len() <= 2, "{no_source:?}");
    // A majority (4 of 7 when written: spray bottle, mug and bottle have force-closure grasps,
    // but their best ones touch only a third of the warped contacts, the other links touching
    // nothing once the fingers close; counting any force-closure grasp, 7 of 7 passed).
    assert!(2 * fc > pairs, "{fc}/{pairs}");
}
