//! Roles (finger and segment) on the three hands, against the links their URDFs and makers name
//! for those phalanges; recipes that name roles or the palm, and what a hand without a finger
//! does with one; the palm's reference point against the palms' collision boxes.

use std::path::Path;

use nalgebra::{Isometry3, Point3, Vector3};
use warpgrasp::Error;
use warpgrasp::datasets::{GroundTruth, InstanceInfo};
use warpgrasp::eval::{ContactLink, load_recipe, recipe_targets};
use warpgrasp::hand::{
    CollisionGeometry, Hand, Kinematics, Role, RoleLink, Segment, load_hand_description,
};
use warpgrasp::io::load_mesh;

use crate::common::repo;

fn role(finger: &str, segment: Segment) -> Role {
    Role { finger: finger.into(), segment }
}

fn link_of(hand: &Hand, finger: &str, segment: Segment) -> String {
    match hand.role_link(&role(finger, segment)) {
        RoleLink::Link(l) => hand.model.links[l].clone(),
        other => panic!("{finger} {segment}: {other:?}"),
    }
}

#[test]
fn the_dlr_hand_s_roles_are_its_named_phalanges() {
    let hand = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    // Our URDF names every phalanx FINGER_SEGMENT.
    for finger in ["thumb", "index", "middle", "ring", "little"] {
        for segment in Segment::ALL {
            assert_eq!(link_of(&hand, finger, segment), format!("{finger}_{segment}"));
        }
    }
}

#[test]
fn the_allegro_hand_s_roles_follow_its_joint_numbering_with_fingertips_distal() {
    let hand =
        load_hand_description(repo("datasets/hands/allegro/allegro_hand_right.toml")).unwrap();
    // Allegro: joint k.0 moves link_k.0; joints 0, 4, 8, 12 are the knuckles' first joints, the
    // next three of each finger its phalanges; link_N.0_tip is the fingertip fixed to the last.
    for (finger, first) in [("index", 0), ("middle", 4), ("ring", 8), ("thumb", 12)] {
        assert_eq!(link_of(&hand, finger, Segment::Proximal), format!("link_{}.0", first + 1));
        assert_eq!(link_of(&hand, finger, Segment::Medial), format!("link_{}.0", first + 2));
        assert_eq!(link_of(&hand, finger, Segment::Distal), format!("link_{}.0_tip", first + 3));
    }
    assert_eq!(hand.role_link(&role("little", Segment::Distal)), RoleLink::NoFinger);
}

#[test]
fn the_leap_hand_s_proximal_phalanx_follows_both_knuckle_joints() {
    let path = repo("datasets/hands/leap/leap_hand_right.toml");
    let hand = load_hand_description(path).unwrap();
    // LEAP: flexion "1", then abduction "0" (child `pip`, the proximal phalanx), then "2"
    // (`dip`) and "3" (`fingertip`); the other fingers' links carry suffixes _2 and _3.
    for (finger, suffix) in [("index", ""), ("middle", "_2"), ("ring", "_3")] {
        assert_eq!(link_of(&hand, finger, Segment::Proximal), format!("pip{suffix}"));
        assert_eq!(link_of(&hand, finger, Segment::Medial), format!("dip{suffix}"));
        assert_eq!(link_of(&hand, finger, Segment::Distal), format!("fingertip{suffix}"));
    }
    assert_eq!(link_of(&hand, "thumb", Segment::Distal), "thumb_fingertip");
    assert_eq!(hand.role_link(&role("little", Segment::Proximal)), RoleLink::NoFinger);
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_recipe_names_roles_or_links_and_refuses_a_mixture() {
    let dir = tempfile::tempdir().unwrap();
    let recipe = load_recipe(write(
        dir.path(),
        "ok.toml",
        r#"
[[contact]]
finger = "index"
segment = "distal"
part = "trigger"
at = [0.0, 0.0, 0.1]

[[contact]]
link = "thumb_distal"
part = "grip"
at = [0.0, 0.0, 0.0]

[[contact]]
palm = true
part = "grip"
at = [0.0, 0.0, 0.0]
"#,
    ))
    .unwrap();
    assert_eq!(recipe.hand, None);
    assert_eq!(recipe.contacts[0].link, ContactLink::Role(role("index", Segment::Distal)));
    assert_eq!(recipe.contacts[1].link, ContactLink::Link("thumb_distal".into()));
    assert_eq!(recipe.contacts[2].link, ContactLink::Palm);
    for (name, contact, needle) in [
        ("palm_and_link.toml", "palm = true\nlink = \"palm\"", "give no `finger`"),
        (
            "palm_and_role.toml",
            "palm = true\nfinger = \"index\"\nsegment = \"distal\"",
            "give no `finger`",
        ),
        (
            "palm_twice.toml",
            "palm = true\npart = \"p\"\nat = [0.0, 0.0, 0.0]\n[[contact]]\npalm = true",
            "palm appears twice",
        ),
        (
            "both.toml",
            "link = \"a\"\nfinger = \"index\"\nsegment = \"distal\"",
            "either `finger` and `segment`",
        ),
        ("neither.toml", "", "either `finger` and `segment`"),
        ("segment.toml", "finger = \"index\"\nsegment = \"tip\"", "unknown segment \"tip\""),
        (
            "twice.toml",
            "finger = \"index\"\nsegment = \"distal\"\npart = \"p\"\nat = [0.0, 0.0, 0.0]\n\
             [[contact]]\nfinger = \"index\"\nsegment = \"distal\"",
            "appears twice",
        ),
    ] {
        let text = format!("[[contact]]\n{contact}\npart = \"p\"\nat = [0.0, 0.0, 0.0]\n");
        let path = write(dir.path(), name, &text);
        match load_recipe(&path) {
            Err(Error::InvalidFile { path: p, detail, .. }) => {
                assert_eq!(p, path);
                assert!(detail.contains(needle), "{name}: {detail}");
            }
            other => panic!("{name}: {other:?}"),
        }
    }
}

#[test]
fn a_hand_without_the_little_finger_leaves_its_contact_out_unless_it_is_a_key() {
    // The drill handle recipe wraps all five fingers round the grip.
    let recipe = load_recipe(repo("datasets/recipes/drill_handle.toml")).unwrap();
    let mesh_path = repo("datasets/default/drill_00.ply");
    let mesh = load_mesh(&mesh_path, &Default::default()).unwrap();
    let info = InstanceInfo::load(mesh_path.with_extension("json")).unwrap();
    let truth = GroundTruth::new(&mesh).unwrap();
    let dlr = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let allegro =
        load_hand_description(repo("datasets/hands/allegro/allegro_hand_right.toml")).unwrap();
    let on_dlr = recipe_targets(&dlr, &mesh, &truth, &info, &recipe).unwrap();
    let on_allegro = recipe_targets(&allegro, &mesh, &truth, &info, &recipe).unwrap();
    let links = |t: &warpgrasp::eval::RecipeTargets| -> Vec<String> {
        t.reference.iter().map(|r| r.link.clone()).collect()
    };
    let (dlr_links, allegro_links) = (links(&on_dlr), links(&on_allegro));
    assert!(on_dlr.dropped.is_empty());
    assert_eq!(on_dlr.targets.len(), recipe.contacts.len());
    assert!(dlr_links.contains(&"little_distal".to_string()));
    assert_eq!(on_allegro.dropped, ["little distal"]);
    assert_eq!(on_allegro.targets.len(), recipe.contacts.len() - 1);
    assert!(allegro_links.iter().all(|l| allegro.model.link(l).is_some()), "{:?}", allegro_links);
    // The remaining contacts keep the recipe's weights and the same surface targets.
    for (target, link) in on_allegro.targets.iter().zip(&allegro_links) {
        let finger = ["index", "middle", "ring", "thumb"]
            .into_iter()
            .find(|f| link_of(&allegro, f, Segment::Distal) == *link)
            .unwrap();
        let j = dlr_links.iter().position(|l| *l == format!("{finger}_distal")).unwrap();
        assert_eq!(target.weight, on_dlr.targets[j].weight, "{finger}");
        assert_eq!(target.point, on_dlr.targets[j].point, "{finger}");
    }
    // Made a key contact, the little finger cannot be left out.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(recipe.path.clone()).unwrap().replace(
        "finger = \"little\"\nsegment = \"distal\"\n",
        "finger = \"little\"\nsegment = \"distal\"\nkey = true\n",
    );
    assert!(text.contains("key = true"), "the recipe's little contact moved");
    let keyed = write(dir.path(), "keyed.toml", &text);
    let keyed = load_recipe(&keyed).unwrap();
    match recipe_targets(&allegro, &mesh, &truth, &info, &keyed) {
        Err(Error::InvalidFile { detail, .. }) => {
            assert!(detail.contains("key contact") && detail.contains("\"little\""), "{detail}")
        }
        other => panic!("{:?}", other.map(|t| links(&t))),
    }
}

#[test]
fn a_palm_contact_targets_the_palm_point_of_each_hand_that_is_given_one() {
    // The DLR/HIT hand's power grasp of a spray bottle's body names the palm; the other hands
    // lack reference points on some of its links, so they are given the palm and a fingertip.
    let dir = tempfile::tempdir().unwrap();
    let two = write(
        dir.path(),
        "palm.toml",
        "[[contact]]\npalm = true\npart = \"body\"\nat = [-0.04, -0.02, 0.12]\n\n\
         [[contact]]\nfinger = \"index\"\nsegment = \"distal\"\npart = \"body\"\n\
         at = [0.04, -0.02, 0.11]\n",
    );
    let mesh_path = repo("datasets/default/spray_bottle_00.ply");
    let mesh = load_mesh(&mesh_path, &Default::default()).unwrap();
    let info = InstanceInfo::load(mesh_path.with_extension("json")).unwrap();
    let truth = GroundTruth::new(&mesh).unwrap();
    for (hand, recipe) in [
        ("dlr_hit2/dlr_hit2.toml", repo("datasets/recipes/dlr_hit2/spray_bottle_support.toml")),
        ("allegro/allegro_hand_right.toml", two.clone()),
        ("leap/leap_hand_right.toml", two.clone()),
    ] {
        let hand = load_hand_description(repo(&format!("datasets/hands/{hand}"))).unwrap();
        let recipe = load_recipe(&recipe).unwrap();
        let k = recipe.contacts.iter().position(|c| c.link == ContactLink::Palm).unwrap();
        let name = &hand.model.name;
        // The palm has no reference point of its own (eq. 7 has none there): refused, with how.
        match recipe_targets(&hand, &mesh, &truth, &info, &recipe) {
            Err(Error::InvalidFile { detail, .. }) => {
                assert!(detail.contains("with_palm_reference"), "{name}: {detail}")
            }
            other => panic!("{name}: {:?}", other.map(|t| t.targets.len())),
        }
        let with = hand.with_palm_reference();
        let mapped = recipe_targets(&with, &mesh, &truth, &info, &recipe).unwrap();
        assert!(mapped.dropped.is_empty(), "{name}");
        assert_eq!(with.reference_points[mapped.targets[k].reference_point], hand.palm_point);
        assert_eq!(mapped.reference[k].link, hand.model.links[hand.palm], "{name}");
        // On the body, where the recipe puts it: its canonical point within a few millimetres.
        assert_eq!(info.parts[mapped.reference[k].part], recipe.contacts[k].part);
        let off = (mapped.reference[k].canonical - recipe.contacts[k].at).norm();
        assert!(off < 0.005, "{name}: {off} m from the recipe's point");
        // The palm named twice, as the palm and by its link's name: refused.
        let palm_link = &hand.model.links[hand.palm];
        let twice = write(
            dir.path(),
            "twice.toml",
            &format!(
                "[[contact]]\npalm = true\npart = \"body\"\nat = [-0.04, -0.02, 0.12]\n\n\
                 [[contact]]\nlink = {palm_link:?}\npart = \"body\"\nat = [-0.04, -0.02, 0.1]\n"
            ),
        );
        match recipe_targets(&with, &mesh, &truth, &info, &load_recipe(&twice).unwrap()) {
            Err(Error::InvalidFile { detail, .. }) => {
                assert!(detail.contains("an earlier contact names too"), "{name}: {detail}")
            }
            other => panic!("{name}: {:?}", other.map(|t| t.targets.len())),
        }
    }
}

#[test]
fn a_hand_description_refuses_unknown_segments_and_links() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("datasets/hands/dlr_hit2/dlr_hit2.urdf");
    let original = std::fs::read_to_string(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let original = original
        .replace("urdf = \"dlr_hit2.urdf\"", &format!("urdf = {:?}", urdf.display().to_string()));
    for (segments, needle) in [
        ("segments = { tip = \"index_distal\" }", "unknown segment \"tip\""),
        ("segments = { distal = \"index_nail\" }", "no link \"index_nail\""),
    ] {
        let text = original.replacen(
            "closing = [0.0, 1.0, 1.0, 1.0]\n",
            &format!("closing = [0.0, 1.0, 1.0, 1.0]\n{segments}\n"),
            1,
        );
        let path = write(dir.path(), "hand.toml", &text);
        match load_hand_description(&path) {
            Err(Error::InvalidFile { path: p, detail, .. }) => {
                assert_eq!(p, path);
                assert!(detail.contains(needle) && detail.contains("segments"), "{detail}");
            }
            other => panic!("{segments}: {:?}", other.map(|h| h.fingers)),
        }
    }
}

#[test]
fn the_palm_point_is_the_middle_of_the_palm_face_that_looks_along_the_approach() {
    // The DLR/HIT palm is one box, 30 x 90 x 100 mm about (0, 0, 50 mm), and approaches along +x:
    // the middle of its +x face.
    let dlr = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let p = dlr.palm_point;
    assert_eq!(p.link, dlr.palm);
    assert!((p.point - Point3::new(0.015, 0.0, 0.05)).norm() < 1e-9, "{:?}", p.point);
    assert!((p.normal.into_inner() - Vector3::x()).norm() < 1e-12);
    // The Allegro palm (its URDF): three boxes whose +x faces lie at x = 11.7, 11.7 and 11.4 mm,
    // centred at (y, z) = (0, -23), (-25.3, -66.7) and (-5.57, -88.74) mm; their mean on the
    // farthest plane.
    let allegro =
        load_hand_description(repo("datasets/hands/allegro/allegro_hand_right.toml")).unwrap();
    let expected =
        Point3::new(0.0117, (0.0 - 0.0253 - 0.00557) / 3.0, (-0.023 - 0.0667 - 0.08874) / 3.0);
    let p = allegro.palm_point;
    assert!((p.point - expected).norm() < 1e-9, "{:?}", p.point);
    assert!((p.normal.into_inner() - Vector3::x()).norm() < 1e-12);
    // The LEAP palm, ten boxes in a frame turned from the hand's: within 0.5 mm of the plane of
    // the boxes' farthest corner along the approach (one box is turned by 45 degrees, so its
    // edge reaches 0.1 mm past the faces), within their extent across it.
    let leap = load_hand_description(repo("datasets/hands/leap/leap_hand_right.toml")).unwrap();
    let p = leap.palm_point;
    let mut kinematics = Kinematics::new(&leap.model);
    kinematics.update(&leap.model, &Isometry3::identity(), &leap.open);
    let palm = *kinematics.link_pose(leap.palm);
    let along = leap.approach.into_inner();
    assert!((palm.rotation * p.normal.into_inner() - along).norm() < 1e-12);
    let mut corners: Vec<Point3<f64>> = Vec::new();
    for shape in &leap.model.collisions[leap.palm] {
        let CollisionGeometry::Box { half_extents } = &shape.geometry else { continue };
        for k in 0..8 {
            let sign = |bit: usize| if k >> bit & 1 == 1 { 1.0 } else { -1.0 };
            let corner = Vector3::new(sign(0), sign(1), sign(2)).component_mul(half_extents);
            corners.push(palm * shape.origin * Point3::from(corner));
        }
    }
    assert_eq!(corners.len(), 80);
    let far = corners.iter().map(|c| c.coords.dot(&along)).fold(f64::MIN, f64::max);
    let point = palm * p.point;
    assert!((point.coords.dot(&along) - far).abs() < 5e-4, "{point:?}, farthest {far}");
    for axis in 0..3 {
        let (lo, hi) = corners
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), c| (lo.min(c[axis]), hi.max(c[axis])));
        assert!((lo..=hi).contains(&point[axis]), "axis {axis}: {point:?}");
    }
    // Not among the reference points (eq. 7 has none on the palm), but added on request, once.
    for hand in [&dlr, &allegro, &leap] {
        assert!(hand.reference_points.iter().all(|r| r.link != hand.palm));
        let with = hand.with_palm_reference();
        assert_eq!(with.reference_points.len(), hand.reference_points.len() + 1);
        assert_eq!(with.reference_points.last(), Some(&hand.palm_point));
        assert_eq!(with.with_palm_reference().reference_points.len(), with.reference_points.len());
    }
}
