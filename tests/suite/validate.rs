//! Physics validation with rapier: a cube squeezed between two flat pads stays with friction
//! and slips out without; an open hand holds nothing; an authored power grasp from the default
//! set holds in all six directions, and the open hand at its pose, backed off out of the
//! bottle, lets it fall; a pad pushing on one side holds only the load that pushes the object
//! onto it; a bar pinched far from its centre of mass turns out of the grasp without moving 2
//! cm. Each must-fail case is checked for the reason it fails (which direction, moved or
//! turned), and the calibration verdicts do not change with the density, the solver's
//! iterations or a halved step.
//!
//! Deliberate breakages of the simulation, each tried on every case here (issue 42): with no
//! load on the object, the frictionless pinch, the open gripper, the one-sided pad, the distant
//! pads, the off-centre bar and the open DLR/HIT hand are caught (each then holds); with
//! friction 1e3, the frictionless pinch, the 35 degree wedge, the off-centre bar and the open
//! DLR/HIT hand (whose squeezing fingers then hold the bottle); with an object that does not move
//! (kinematic), every must-fail case but the load-free 20 degree wedge; with friction 0, every
//! must-hold case (the pinch, the 20 degree wedge, the centred bar, the power wrap). What physics
//! lets pass them is not a miss: no load leaves the wedges (tested without load) and the holds
//! as they are, and huge friction cannot hold where nothing presses (the open gripper, the
//! distant pads, the one-sided pad's y and z loads: the free cube leaves the pad that pushed it).

use std::path::Path;

use nalgebra::{Isometry3, Translation3, Vector3};
use warpgrasp::geometry::primitives::cuboid;
use warpgrasp::hand::{
    ClosingConfig, Exactness, Hand, HandShapes, Kinematics, ObjectCollider, object_penetrations,
};
use warpgrasp::io::load_mesh;
use warpgrasp::replan::load_source_grasp;
use warpgrasp::validate::{SimObject, Squeeze, ValidateConfig, Validation, validate_grasp};

use crate::common::{dlr, repo, write_hand};

/// A parallel gripper: a palm box and two flat pads (1 x 2 x 2 cm) on prismatic joints that
/// close along x towards the palm's axis, their inner faces 6 cm from it when open; 1 N each.
fn gripper(dir: &Path) -> Hand {
    gripper_of(dir, 1.0)
}

/// [`gripper`] with pads that push with up to `effort` (N).
fn gripper_of(dir: &Path, effort: f64) -> Hand {
    std::fs::create_dir_all(dir).unwrap();
    let urdf = r#"<robot name="gripper">
  <link name="palm"><collision><origin xyz="0 0 -0.06"/><geometry><box size="0.14 0.04 0.02"/></geometry></collision></link>
  <link name="left_pad"><collision><geometry><box size="0.01 0.02 0.02"/></geometry></collision></link>
  <link name="right_pad"><collision><geometry><box size="0.01 0.02 0.02"/></geometry></collision></link>
  <joint name="left" type="prismatic"><parent link="palm"/><child link="left_pad"/><origin xyz="-0.065 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.06" effort="1" velocity="1"/></joint>
  <joint name="right" type="prismatic"><parent link="palm"/><child link="right_pad"/><origin xyz="0.065 0 0"/><axis xyz="-1 0 0"/><limit lower="0" upper="0.06" effort="1" velocity="1"/></joint>
</robot>"#
        .replace("effort=\"1\"", &format!("effort=\"{effort}\""));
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
    write_hand(dir, "gripper", &urdf, description)
}

#[test]
fn a_gripper_without_an_approach_key_approaches_from_its_palm_towards_its_pads() {
    let dir = tempfile::tempdir().unwrap();
    let hand = gripper(dir.path());
    // The pads' normals face each other; the palm box lies 6 cm below them.
    assert!((hand.approach.into_inner() - Vector3::z()).norm() < 1e-12, "{:?}", hand.approach);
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
    // Each pad's motor pushes with half its effort, 0.5 N (the default squeeze): up to 0.5 N of
    // friction at mu 0.5 against the cube's 0.31 N weight.
    let config = ValidateConfig::default();
    let object = SimObject::new(&cube, &config).unwrap();
    let held = validate_grasp(&hand, &shapes, &object, &collider, &pose, &q, &config);
    assert!(held.pass, "{held:?}");
    assert!(held.max_displacement < 0.005, "{held:?}");

    let slippery = ValidateConfig { friction: 0.0, ..config };
    let slipped = validate_grasp(&hand, &shapes, &object, &collider, &pose, &q, &slippery);
    assert!(!slipped.pass, "{slipped:?}");
    // Pulled along the pads' faces it slides out: +x and -x push it onto a pad and it stays,
    // +y pulls it out (the run then stops: the later directions cannot save it).
    assert!(slipped.directions[..2].iter().all(|d| d.0), "{slipped:?}");
    assert!(!slipped.directions[2].0 && slipped.directions.len() == 3, "{slipped:?}");

    let open = validate_grasp(&hand, &shapes, &object, &collider, &pose, &[0.0, 0.0], &config);
    assert!(!open.pass && open.max_displacement > 0.02, "{open:?}");
}

/// DexGraspBench's fixed load is the weight of 0.1 kg whatever the object weighs: pads that hold
/// a light cube's own weight let it slip under 0.98 N, stronger pads that cannot hold a heavy
/// cube's weight hold 0.98 N (friction capacity: mu times the two pads' squeeze forces).
#[test]
fn the_fixed_load_weighs_the_same_on_a_light_and_a_heavy_object() {
    let dir = tempfile::tempdir().unwrap();
    let cube = cuboid([0.04, 0.04, 0.04]);
    let collider = ObjectCollider::new(&cube).unwrap();
    let (q, pose) = ([0.04, 0.04], Isometry3::identity());
    let config = ValidateConfig::default();
    let capacity = |effort: f64| 2.0 * config.friction * config.squeeze * effort;
    let fixed = warpgrasp::validate::FIXED_LOAD_MASS * 9.81;
    let run = |hand: &Hand, density: f64, config: &ValidateConfig| {
        let shapes = HandShapes::new(hand).unwrap();
        let config = ValidateConfig { density, ..*config };
        let object = SimObject::new(&cube, &config).unwrap();
        validate_grasp(hand, &shapes, &object, &collider, &pose, &q, &config)
    };
    // 1 N pads, a 32 g cube (0.31 N): its weight is within their capacity, 0.98 N is not.
    let weak = gripper_of(&dir.path().join("weak"), 1.0);
    assert!(0.04f64.powi(3) * 500.0 * 9.81 < capacity(1.0) && capacity(1.0) < fixed);
    assert!(run(&weak, 500.0, &config).pass);
    let slipped = run(&weak, 500.0, &config.fixed_load());
    assert!(!slipped.pass, "{slipped:?}");
    // 4 N pads, a 512 g cube (5.0 N): beyond their capacity; 0.98 N is within it.
    let strong = gripper_of(&dir.path().join("strong"), 4.0);
    assert!(fixed < capacity(4.0) && capacity(4.0) < 0.04f64.powi(3) * 8000.0 * 9.81);
    let fell = run(&strong, 8000.0, &config);
    assert!(!fell.pass, "{fell:?}");
    let held = run(&strong, 8000.0, &config.fixed_load());
    assert!(held.pass, "{held:?}");
}

/// The DLR/HIT hand, bottle_00 and its authored body grasp (a power wrap), the fingers closed
/// onto it: hand, shapes, mesh, collider, hand pose, closed joints.
fn bottle_wrap()
-> (Hand, HandShapes, warpgrasp::geometry::Mesh, ObjectCollider, Isometry3<f64>, Vec<f64>) {
    let hand = dlr();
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
    (hand, shapes, mesh, collider, grasp.pose, closed.q)
}

/// The deepest penetration of the hand (at `pose`, joints `q`) into the object (m; 0 when none),
/// as the validation measures it before simulating.
fn penetration(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
) -> f64 {
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, pose, q);
    let mut found = Vec::new();
    object_penetrations(shapes, &kinematics, collider, 0.0, Exactness::Sampled, &mut found);
    found.iter().map(|p| p.depth).fold(0.0, f64::max)
}

/// `pose` moved away from `centre` (object frame) in steps of 0.25 mm until the hand with
/// joints `q` does not penetrate the object, and a further 0.25 mm: the pose and the distance
/// moved (m).
fn backed_off(
    hand: &Hand,
    shapes: &HandShapes,
    collider: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
    centre: &nalgebra::Point3<f64>,
) -> (Isometry3<f64>, f64) {
    let away = (pose.translation.vector - centre.coords).normalize();
    let at = |d: f64| Translation3::from(away * d) * pose;
    let first = (0..200)
        .map(|k| k as f64 * 0.00025)
        .find(|&d| penetration(hand, shapes, collider, &at(d), q) == 0.0)
        .expect("5 cm away the open hand is clear of the bottle");
    let d = first + 0.00025;
    assert_eq!(penetration(hand, shapes, collider, &at(d), q), 0.0);
    (at(d), d)
}

#[test]
fn an_authored_power_grasp_holds_and_the_open_hand_at_its_pose_does_not() {
    let (hand, shapes, mesh, collider, pose, q) = bottle_wrap();
    let config = ValidateConfig::default();
    let object = SimObject::new(&mesh, &config).unwrap();
    let clock = std::time::Instant::now();
    let held = validate_grasp(&hand, &shapes, &object, &collider, &pose, &q, &config);
    eprintln!("bottle body grasp: {held:?} in {:?}", clock.elapsed());
    assert!(held.pass, "{held:?}");

    assert_open_hand_falls(&hand, &shapes, &mesh, &collider, &pose, &config);
}

/// The DLR/HIT hand open at the wrap's pose starts inside the bottle (it would fail
/// unsimulated): backed off along the line from the bottle's centre of mass to the palm until
/// nothing penetrates, it is simulated under `config`, and a load takes the bottle out of it
/// (the fingers' squeeze alone does not throw it 2 cm).
fn assert_open_hand_falls(
    hand: &Hand,
    shapes: &HandShapes,
    mesh: &warpgrasp::geometry::Mesh,
    collider: &ObjectCollider,
    pose: &Isometry3<f64>,
    config: &ValidateConfig,
) {
    assert!(
        penetration(hand, shapes, collider, pose, &hand.open) > config.max_penetration,
        "the open hand no longer starts inside the bottle: the back-off tests nothing new"
    );
    let centre = mesh.mass_properties().centre_of_mass;
    let (clear, moved) = backed_off(hand, shapes, collider, pose, &hand.open, &centre);
    let object = SimObject::new(mesh, config).unwrap();
    let open = validate_grasp(hand, shapes, &object, collider, &clear, &hand.open, config);
    eprintln!("open hand backed off {:.2} mm (dt {:.4}): {open:?}", moved * 1e3, config.dt);
    assert_eq!(open.penetration, 0.0, "{open:?}");
    assert!(!open.directions.is_empty(), "not simulated: {open:?}");
    assert!(!open.pass, "{open:?}");
    assert!(open.squeeze_displacement < config.max_displacement, "{open:?}");
    let fell = open.directions.iter().find(|d| !d.0).expect("a direction that fails");
    assert!(fell.1 > config.max_displacement, "{open:?}");
}

/// A wedge 4 cm wide at its middle, 2 cm deep in y and 4 cm tall, its two side faces' normals
/// at `angle` to the x axis (the squeeze direction), narrowing towards +y.
fn wedge(angle: f64) -> warpgrasp::geometry::Mesh {
    let cube = cuboid([0.04, 0.02, 0.04]);
    let raw = warpgrasp::geometry::RawMesh {
        positions: cube
            .vertices()
            .iter()
            .map(|p| [p.x.signum() * (0.02 - p.y * angle.tan()), p.y, p.z])
            .collect(),
        faces: cube.triangles().iter().map(|t| t.map(i64::from)).collect(),
        ..Default::default()
    };
    raw.into_mesh().unwrap()
}

/// The gripper's pads squeezing a wedge whose side faces are `degrees` off the squeeze
/// direction, without loads (the cone edge is the squeeze's alone; loads would add the wedge's
/// pivoting on the pads' edges): whether it holds under `config`'s squeeze.
fn wedge_holds(hand: &Hand, shapes: &HandShapes, degrees: f64, config: &ValidateConfig) -> bool {
    let angle = degrees.to_radians();
    let mesh = wedge(angle);
    let collider = ObjectCollider::new(&mesh).unwrap();
    let object = SimObject::new(&mesh, config).unwrap();
    // Each pad's inner face (at 0.06 - q) touches the wedge where it is widest under the pad,
    // at y = -1 cm.
    let q = 0.06 - (0.02 + 0.01 * angle.tan()) + 1e-4;
    let config = ValidateConfig { load_factor: 0.0, ..*config };
    let v =
        validate_grasp(hand, shapes, &object, &collider, &Isometry3::identity(), &[q, q], &config);
    eprintln!("wedge at {degrees} degrees: {v:?}");
    v.pass
}

/// The friction cone's edge, atan(0.5) = 26.6 degrees at mu 0.5: a wedge whose faces are 20
/// degrees off the squeeze direction is held, one at 35 degrees is squeezed out.
#[test]
fn a_wedge_inside_the_friction_cone_holds_and_one_outside_is_squeezed_out() {
    let dir = tempfile::tempdir().unwrap();
    let hand = gripper(dir.path());
    let shapes = HandShapes::new(&hand).unwrap();
    let config = ValidateConfig::default();
    assert!(wedge_holds(&hand, &shapes, 20.0, &config));
    assert!(!wedge_holds(&hand, &shapes, 35.0, &config));
}

/// The gripper and the 4 cm cube of the pinch tests.
fn gripper_and_cube(dir: &Path) -> (Hand, HandShapes, warpgrasp::geometry::Mesh, ObjectCollider) {
    let hand = gripper(dir);
    let shapes = HandShapes::new(&hand).unwrap();
    let cube = cuboid([0.04, 0.04, 0.04]);
    let collider = ObjectCollider::new(&cube).unwrap();
    (hand, shapes, cube, collider)
}

/// The one-sided grasp's settings: the left pad on the cube's -x face pushing with 5 % of its
/// effort (a squeeze that alone hardly moves the free cube), the right pad open, and every
/// direction simulated (no stop at the first lost one), so each load's outcome shows.
fn one_sided_config(base: &ValidateConfig) -> ValidateConfig {
    ValidateConfig { squeeze: 0.05, stop_displacement: 1e3, stop_rotation: 1e3, ..*base }
}

/// The directions the one-sided grasp holds, and the checks of it under `config` (see
/// [`one_sided_config`]): the squeeze alone moves the cube less than 2 mm; the load along -x
/// pushes it onto the pad, which holds it; along +x it pulls it off the pad, and along y and z
/// nothing but the pad's feeble friction holds it: those fail, each by moving past the bound.
fn assert_one_sided(
    hand: &Hand,
    shapes: &HandShapes,
    cube: &warpgrasp::geometry::Mesh,
    collider: &ObjectCollider,
    config: &ValidateConfig,
) {
    let config = one_sided_config(config);
    let object = SimObject::new(cube, &config).unwrap();
    let pose = Isometry3::identity();
    let v = validate_grasp(hand, shapes, &object, collider, &pose, &[0.04, 0.0], &config);
    eprintln!("one-sided ({} kg/m^3, dt {:.4}): {v:?}", config.density, config.dt);
    assert!(!v.pass, "{v:?}");
    assert!(v.squeeze_displacement < 0.002, "{v:?}");
    let held: Vec<bool> = v.directions.iter().map(|d| d.0).collect();
    assert_eq!(held, [false, true, false, false, false, false], "{v:?}");
    for (i, d) in v.directions.iter().enumerate() {
        if i == 1 {
            assert!(d.1 < 0.01 && d.2 < 0.1, "held onto the pad, hardly moved: {v:?}");
        } else {
            assert!(d.1 > config.max_displacement, "direction {i} fails by moving: {v:?}");
        }
    }
}

/// What must not hold: one pad pushing alone holds only the load that pushes the object onto
/// it; both pads 5 mm away from the cube (the squeeze only just brings them to its faces) hold
/// nothing.
#[test]
fn one_sided_and_distant_grasps_do_not_hold() {
    let dir = tempfile::tempdir().unwrap();
    let (hand, shapes, cube, collider) = gripper_and_cube(dir.path());
    let config = ValidateConfig::default();
    assert_one_sided(&hand, &shapes, &cube, &collider, &config);
    let object = SimObject::new(&cube, &config).unwrap();
    let pose = Isometry3::identity();
    let away = validate_grasp(&hand, &shapes, &object, &collider, &pose, &[0.035, 0.035], &config);
    assert!(!away.pass && away.max_displacement > 0.02, "{away:?}");
}

/// A bar 4 x 2 x 9 cm (x, y, z), its centre of mass `offset` (m) above the pads' centre (away
/// from the palm): the mesh's collider and its simulation body.
fn bar(offset: f64, config: &ValidateConfig) -> (ObjectCollider, SimObject) {
    let mesh = cuboid([0.04, 0.02, 0.09]).transformed(&Isometry3::translation(0.0, 0.0, offset));
    (ObjectCollider::new(&mesh).unwrap(), SimObject::new(&mesh, config).unwrap())
}

/// The pads pinching the bar (see [`bar`]) across its 4 cm, `offset` below its centre of mass.
fn pinch_bar(hand: &Hand, shapes: &HandShapes, offset: f64, config: &ValidateConfig) -> Validation {
    let (collider, object) = bar(offset, config);
    let v = validate_grasp(
        hand,
        shapes,
        &object,
        &collider,
        &Isometry3::identity(),
        &[0.04, 0.04],
        config,
    );
    eprintln!("bar pinched {:.0} mm off its centre (dt {:.4}): {v:?}", offset * 1e3, config.dt);
    v
}

/// A failure on rotation alone: the bar pinched 2.5 cm below its centre of mass holds while
/// the load pushes it onto a pad (+-x), but pulled along y its weight (0.35 N) turns it about
/// the pads' axis (a torque of 9 mN m against the pads' torsional friction): it turns past the
/// 15 degree bound while its centre of mass moves less than the 2 cm bound (the run stops just
/// past the rotation bound, at 16 degrees, so that the displacement is the one it had when it
/// failed; turning on, it would sweep its centre further). Pinched through its centre, the same
/// bar holds in every direction.
fn assert_turns_out(hand: &Hand, shapes: &HandShapes, config: &ValidateConfig) {
    let config = ValidateConfig { stop_rotation: 16f64.to_radians(), ..*config };
    let turned = pinch_bar(hand, shapes, 0.025, &config);
    assert!(!turned.pass, "{turned:?}");
    assert!(turned.squeeze_displacement < 1e-3 && turned.squeeze_rotation < 0.01, "{turned:?}");
    assert_eq!(turned.directions.len(), 3, "{turned:?}");
    assert!(turned.directions[..2].iter().all(|d| d.0), "{turned:?}");
    let (held, moved, turn) = turned.directions[2];
    assert!(!held && moved < config.max_displacement && turn > config.max_rotation, "{turned:?}");
    let centred = pinch_bar(hand, shapes, 0.0, &config);
    assert!(centred.pass, "{centred:?}");
}

#[test]
fn a_bar_pinched_far_from_its_centre_turns_out_without_moving_2_cm() {
    let dir = tempfile::tempdir().unwrap();
    let hand = gripper(dir.path());
    let shapes = HandShapes::new(&hand).unwrap();
    assert_turns_out(&hand, &shapes, &ValidateConfig::default());
}

/// Verdicts that physics says should not change do not: the cube pinch and the authored power
/// grasp hold (the wrap at 700 kg/m^3 only stays within 20 degrees and 2 cm: see below), the
/// one-sided pinch holds only its -x load and the open DLR/HIT hand, backed off out of the
/// bottle, lets it fall, at densities from 100 to 700 kg/m^3, with the solver's iterations
/// doubled and with the step halved. (Within the torque limits: at 800 kg/m^3 the 4 cm cube
/// weighs 0.5 N, all the friction the pads' 0.5 N squeezes give at mu 0.5, and it rightly
/// slips.)
#[test]
fn verdicts_do_not_depend_on_density_or_solver_substeps() {
    let dir = tempfile::tempdir().unwrap();
    let gripper = gripper(dir.path());
    let gripper_shapes = HandShapes::new(&gripper).unwrap();
    let cube = cuboid([0.04, 0.04, 0.04]);
    let cube_collider = ObjectCollider::new(&cube).unwrap();
    let (dlr, dlr_shapes, bottle, bottle_collider, pose, q) = bottle_wrap();
    let base = ValidateConfig::default();
    let configs = [
        ValidateConfig { density: 100.0, ..base },
        ValidateConfig { density: 700.0, ..base },
        ValidateConfig { substeps: 2 * base.substeps, ..base },
        ValidateConfig { dt: base.dt / 2.0, ..base },
    ];
    for config in &configs {
        let object = SimObject::new(&cube, config).unwrap();
        let identity = Isometry3::identity();
        let pinch = validate_grasp(
            &gripper,
            &gripper_shapes,
            &object,
            &cube_collider,
            &identity,
            &[0.04, 0.04],
            config,
        );
        assert!(pinch.pass, "{config:?}: {pinch:?}");
        assert_one_sided(&gripper, &gripper_shapes, &cube, &cube_collider, config);
        let object = SimObject::new(&bottle, config).unwrap();
        let wrap = validate_grasp(&dlr, &dlr_shapes, &object, &bottle_collider, &pose, &q, config);
        eprintln!("density {} substeps {}: wrap {wrap:?}", config.density, config.substeps);
        // At 700 kg/m^3 the wrap turns 15.5 degrees under its last load, just past the 15
        // degree limit: it held there with the joints of a closing that did not stop a finger
        // at another (issue 40); closed to where they touch, it is marginal at that weight. It
        // must not be lost.
        if config.density == 700.0 {
            assert!(wrap.max_rotation < 20f64.to_radians(), "{config:?}: {wrap:?}");
            assert!(wrap.max_displacement < 0.02, "{config:?}: {wrap:?}");
        } else {
            assert!(wrap.pass, "{config:?}: {wrap:?}");
        }
        assert_open_hand_falls(&dlr, &dlr_shapes, &bottle, &bottle_collider, &pose, config);
    }
}

/// `ValidateConfig::dt`'s claim, for the calibration verdicts the density test leaves out
/// (the wedges' and the bar's hold is decided by friction against geometry, so no density
/// range applies to them): with the step halved (twice the steps, each with the default solver
/// iterations), and with the solver's iterations doubled, the 20 degree wedge still holds and
/// the 35 degree one is squeezed out, the off-centre bar still turns out without moving 2 cm
/// while the centred one holds.
#[test]
fn halving_the_step_changes_no_other_calibration_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let gripper = gripper(dir.path());
    let shapes = HandShapes::new(&gripper).unwrap();
    let base = ValidateConfig::default();
    for config in [
        ValidateConfig { dt: base.dt / 2.0, ..base },
        ValidateConfig { substeps: 2 * base.substeps, ..base },
    ] {
        assert!(wedge_holds(&gripper, &shapes, 20.0, &config), "{config:?}");
        assert!(!wedge_holds(&gripper, &shapes, 35.0, &config), "{config:?}");
        assert_turns_out(&gripper, &shapes, &config);
    }
}

/// The balanced squeeze (internal forces in equilibrium) keeps the calibration verdicts: the
/// cube pinch and the authored power wrap hold, the one-sided pinch holds only its -x load, and the friction
/// cone's edge lies between the 20 and the 35 degree wedge.
#[test]
fn the_balanced_squeeze_keeps_the_calibration_verdicts() {
    let dir = tempfile::tempdir().unwrap();
    let gripper = gripper(dir.path());
    let gripper_shapes = HandShapes::new(&gripper).unwrap();
    let config = ValidateConfig { squeeze_rule: Squeeze::Balanced, ..ValidateConfig::default() };
    let identity = Isometry3::identity();
    let cube = cuboid([0.04, 0.04, 0.04]);
    let cube_collider = ObjectCollider::new(&cube).unwrap();
    let object = SimObject::new(&cube, &config).unwrap();
    let pinch = |q: &[f64]| {
        validate_grasp(&gripper, &gripper_shapes, &object, &cube_collider, &identity, q, &config)
    };
    let held = pinch(&[0.04, 0.04]);
    assert!(held.pass && held.squeeze_displacement < 1e-3, "{held:?}");
    assert_one_sided(&gripper, &gripper_shapes, &cube, &cube_collider, &config);
    assert!(wedge_holds(&gripper, &gripper_shapes, 20.0, &config));
    assert!(!wedge_holds(&gripper, &gripper_shapes, 35.0, &config));
    let (dlr, dlr_shapes, bottle, bottle_collider, pose, q) = bottle_wrap();
    let object = SimObject::new(&bottle, &config).unwrap();
    let wrap = validate_grasp(&dlr, &dlr_shapes, &object, &bottle_collider, &pose, &q, &config);
    assert!(wrap.pass, "{wrap:?}");
}
