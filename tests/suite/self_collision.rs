//! The hand against itself: closing and preshaping stop a link at another link of the hand as
//! at the object, a closed configuration with overlapping links is no valid grasp, and no `ok`
//! row of a database has the hand penetrating itself. Checked against geometry computed here,
//! apart from the library's queries: a capsule is its axis segment grown by its radius, a box
//! its signed distance, and the distance between a segment and a convex solid is the minimum of
//! a convex function along the segment, found by golden-section search.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use warpgrasp::geometry::{Mesh, primitives};
use warpgrasp::hand::*;
use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};
use warpgrasp::quality::WrenchFrame;
use warpgrasp::replan::{ReplanConfig, Scene, Status, replan_naive};

use crate::common::{dlr, repo, repo_str, write_hand};

/// A collision solid of a link, placed (object frame, m).
#[derive(Debug, Clone, Copy)]
enum Solid {
    /// A capsule: axis from `a` to `b`, radius `r` (a sphere when `a == b`).
    Capsule { a: Point3<f64>, b: Point3<f64>, r: f64 },
    /// A box: its frame (box frame to object frame) and half extents.
    Box { frame: Isometry3<f64>, half: Vector3<f64> },
}

/// The solids of `link` at the last `kinematics.update`, from the URDF's collision geometry;
/// `None` if the link has a shape other than capsules, spheres and boxes.
fn solids(hand: &Hand, kinematics: &Kinematics, link: usize) -> Option<Vec<Solid>> {
    hand.model.collisions[link]
        .iter()
        .map(|c| {
            let frame = kinematics.link_pose(link) * c.origin;
            match c.geometry {
                CollisionGeometry::Capsule { radius, half_length } => Some(Solid::Capsule {
                    a: frame * Point3::new(0.0, 0.0, -half_length),
                    b: frame * Point3::new(0.0, 0.0, half_length),
                    r: radius,
                }),
                CollisionGeometry::Sphere { radius } => {
                    let c = frame * Point3::origin();
                    Some(Solid::Capsule { a: c, b: c, r: radius })
                }
                CollisionGeometry::Box { half_extents } => {
                    Some(Solid::Box { frame, half: half_extents })
                }
                _ => None,
            }
        })
        .collect()
}

/// The minimum over [0, 1] of a convex function, by golden-section search.
fn convex_min(f: impl Fn(f64) -> f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let (x1, x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        if f(x1) <= f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
}

/// The distance from `p` to the segment `a b`.
fn point_segment(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let d = b - a;
    let t = if d.norm_squared() > 0.0 {
        ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}

/// The signed distance from `p` to a box (negative inside).
fn box_sdf(p: &Point3<f64>, frame: &Isometry3<f64>, half: &Vector3<f64>) -> f64 {
    let local = frame.inverse() * p;
    let q = local.coords.abs() - half;
    q.map(|v| v.max(0.0)).norm() + q.max().min(0.0)
}

/// The signed distance between two solids (negative by the depth of their overlap), or `None`
/// for two boxes.
fn gap(s: &Solid, t: &Solid) -> Option<f64> {
    let along = |a: &Point3<f64>, b: &Point3<f64>, u: f64| a + (b - a) * u;
    match (s, t) {
        (Solid::Capsule { a, b, r }, Solid::Capsule { a: c, b: d, r: q }) => {
            Some(convex_min(|u| point_segment(&along(a, b, u), c, d)) - r - q)
        }
        (Solid::Capsule { a, b, r }, Solid::Box { frame, half })
        | (Solid::Box { frame, half }, Solid::Capsule { a, b, r }) => {
            Some(convex_min(|u| box_sdf(&along(a, b, u), frame, half)) - r)
        }
        (Solid::Box { .. }, Solid::Box { .. }) => None,
    }
}

/// The signed distance between links `a` and `b` (the smallest over their solids).
fn link_gap(hand: &Hand, kinematics: &Kinematics, a: usize, b: usize) -> f64 {
    let (sa, sb) = (solids(hand, kinematics, a).unwrap(), solids(hand, kinematics, b).unwrap());
    let mut best = f64::INFINITY;
    for s in &sa {
        for t in &sb {
            best = best.min(gap(s, t).expect("no box against a box in these hands"));
        }
    }
    best
}

/// The deepest overlap (m, 0 for none) over the pairs that self-collision checks, with the pair.
fn deepest_overlap(
    hand: &Hand,
    shapes: &HandShapes,
    kinematics: &Kinematics,
) -> (f64, (usize, usize)) {
    let mut deepest = (0.0, (0, 0));
    for &(a, b) in &shapes.self_pairs {
        let depth = -link_gap(hand, kinematics, a, b);
        if depth > deepest.0 {
            deepest = (depth, (a, b));
        }
    }
    deepest
}

/// A 2 cm cube 1 m from the hand: an object no finger can reach.
fn far_away() -> ObjectCollider {
    ObjectCollider::new(
        &primitives::cuboid([0.01; 3]).transformed(&Isometry3::translation(1.0, 0.0, 0.0)),
    )
    .unwrap()
}

/// Two fingers facing each other across a palm: capsules of radius 8 mm with 8 cm axes,
/// hinged about y at x = -3 cm ("left", closing towards +x) and x = +3 cm ("right", towards
/// -x), straight up along z when open; the palm a box below them.
fn two_fingers(dir: &Path) -> Hand {
    let urdf = r#"<robot name="two_fingers">
  <link name="palm"><collision><origin xyz="0 0 -0.011"/><geometry><box size="0.1 0.04 0.02"/></geometry></collision></link>
  <link name="left_finger"><collision><origin xyz="0 0 0.04"/><geometry><capsule radius="0.008" length="0.08"/></geometry></collision></link>
  <link name="right_finger"><collision><origin xyz="0 0 0.04"/><geometry><capsule radius="0.008" length="0.08"/></geometry></collision></link>
  <joint name="left" type="revolute"><parent link="palm"/><child link="left_finger"/><origin xyz="-0.03 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="right" type="revolute"><parent link="palm"/><child link="right_finger"/><origin xyz="0.03 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
</robot>"#;
    let description = r#"urdf = "two_fingers.urdf"
palm = "palm"
[[finger]]
name = "left"
joints = ["left"]
closing = [1.0]
[[finger]]
name = "right"
joints = ["right"]
closing = [1.0]
"#;
    write_hand(dir, "two_fingers", urdf, description)
}

/// A plate 2 mm thick, 4 cm wide and 5 cm tall stands between the two fingers' bases. The left
/// finger closes first and stops on the plate's top edge; the right one, closing over the
/// plate, meets the left fingertip first and must stop there, touching it, not pass into it
/// (the plate would stop it only about 0.2 rad later, inside the left finger).
#[test]
fn two_fingers_closed_onto_a_thin_plate_between_them_stop_at_each_other_not_inside() {
    let dir = tempfile::tempdir().unwrap();
    let hand = two_fingers(dir.path());
    let shapes = HandShapes::new(&hand).unwrap();
    assert_eq!(shapes.self_pairs.len(), 1, "the fingers are checked against each other only");
    let plate_box = primitives::cuboid([0.002, 0.04, 0.05]);
    let plate: Mesh = plate_box.transformed(&Isometry3::translation(0.0, 0.0, 0.025));
    let plate_solid = Solid::Box {
        frame: Isometry3::translation(0.0, 0.0, 0.025),
        half: Vector3::new(0.001, 0.02, 0.025),
    };
    let object = ObjectCollider::new(&plate).unwrap();
    let config = ClosingConfig::default();
    let mut kinematics = Kinematics::new(&hand.model);
    let closing = close_fingers(
        &hand,
        &shapes,
        &object,
        &Isometry3::identity(),
        &hand.open,
        &config,
        &mut kinematics,
    );
    kinematics.update(&hand.model, &Isometry3::identity(), &closing.q);
    let (left, right) =
        (hand.model.link("left_finger").unwrap(), hand.model.link("right_finger").unwrap());
    let to_plate = |link: usize| {
        let s = solids(&hand, &kinematics, link).unwrap();
        gap(&s[0], &plate_solid).unwrap()
    };
    let between = link_gap(&hand, &kinematics, left, right);
    eprintln!(
        "q {:?}; left to plate {:.3} mm, right to plate {:.3} mm, between {:.3} mm",
        closing.q,
        to_plate(left) * 1e3,
        to_plate(right) * 1e3,
        between * 1e3
    );
    // The left finger rests on the plate's edge (about 0.39 rad, where the axis passes 8 mm
    // from the edge).
    assert!((0.0..config.contact_distance).contains(&to_plate(left)), "{}", to_plate(left));
    assert!(closing.contacts.iter().any(|c| c.link == left));
    // The right finger stops at the left one: touching, not inside, clear of the plate.
    assert!(between >= 0.0, "the right finger is {:.3} mm inside the left", -between * 1e3);
    assert!(between < config.contact_distance, "the right finger stopped {between} m short");
    assert!(to_plate(right) > 5e-3, "the right finger reached the plate: {}", to_plate(right));
    assert!(closing.contacts.iter().all(|c| c.link != right));
    let (q_left, q_right) = (closing.q[0], closing.q[1]);
    assert!(q_left > 0.3 && q_left < 0.45, "left {q_left}");
    assert!(q_right > 0.1 && q_right < q_left, "right {q_right}");
    // Where the plate would have stopped it (its mirror image of the left finger's angle), the
    // right finger is deep in the left one: the hand's rule, not the plate, stopped it.
    let mut q = closing.q.clone();
    q[1] = q_left;
    kinematics.update(&hand.model, &Isometry3::identity(), &q);
    assert!(link_gap(&hand, &kinematics, left, right) < -0.005);
}

/// Every finger's closing joints at their closing limits.
fn curled(hand: &Hand) -> Vec<f64> {
    let mut q = hand.open.clone();
    for finger in &hand.fingers {
        for (&j, &c) in finger.joints.iter().zip(&finger.closing) {
            if let (Some(dof), true) = (hand.model.joints[j].dof, c != 0.0) {
                let (lo, hi) = hand.model.joints[j].limits;
                q[dof] = if c > 0.0 { hi } else { lo };
            }
        }
    }
    q
}

/// The smallest gap (m) between a link of `finger` and any link it is checked against.
fn finger_gap(hand: &Hand, shapes: &HandShapes, kinematics: &Kinematics, finger: usize) -> f64 {
    let links: Vec<usize> =
        hand.fingers[finger].joints.iter().map(|&j| hand.model.joints[j].child).collect();
    shapes
        .self_pairs
        .iter()
        .filter(|(a, b)| links.contains(a) || links.contains(b))
        .map(|&(a, b)| link_gap(hand, kinematics, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// A palm (a box whose top face is z = 0) and a thumb hinged above its edge: a sphere at the
/// hinge and, fixed to it, a capsule of radius 8 mm along a 6 cm axis, straight up when open,
/// turning about -y over the palm; only the capsule is checked against the palm (the sphere is
/// its neighbour).
fn thumb_over_a_palm(dir: &Path) -> Hand {
    let urdf = r#"<robot name="thumb_over_a_palm">
  <link name="palm"><collision><origin xyz="0 0 -0.01"/><geometry><box size="0.1 0.06 0.02"/></geometry></collision></link>
  <link name="thumb_base"><collision><geometry><sphere radius="0.005"/></geometry></collision></link>
  <link name="thumb"><collision><origin xyz="0 0 0.03"/><geometry><capsule radius="0.008" length="0.06"/></geometry></collision></link>
  <joint name="thumb_joint" type="revolute"><parent link="palm"/><child link="thumb_base"/><origin xyz="0.05 0 0.02"/><axis xyz="0 -1 0"/><limit lower="0" upper="2.5" effort="1" velocity="1"/></joint>
  <joint name="thumb_fixed" type="fixed"><parent link="thumb_base"/><child link="thumb"/></joint>
</robot>"#;
    let description = "urdf = \"thumb.urdf\"\npalm = \"palm\"\n[[finger]]\nname = \"thumb\"\n\
                       joints = [\"thumb_joint\"]\nclosing = [1.0]\n";
    write_hand(dir, "thumb", urdf, description)
}

/// With no object in reach a thumb curling over the palm stops at the palm: the axis's tip,
/// at height 0.02 + 0.06 cos(angle), comes down to the capsule's radius above the face, at an
/// angle just under acos(-0.2) = 1.772 rad, instead of turning on to its limit (2.5 rad, 2 cm
/// into the palm).
#[test]
fn a_thumb_closed_towards_the_palm_with_no_object_stops_at_the_palm() {
    let dir = tempfile::tempdir().unwrap();
    let hand = thumb_over_a_palm(dir.path());
    let shapes = HandShapes::new(&hand).unwrap();
    let (palm, thumb) = (hand.model.link("palm").unwrap(), hand.model.link("thumb").unwrap());
    assert_eq!(shapes.self_pairs, [(palm.min(thumb), palm.max(thumb))]);
    let config = ClosingConfig::default();
    let mut kinematics = Kinematics::new(&hand.model);
    let closing = close_fingers(
        &hand,
        &shapes,
        &far_away(),
        &Isometry3::identity(),
        &hand.open,
        &config,
        &mut kinematics,
    );
    assert!(closing.contacts.is_empty());
    let angle = closing.q[0];
    // The gap by the analytic formula (the tip is the lowest point of the axis past 90 deg).
    let analytic = 0.02 + 0.06 * angle.cos() - 0.008;
    kinematics.update(&hand.model, &Isometry3::identity(), &closing.q);
    let measured = link_gap(&hand, &kinematics, palm, thumb);
    eprintln!(
        "stopped at {angle} rad: {:.4} mm above the palm ({:.4} mm analytic)",
        measured * 1e3,
        analytic * 1e3
    );
    assert!((measured - analytic).abs() < 1e-9, "{measured} against {analytic}");
    assert!((0.0..config.contact_distance).contains(&analytic), "{analytic} m above the palm");
    assert!(angle < (-0.2f64).acos() && angle > 1.76, "{angle}");
}

/// With no object in reach every DLR/HIT finger closes to its limits or stops at another link
/// of the hand (the thumb, fully curled more than 5 mm inside the palm, stops first at the
/// straight index finger in its way); nothing overlaps.
#[test]
fn without_an_object_every_dlr_finger_closes_to_its_limits_or_stops_at_the_hand() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let config = ClosingConfig::default();
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &curled(&hand));
    let (curled_depth, _) = deepest_overlap(&hand, &shapes, &kinematics);
    assert!(curled_depth > 0.005, "curled: {curled_depth}");
    let closing = close_fingers(
        &hand,
        &shapes,
        &far_away(),
        &Isometry3::identity(),
        &hand.open,
        &config,
        &mut kinematics,
    );
    assert!(closing.contacts.is_empty());
    kinematics.update(&hand.model, &Isometry3::identity(), &closing.q);
    let (depth, pair) = deepest_overlap(&hand, &shapes, &kinematics);
    assert!(depth <= 0.0, "{depth} m between {pair:?}");
    let limits = curled(&hand);
    for (f, finger) in hand.fingers.iter().enumerate() {
        let at_limits = finger.joints.iter().zip(&finger.closing).all(|(&j, &c)| {
            hand.model.joints[j].dof.is_none_or(|dof| c == 0.0 || closing.q[dof] == limits[dof])
        });
        let touching = finger_gap(&hand, &shapes, &kinematics, f) < config.contact_distance;
        assert!(at_limits || touching, "{} stopped short, touching nothing", finger.name);
        if f == 0 {
            assert!(!at_limits && touching, "the thumb curled to its limits");
        }
    }
}

/// Preshaping the DLR/HIT hand towards the curled hand stops each finger where a link touches
/// another (the thumb, whose target is inside the palm, short of it), or at the target;
/// nothing overlaps.
#[test]
fn preshaping_towards_the_curled_hand_stops_each_finger_at_the_hand_or_its_target() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let config = ClosingConfig::default();
    let to = curled(&hand);
    let mut kinematics = Kinematics::new(&hand.model);
    let q = preshape_fingers(
        &hand,
        &shapes,
        &far_away(),
        &Isometry3::identity(),
        &hand.open,
        &to,
        &config,
        &mut kinematics,
    );
    kinematics.update(&hand.model, &Isometry3::identity(), &q);
    let (depth, pair) = deepest_overlap(&hand, &shapes, &kinematics);
    assert!(depth <= 0.0, "{depth} m between {pair:?}");
    for (f, finger) in hand.fingers.iter().enumerate() {
        let dofs: Vec<usize> =
            finger.joints.iter().filter_map(|&j| hand.model.joints[j].dof).collect();
        let arrived = dofs.iter().all(|&d| (q[d] - to[d]).abs() < 1e-12);
        let touching = finger_gap(&hand, &shapes, &kinematics, f) < config.contact_distance;
        assert!(arrived || touching, "{} stopped short, touching nothing", finger.name);
        if f == 0 {
            assert!(!arrived && touching, "the thumb arrived inside the palm");
        }
    }
}

/// A cylinder of radius 3 cm along y through (x, 0, z), 25 cm long.
fn cylinder(x: f64, z: f64) -> Mesh {
    let along_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    primitives::cylinder(0.03, 0.25, 64)
        .transformed(&Isometry3::from_parts(Translation3::new(x, 0.0, z), along_y))
}

/// Must fail: the DLR/HIT hand's thumb curled to its limits into the palm in the pre-grasp,
/// with collision removal told not to look at self-collision, so every candidate closes with
/// the thumb inside the palm. None may be `ok`: each closed one is `self_collision` with the
/// overlap measured here as its `self_penetration`. With removal checking self-collision (the
/// default) none is.
#[test]
fn a_configuration_given_with_overlapping_fingers_is_not_ok() {
    let mut hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    let mut q = hand.open.clone();
    for &j in &hand.fingers[0].joints {
        if let Some(dof) = hand.model.joints[j].dof {
            q[dof] = hand.model.joints[j].limits.1;
        }
    }
    kinematics.update(&hand.model, &Isometry3::identity(), &q);
    let (depth, pair) = deepest_overlap(&hand, &shapes, &kinematics);
    assert!(depth > 0.005, "the curled thumb overlaps by only {depth} m at {pair:?}");
    hand.open = q;
    let mesh = cylinder(0.06, 0.12);
    let object = ObjectCollider::new(&mesh).unwrap();
    let scene = Scene {
        hand: &hand,
        shapes: &shapes,
        object: &object,
        frame: WrenchFrame::of(&mesh.mass_properties()),
    };
    let mut config = ReplanConfig { pose_samples: 4, realignments: 2, ..ReplanConfig::default() };
    config.removal.self_collision = false;
    let result = replan_naive(&scene, &Isometry3::identity(), &hand.open, &config);
    let mut closed = 0;
    for c in &result.candidates {
        let Some(stored) = c.self_penetration else { continue };
        closed += 1;
        kinematics.update(&hand.model, &c.pose, &c.q);
        let (depth, pair) = deepest_overlap(&hand, &shapes, &kinematics);
        assert_eq!(
            c.status,
            Status::SelfCollision,
            "{:?} {} overlaps {depth} m",
            c.stage,
            c.sample
        );
        assert!(depth > 0.003, "{depth} m at {pair:?}");
        assert!((stored - depth).abs() < 1e-6, "stored {stored} m, measured {depth} m at {pair:?}");
    }
    assert!(closed >= 3, "only {closed} candidates closed");
    assert!(result.best.is_none());
    // The same with removal checking self-collision: nothing closes overlapping.
    config.removal.self_collision = true;
    let result = replan_naive(&scene, &Isometry3::identity(), &hand.open, &config);
    let closed: Vec<_> =
        result.candidates.iter().filter(|c| c.self_penetration.is_some()).collect();
    assert!(!closed.is_empty());
    for c in closed {
        assert_ne!(c.status, Status::SelfCollision);
        kinematics.update(&hand.model, &c.pose, &c.q);
        let (depth, pair) = deepest_overlap(&hand, &shapes, &kinematics);
        assert!(depth <= config.removal.tolerance, "{depth} m at {pair:?}");
    }
}

/// The hand description of `name` (`dlr_hit2`, `allegro`, `leap`), or `None` where its URDF
/// in ../shared/ is absent.
fn hand_path(name: &str) -> Option<PathBuf> {
    let (path, urdf) = match name {
        "dlr_hit2" => ("datasets/hands/dlr_hit2/dlr_hit2.toml", None),
        "allegro" => (
            "datasets/hands/allegro/allegro_hand_right.toml",
            Some("../shared/hands/allegro_hand/allegro_hand_right.urdf"),
        ),
        _ => ("datasets/hands/leap/leap_hand_right.toml", Some("../shared/hands/leap_hand")),
    };
    if let Some(urdf) = urdf
        && !repo(urdf).exists()
    {
        eprintln!("skipped: {urdf} not found");
        return None;
    }
    Some(repo(path))
}

/// Generates a small database with `hand`: the demo bottle's grasp for that hand onto one
/// default bottle (as `datasets/generate.toml` does) and the spray bottle's authored trigger
/// grasp onto one target (as the evaluation does), warped and naive, validation off.
fn small_database(dir: &Path, hand: &Path, name: &str) -> PathBuf {
    let (demo, grasps) = match name {
        "dlr_hit2" => ("datasets/demo/bottle_grasp.toml", "datasets/grasps".to_string()),
        "leap" => ("datasets/demo/bottle_grasp_leap.toml", format!("datasets/grasps/{name}")),
        _ => ("", format!("datasets/grasps/{name}")),
    };
    let mut text = format!(
        "hand = {hand:?}\nseed = 0\n[parameters]\nvariants = 2\npose_samples = 8\nrealignments = 3\n\
         validate = \"none\"\n[[source]]\nname = \"spray_bottle_00\"\ncategory = \"spray_bottle\"\n\
         mesh = {spray:?}\ngrasps = [{{ name = \"trigger\", file = {trigger:?} }}]\n[[target]]\n\
         category = \"spray_bottle\"\nmeshes = [{target:?}]\n",
        spray = repo_str("datasets/default/spray_bottle_00.ply"),
        trigger = repo_str(&format!("{grasps}/spray_bottle_00_trigger.toml")),
        target = repo_str("datasets/default/spray_bottle_01.ply"),
    );
    if !demo.is_empty() {
        text += &format!(
            "[[source]]\nname = \"demo_bottle\"\ncategory = \"bottle\"\nmesh = {mesh:?}\n\
             grasps = [{{ name = \"wrap\", file = {grasp:?} }}]\n[[target]]\ncategory = \"bottle\"\n\
             meshes = [{target:?}]\n",
            mesh = repo_str("datasets/demo/bottle.obj"),
            grasp = repo_str(demo),
            target = repo_str("datasets/default/bottle_00.ply"),
        );
    }
    let manifest = dir.join("manifest.toml");
    std::fs::write(&manifest, text).unwrap();
    let out = dir.join("db");
    let options =
        GenerateOptions { out: out.clone(), shard: Shard::ALL, resume: false, threads: Some(2) };
    generate(&load_manifest(&manifest).unwrap(), &options, &|_| {}).unwrap();
    out
}

/// Every `ok` row of a small generation and evaluation database, for each of the three hands:
/// the hand at the row's pose and joints penetrates itself by at most the 0.5 mm tolerance,
/// by the library's exact pair queries (and, for the DLR/HIT hand's capsules and box, by the
/// geometry here).
#[test]
fn no_ok_row_of_a_database_has_the_hand_inside_itself() {
    for name in ["dlr_hit2", "allegro", "leap"] {
        let Some(path) = hand_path(name) else { continue };
        let hand = load_hand_description(&path).unwrap();
        let shapes = HandShapes::new(&hand).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let db = small_database(dir.path(), &path, name);
        let rows = warpgrasp::output::read_rows(&db).unwrap();
        let mut kinematics = Kinematics::new(&hand.model);
        let (mut ok, mut deepest) = (0, 0.0f64);
        for row in rows.iter().filter(|r| r.status == Status::Ok) {
            ok += 1;
            let [x, y, z, w, i, j, k] = row.hand_pose;
            let pose = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
            );
            kinematics.update(&hand.model, &pose, &row.joints);
            let depth = deepest_self_penetration(&shapes, &kinematics).map_or(0.0, |p| p.depth);
            deepest = deepest.max(depth);
            if name == "dlr_hit2" {
                let (own, pair) = deepest_overlap(&hand, &shapes, &kinematics);
                assert!(own <= 5e-4, "{name}: an ok row {own} m inside itself at {pair:?}");
            }
        }
        eprintln!(
            "{name}: {ok} ok rows of {}, deepest self-penetration {:.3} mm",
            rows.len(),
            deepest * 1e3
        );
        assert!(ok > 0, "{name}: no ok row to check");
        assert!(deepest <= 5e-4, "{name}: an ok row is {deepest} m inside itself");
    }
}
