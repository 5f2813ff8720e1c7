//! The approach to contact and how a coupled finger closes, against analytic geometry: a wall
//! in front of the palm, whose first touch along the approach is where the hand's foremost
//! surface point meets the wall's plane; thin rods placed on one phalanx, whose touch stops
//! exactly the joints that move that phalanx (GraspIt!'s rigid coupling: the DLR/HIT hand's
//! distal joint is coupled to its medial one).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::geometry::{Mesh, primitives};
use warpgrasp::hand::*;

use crate::common::dlr;

/// The farthest any point of the hand's collision shapes reaches along `direction` (object
/// frame), from the shapes' own geometry: a capsule's segment end plus its radius, a box's
/// farthest vertex, a sphere's centre plus its radius.
fn reach_along(hand: &Hand, kinematics: &Kinematics, direction: &Vector3<f64>) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for (link, shapes) in hand.model.collisions.iter().enumerate() {
        for shape in shapes {
            let frame = kinematics.link_pose(link) * shape.origin;
            let along = |p: Point3<f64>| (frame * p).coords.dot(direction);
            let reach = match &shape.geometry {
                CollisionGeometry::Capsule { radius, half_length } => {
                    along(Point3::new(0.0, 0.0, *half_length)).max(along(Point3::new(
                        0.0,
                        0.0,
                        -half_length,
                    ))) + radius
                }
                CollisionGeometry::Box { half_extents: h } => (0..8)
                    .map(|i| {
                        let s = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
                        along(Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z))
                    })
                    .fold(f64::NEG_INFINITY, f64::max),
                CollisionGeometry::Sphere { radius } => along(Point3::origin()) + radius,
                other => panic!("the DLR/HIT hand has no {other:?}"),
            };
            best = best.max(reach);
        }
    }
    best
}

/// A wall 40 x 40 cm, 5 cm thick, whose near face is the plane x = `x`, centred on the hand.
fn wall(x: f64) -> ObjectCollider {
    let slab = primitives::cuboid([0.05, 0.4, 0.4]).transformed(&Isometry3::translation(
        x + 0.025,
        0.0,
        0.1,
    ));
    ObjectCollider::new(&slab).unwrap()
}

/// The open DLR/HIT hand at the origin: hand, shapes, its kinematics there, the pose, and how
/// far its shapes reach along +x (its approach direction).
fn open_at_origin() -> (Hand, HandShapes, Kinematics, Isometry3<f64>, f64) {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    let pose = Isometry3::identity();
    kinematics.update(&hand.model, &pose, &hand.open);
    let front = reach_along(&hand, &kinematics, &Vector3::x());
    (hand, shapes, kinematics, pose, front)
}

#[test]
fn the_dlr_hand_approaches_along_its_palm_normal() {
    let hand = dlr();
    // The fingers of the open hand extend along +z and curl towards +x (the palm's front).
    assert!((hand.approach.into_inner() - Vector3::x()).norm() < 1e-12, "{:?}", hand.approach);
}

#[test]
fn the_approach_stops_where_the_foremost_point_of_the_hand_meets_a_wall() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    // A turned hand: its approach direction is the pose's rotation of +x.
    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
    let pose = Isometry3::from_parts(Translation3::identity(), turn);
    let direction = turn * Vector3::x();
    kinematics.update(&hand.model, &pose, &hand.open);
    // The wall's plane is perpendicular to the object frame's x; the hand moves along
    // `direction`, so a point at x reaches the plane after (plane - x) / cos(0.3).
    let front = reach_along(&hand, &kinematics, &Vector3::x());
    let config = ApproachConfig::default();
    for gap in [0.004, 0.012, 0.025] {
        let object = wall(front + gap);
        let approach = approach_to_contact(
            &hand,
            &shapes,
            &object,
            &pose,
            &hand.open,
            &config,
            &mut kinematics,
        );
        let expected = gap / direction.x;
        assert!(approach.touched.is_some(), "gap {gap}: nothing touched");
        // It stops between a quarter of the contact distance and the contact distance short,
        // the latter widened by how far the probes of a capsule (the largest of radius 9 mm)
        // may underestimate its distance.
        let short = expected - approach.distance;
        let (near, far) = (
            0.25 * config.contact_distance * 0.99,
            config.contact_distance + PROBE_ACCURACY * 0.009,
        );
        assert!(
            (near / direction.x..=far / direction.x).contains(&short),
            "gap {gap}: moved {:.5} m, the wall is {expected:.5} m away",
            approach.distance
        );
        let moved = approach.pose.translation.vector - pose.translation.vector;
        assert!((moved - direction * approach.distance).norm() < 1e-12, "not along the normal");
        assert_eq!(approach.pose.rotation, pose.rotation);
        kinematics.update(&hand.model, &approach.pose, &hand.open);
        assert!(reach_along(&hand, &kinematics, &Vector3::x()) < front + gap, "it passed the wall");
    }
}

#[test]
fn a_hand_that_reaches_nothing_within_the_distance_backs_off() {
    let (hand, shapes, mut kinematics, pose, front) = open_at_origin();
    let config = ApproachConfig::default();
    let object = wall(front + config.max_distance + 0.005);
    let approach =
        approach_to_contact(&hand, &shapes, &object, &pose, &hand.open, &config, &mut kinematics);
    assert_eq!(approach.touched, None);
    assert_eq!(approach.distance, 0.0);
    assert_eq!(approach.pose, pose);
    // Within a longer distance it reaches the wall.
    let longer = ApproachConfig { max_distance: 0.05, ..config };
    let approach =
        approach_to_contact(&hand, &shapes, &object, &pose, &hand.open, &longer, &mut kinematics);
    assert!(approach.touched.is_some());
    assert!(approach.distance > config.max_distance);
}

#[test]
fn a_hand_already_touching_does_not_move() {
    let (hand, shapes, mut kinematics, pose, front) = open_at_origin();
    let object = wall(front + 0.0002);
    let config = ApproachConfig::default();
    let approach =
        approach_to_contact(&hand, &shapes, &object, &pose, &hand.open, &config, &mut kinematics);
    assert!(approach.touched.is_some());
    assert_eq!(approach.distance, 0.0);
}

/// A rod of radius 4 mm and length 12 mm lying across `link` of the open hand at its
/// reference point, 0.2 mm off the link's palmar surface (within the contact distance).
fn rod_on(hand: &Hand, link: &str) -> ObjectCollider {
    let link = hand.model.link(link).unwrap();
    let r = hand.reference_points.iter().find(|r| r.link == link).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
    let frame = kinematics.link_pose(link);
    let normal = frame.rotation * r.normal.into_inner();
    let centre = frame * r.point + normal * (0.004 + 0.0002);
    // Across the phalanx: along its joint axis, the link's z.
    let axis = frame.rotation * Vector3::z();
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &axis).unwrap();
    let rod: Mesh = primitives::cylinder(0.004, 0.012, 32)
        .transformed(&Isometry3::from_parts(Translation3::from(centre.coords), rotation));
    ObjectCollider::new(&rod).unwrap()
}

fn joint_value(hand: &Hand, q: &[f64], name: &str) -> f64 {
    let joint = hand.model.joints.iter().find(|j| j.name == name).unwrap();
    joint.value(q)
}

fn close_on(hand: &Hand, object: &ObjectCollider) -> Closing {
    let shapes = HandShapes::new(hand).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    close_fingers(
        hand,
        &shapes,
        object,
        &Isometry3::identity(),
        &hand.open,
        &ClosingConfig::default(),
        &mut kinematics,
    )
}

#[test]
fn a_finger_whose_proximal_link_touches_first_keeps_curling_its_medial_and_distal_links() {
    let hand = dlr();
    let object = rod_on(&hand, "index_proximal");
    let closing = close_on(&hand, &object);
    let proximal = hand.model.link("index_proximal").unwrap();
    assert!(closing.contacts.iter().any(|c| c.link == proximal), "{:?}", closing.contacts);
    // The touch stops J1, the one joint that moves the proximal link; J2 and the distal J3
    // coupled to it curl on (to their limit, 1.134 rad, or to a touch).
    let j1 = joint_value(&hand, &closing.q, "index_j1");
    let j2 = joint_value(&hand, &closing.q, "index_j2");
    let j3 = joint_value(&hand, &closing.q, "index_j3");
    assert_eq!(j1, 0.0, "J1 moved although its link touched at the start");
    assert!(j2 > 0.5, "the medial link stopped with the proximal one: J2 = {j2}");
    assert!((j3 - j2).abs() < 1e-12, "the distal joint is coupled to J2: {j3} vs {j2}");
    // An untouched finger closes its proximal joint.
    assert!(joint_value(&hand, &closing.q, "ring_j1") > 0.5);
}

#[test]
fn a_touch_on_the_medial_link_stops_the_whole_coupled_finger() {
    let hand = dlr();
    let object = rod_on(&hand, "index_medial");
    let closing = close_on(&hand, &object);
    // J1 and J2 both move the medial link; J3 is coupled to J2: nothing of the finger moves.
    for joint in ["index_j1", "index_j2", "index_j3"] {
        assert_eq!(joint_value(&hand, &closing.q, joint), 0.0, "{joint} moved");
    }
}
