//! Physics validation with rapier: a cube squeezed between two flat pads stays with friction
//! and slips out without; an open hand holds nothing; an authored power grasp from the default
//! set holds in all six directions, and the open hand at its pose does not.

use std::path::Path;

use nalgebra::Isometry3;
use warpgrasp::geometry::primitives::cuboid;
use warpgrasp::hand::{ClosingConfig, Hand, HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::load_mesh;
use warpgrasp::replan::load_source_grasp;
use warpgrasp::validate::{SimObject, ValidateConfig, validate_grasp};

use crate::common::repo;

/// A parallel gripper: a palm box and two flat pads (1 x 2 x 2 cm) on prismatic joints that
/// close along x towards the palm's axis, their inner faces 6 cm from it when open.
fn gripper(dir: &Path) -> Hand {
    let urdf = r#"<robot name="gripper">
  <link name="palm"><collision><origin xyz="0 0 -0.06"/><geometry><box size="0.14 0.04 0.02"/></geometry></collision></link>
  <link name="left_pad"><collision><geometry><box size="0.01 0.02 0.02"/></geometry></collision></link>
  <link name="right_pad"><collision><geometry><box size="0.01 0.02 0.02"/></geometry></collision></link>
  <joint name="left" type="prismatic"><parent link="palm"/><child link="left_pad"/><origin xyz="-0.065 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.06" effort="1" velocity="1"/></joint>
  <joint name="right" type="prismatic"><parent link="palm"/><child link="right_pad"/><origin xyz="0.065 0 0"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.06" effort="1" velocity="1"/></joint>
</robot>"#;
    std::fs::write(dir.join("gripper.urdf"), urdf).unwrap();
    let description = r#"urdf = "gripper.urdf"
palm = "palm"
[[finger]]
name = "left"
joints = ["left"]
closing = [1.0]
[[finger]]
name = "right"
joints = ["right"]
closing = [1.0]
[[reference_point]]
link = "left_pad"
point = [0.005, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
[[reference_point]]
link = "right_pad"
point = [-0.005, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
"#;
    std::fs::write(dir.join("gripper.toml"), description).unwrap();
    load_hand_description(dir.join("gripper.toml")).unwrap()
}

#[test]
fn a_cube_between_two_pads_stays_with_friction_and_slips_without() {
    let dir = tempfile::tempdir().unwrap();
    let hand = gripper(dir.path());
    let shapes = HandShapes::new(&hand).unwrap();
    let cube = cuboid([0.04, 0.04, 0.04]); // 4 cm, centred at the origin: 32 g at 500 kg/m^3
    let collider = ObjectCollider::new(&cube).unwrap();
    // Pads touching the cube's faces: the inner face at 0.065 - 0.005 - q = 0.02.
    let q = [0.04, 0.04];
    let pose = Isometry3::identity();
    // Prismatic joints: squeeze 0.3 mm past the faces on each side.
    let config = ValidateConfig { squeeze: 0.0003, ..ValidateConfig::default() };
    let object = SimObject::new(&cube, &config).unwrap();
    let held = validate_grasp(&hand, &shapes, &object, &collider, &pose, &q, &config);
    assert!(held.pass, "{held:?}");
    assert!(held.max_displacement < 0.005, "{held:?}");

    let slippery = ValidateConfig { friction: 0.0, ..config };
    let slipped = validate_grasp(&hand, &shapes, &object, &collider, &pose, &q, &slippery);
    assert!(!slipped.pass, "{slipped:?}");
    // Pulled along the pads' faces (y and z) it slides out.
    assert!(slipped.directions[2..].iter().all(|d| !d.0), "{slipped:?}");

    let open = validate_grasp(&hand, &shapes, &object, &collider, &pose, &[0.0, 0.0], &config);
    assert!(!open.pass && open.max_displacement > 0.02, "{open:?}");
}

#[test]
fn an_authored_power_grasp_holds_and_the_open_hand_at_its_pose_does_not() {
    let hand = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let mesh = load_mesh(repo("datasets/default/bottle_00.ply"), &Default::default()).unwrap();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let grasp = load_source_grasp(repo("datasets/grasps/bottle_00_body.toml")).unwrap();
    let q = grasp.joint_vector(&hand).unwrap();
    let closed = warpgrasp::hand::close_fingers(
        &hand,
        &shapes,
        &collider,
        &grasp.pose,
        &q,
        &ClosingConfig::default(),
        &mut warpgrasp::hand::Kinematics::new(&hand.model),
    );
    let config = ValidateConfig::default();
    let clock = std::time::Instant::now();
    let object = SimObject::new(&mesh, &config).unwrap();
    eprintln!("decomposition {:?}", clock.elapsed());
    let clock = std::time::Instant::now();
    let held = validate_grasp(&hand, &shapes, &object, &collider, &grasp.pose, &closed.q, &config);
    eprintln!("bottle body grasp: {held:?} in {:?}", clock.elapsed());
    assert!(held.pass, "{held:?}");

    // The hand open at the same pose: what touches is on one side of the bottle only.
    let open = validate_grasp(&hand, &shapes, &object, &collider, &grasp.pose, &hand.open, &config);
    eprintln!("open hand: {open:?}");
    assert!(!open.pass, "{open:?}");
}
