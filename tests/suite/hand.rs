//! Hand models: URDF loading, forward kinematics against hand computation, Jacobians against
//! finite differences, the Allegro hand, and bad URDFs.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::Error;
use warpgrasp::hand::{Kinematics, direction_jacobian, load_hand, point_jacobian};

use crate::common::dlr;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A planar chain in the xy plane: base -> l1 (0.3 m) -> l2 (0.2 m) -> l3, joints about z, the
/// third mimicking the second with multiplier `m` and offset `o`.
fn planar_chain(m: f64, o: f64) -> String {
    format!(
        r#"<robot name="planar">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j2" multiplier="{m}" offset="{o}"/></joint>
</robot>"#
    )
}

#[test]
fn a_planar_chain_with_a_mimic_joint_matches_the_hand_computation() {
    let dir = tempfile::tempdir().unwrap();
    let model = load_hand(write(dir.path(), "planar.urdf", &planar_chain(0.5, 0.1))).unwrap();
    assert_eq!(model.dof(), 2);
    assert_eq!(model.links, ["base", "l1", "l2", "l3"]);
    let mut kinematics = Kinematics::new(&model);
    let (t1, t2) = (0.4, -0.7);
    kinematics.update(&model, &Isometry3::identity(), &[t1, t2]);
    // A point 0.1 m along l3's x axis: l3 is turned by t1 + t2 + (0.5 t2 + 0.1).
    let t3 = 0.5 * t2 + 0.1;
    let tip = kinematics.point(model.link("l3").unwrap(), &Point3::new(0.1, 0.0, 0.0));
    let expected = Point3::new(
        0.3 * t1.cos() + 0.2 * (t1 + t2).cos() + 0.1 * (t1 + t2 + t3).cos(),
        0.3 * t1.sin() + 0.2 * (t1 + t2).sin() + 0.1 * (t1 + t2 + t3).sin(),
        0.0,
    );
    assert!((tip - expected).norm() < 1e-12, "{tip} vs {expected}");
    // The hand pose moves everything rigidly.
    let pose = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
    );
    kinematics.update(&model, &pose, &[t1, t2]);
    let moved = kinematics.point(model.link("l3").unwrap(), &Point3::new(0.1, 0.0, 0.0));
    assert!((moved - pose * expected).norm() < 1e-12);
}

/// The Jacobian columns by central differences, same parameterisation as `point_jacobian`.
fn numeric_jacobian(
    model: &warpgrasp::hand::HandModel,
    pose: &Isometry3<f64>,
    q: &[f64],
    link: usize,
    local: &Point3<f64>,
) -> Vec<Vector3<f64>> {
    let h = 1e-6;
    let mut kinematics = Kinematics::new(model);
    let mut at = |pose: &Isometry3<f64>, q: &[f64]| {
        kinematics.update(model, pose, q);
        kinematics.point(link, local)
    };
    let mut columns = Vec::new();
    for k in 0..6 {
        let delta = |s: f64| {
            let mut v = Vector3::zeros();
            let mut w = Vector3::zeros();
            if k < 3 {
                v[k] = s
            } else {
                w[k - 3] = s
            }
            Isometry3::from_parts(Translation3::from(v), UnitQuaternion::from_scaled_axis(w)) * pose
        };
        columns.push((at(&delta(h), q) - at(&delta(-h), q)) / (2.0 * h));
    }
    for i in 0..q.len() {
        let (mut plus, mut minus) = (q.to_vec(), q.to_vec());
        plus[i] += h;
        minus[i] -= h;
        columns.push((at(pose, &plus) - at(pose, &minus)) / (2.0 * h));
    }
    columns
}

/// The Allegro URDF; where ../shared/hands is absent, a failure, or `None` with
/// `WARPGRASP_NO_SHARED` set.
fn allegro() -> Option<PathBuf> {
    crate::common::shared("hands/allegro_hand/allegro_hand_right.urdf")
}

#[test]
fn the_allegro_hand_loads_with_16_dof_and_its_jacobians_match_finite_differences() {
    let Some(path) = allegro() else { return };
    let model = load_hand(&path).unwrap();
    assert_eq!(model.dof(), 16);
    assert_eq!(model.joints.len(), 22);
    let pose = Isometry3::from_parts(
        Translation3::new(0.05, -0.02, 0.3),
        UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1),
    );
    let q: Vec<f64> = (0..16).map(|i| 0.1 + 0.05 * i as f64).collect();
    let mut kinematics = Kinematics::new(&model);
    kinematics.update(&model, &pose, &q);
    let mut analytic = vec![Vector3::zeros(); 22];
    for link in 1..model.links.len() {
        let local = Point3::new(0.01, -0.005, 0.02);
        point_jacobian(&model, &kinematics, link, &local, &mut analytic);
        let numeric = numeric_jacobian(&model, &pose, &q, link, &local);
        for (k, (a, n)) in analytic.iter().zip(&numeric).enumerate() {
            let scale = n.norm().max(1e-3);
            assert!(
                (a - n).norm() / scale < 1e-6,
                "link {}, parameter {k}: {a} vs {n}",
                model.links[link]
            );
        }
    }
}

#[test]
fn mimic_joints_enter_the_jacobian_through_their_leader() {
    let dir = tempfile::tempdir().unwrap();
    let model = load_hand(write(dir.path(), "planar.urdf", &planar_chain(1.0, 0.0))).unwrap();
    let mut kinematics = Kinematics::new(&model);
    let q = [0.2, 0.5];
    kinematics.update(&model, &Isometry3::identity(), &q);
    let link = model.link("l3").unwrap();
    let local = Point3::new(0.1, 0.0, 0.0);
    let mut analytic = vec![Vector3::zeros(); 8];
    point_jacobian(&model, &kinematics, link, &local, &mut analytic);
    for (a, n) in
        analytic.iter().zip(numeric_jacobian(&model, &Isometry3::identity(), &q, link, &local))
    {
        assert!((a - n).norm() < 1e-8, "{a} vs {n}");
    }
}

#[test]
fn bad_urdfs_name_the_file_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let missing = load_hand(d.join("none.urdf")).unwrap_err();
    assert!(matches!(missing, Error::Io { .. }), "{missing}");
    let cases = [
        ("broken.urdf", "<robot name=\"x\"><link name=\"a\"></robot>".to_string(), "broken.urdf"),
        (
            "parent.urdf",
            planar_chain(1.0, 0.0).replace("<parent link=\"l1\"/>", "<parent link=\"nope\"/>"),
            "does not exist",
        ),
        (
            "limits.urdf",
            planar_chain(1.0, 0.0).replacen(
                "lower=\"-3\" upper=\"3\"",
                "lower=\"1\" upper=\"-1\"",
                1,
            ),
            "above upper",
        ),
        (
            "mimic.urdf",
            planar_chain(1.0, 0.0).replace("mimic joint=\"j2\"", "mimic joint=\"j9\""),
            "mimics \"j9\"",
        ),
        (
            "cycle.urdf",
            planar_chain(1.0, 0.0).replace(
                "<parent link=\"base\"/><child link=\"l1\"/>",
                "<parent link=\"l3\"/><child link=\"l1\"/>",
            ),
            "cycle",
        ),
    ];
    for (name, text, expected) in cases {
        let message = load_hand(write(d, name, &text)).unwrap_err().to_string();
        assert!(message.contains(name), "{message}");
        assert!(message.contains(expected), "{name}: {message}");
    }
}

/// The Allegro URDF's `effort="10"` placeholders give way to the description's 0.7 N m on every
/// actuated joint; a per-joint table changes only the joints it names; a torque that is not
/// positive, or one on an unknown or fixed joint, is refused naming the file and the joint.
#[test]
fn a_hand_description_s_effort_replaces_the_urdf_s() {
    let Some(urdf) = allegro() else { return };
    let model = load_hand(&urdf).unwrap();
    assert!(model.dofs.iter().all(|&j| model.joints[j].effort == Some(10.0)));
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("datasets/hands/allegro/allegro_hand_right.toml");
    let hand = warpgrasp::hand::load_hand_description(&path).unwrap();
    let efforts: Vec<_> = hand.model.dofs.iter().map(|&j| hand.model.joints[j].effort).collect();
    assert_eq!(efforts, vec![Some(0.7); 16]);

    let original = std::fs::read_to_string(&path).unwrap().replace(
        "urdf = \"../../../../shared/hands/allegro_hand/allegro_hand_right.urdf\"",
        &format!("urdf = {:?}", urdf.display().to_string()),
    );
    let dir = tempfile::tempdir().unwrap();
    let with = |effort: &str| {
        let text = original.replace("effort = 0.7\n", &format!("{effort}\n"));
        assert_ne!(text, original);
        let path = write(dir.path(), "hand.toml", &text);
        (warpgrasp::hand::load_hand_description(&path), path)
    };
    let (hand, _) = with("effort = { \"joint_12.0\" = 1.5 }");
    let hand = hand.unwrap();
    for &j in &hand.model.dofs {
        let joint = &hand.model.joints[j];
        assert_eq!(joint.effort, Some(if joint.name == "joint_12.0" { 1.5 } else { 10.0 }));
    }
    for (effort, needle) in [
        ("effort = 0.0", "must be a positive torque"),
        ("effort = { \"joint_3.0\" = -1.0 }", "joint_3.0 = -1 must be a positive torque"),
        ("effort = { \"joint_99\" = 1.0 }", "no joint \"joint_99\""),
        ("effort = { \"joint_3.0_tip\" = 1.0 }", "\"joint_3.0_tip\" is not actuated"),
    ] {
        match with(effort) {
            (Err(Error::InvalidFile { path: p, detail, .. }), path) => {
                assert_eq!(p, path);
                assert!(detail.contains("effort") && detail.contains(needle), "{detail}");
            }
            (other, _) => panic!("{effort}: {:?}", other.map(|h| h.model.name)),
        }
    }
}

#[test]
fn the_dlr_hit_hand_has_15_dof_five_fingers_and_a_reference_point_per_phalanx() {
    let hand = dlr();
    assert_eq!(hand.model.dof(), 15);
    assert_eq!(hand.model.joints.iter().filter(|j| j.mimic.is_some()).count(), 5);
    assert_eq!(hand.fingers.len(), 5);
    assert_eq!(hand.reference_points.len(), 15);
    assert_eq!(hand.model.links[hand.palm], "palm");
}

#[test]
fn a_straight_dlr_finger_is_105_mm_long_and_closing_curls_it_towards_the_palm_front() {
    // At q = 0 every finger is straight: the fingertip (25 mm along the distal link's y axis) is
    // 55 + 25 + 25 mm from the knuckle, along the finger base's x axis (the notes' DH rows; the
    // abduction joint turns about the base z axis, perpendicular to the finger).
    let hand = dlr();
    let model = &hand.model;
    let mut kinematics = Kinematics::new(model);
    kinematics.update(model, &Isometry3::identity(), &[0.0; 15]);
    let tips: Vec<_> = ["index", "middle", "ring", "little", "thumb"]
        .iter()
        .map(|f| {
            let tip = kinematics
                .point(model.link(&format!("{f}_distal")).unwrap(), &Point3::new(0.0, 0.025, 0.0));
            let base = kinematics.link_pose(model.link(&format!("{f}_base")).unwrap());
            let along = base.rotation * Vector3::x();
            (
                (tip - Point3::from(base.translation.vector)).norm(),
                (tip - Point3::from(base.translation.vector)).normalize().dot(&along),
            )
        })
        .collect();
    for (length, alignment) in &tips {
        assert!((length - 0.105).abs() < 1e-9, "{length}");
        assert!((alignment - 1.0).abs() < 1e-9, "{alignment}");
    }
    // Closing (j1, j2 and the mimicked j3 at 0.9 rad) brings the four fingertips in front of the
    // palm (+x) and the thumb tip towards the fingers.
    let q: Vec<f64> = (0..15).map(|i| if i % 3 == 0 { 0.0 } else { 0.9 }).collect();
    kinematics.update(model, &Isometry3::identity(), &q);
    for f in ["index", "middle", "ring", "little"] {
        let tip = kinematics
            .point(model.link(&format!("{f}_distal")).unwrap(), &Point3::new(0.0, 0.025, 0.0));
        assert!(tip.x > 0.06, "{f}: {tip}");
    }
    let thumb =
        kinematics.point(model.link("thumb_distal").unwrap(), &Point3::new(0.0, 0.025, 0.0));
    assert!(thumb.x.abs() < 0.03 && thumb.y.abs() < 0.03, "thumb {thumb}");
}

#[test]
fn the_mimic_distal_joint_turns_with_the_medial_joint() {
    let hand = dlr();
    let model = &hand.model;
    let mut kinematics = Kinematics::new(model);
    let mut q = vec![0.0; 15];
    q[5] = 0.4; // index j2 (each finger has j0, j1, j2 actuated)
    kinematics.update(model, &Isometry3::identity(), &q);
    let (medial, distal) =
        (model.link("index_medial").unwrap(), model.link("index_distal").unwrap());
    let j2_angle = kinematics
        .link_pose(model.link("index_proximal").unwrap())
        .rotation
        .angle_to(&kinematics.link_pose(medial).rotation);
    // The distal frame's turn relative to the medial frame, less its fixed -pi/2 offset at zero.
    let mut zero = Kinematics::new(model);
    zero.update(model, &Isometry3::identity(), &[0.0; 15]);
    let relative =
        |k: &Kinematics| k.link_pose(medial).rotation.inverse() * k.link_pose(distal).rotation;
    let j3_angle = relative(&zero).angle_to(&relative(&kinematics));
    assert!(
        (j2_angle - 0.4).abs() < 1e-12 && (j3_angle - 0.4).abs() < 1e-12,
        "{j2_angle} {j3_angle}"
    );
}

#[test]
fn reference_points_generated_from_the_collision_geometry_match_the_authored_ones() {
    // The DLR description lists its reference points, reasoned from the link frames by hand
    // (scripts/make_dlr_hit2.py); without them they are generated from the capsules and the
    // closing motion. The two must agree.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/hands/dlr_hit2");
    let authored = dlr();
    let text = std::fs::read_to_string(root.join("dlr_hit2.toml")).unwrap();
    let stripped = text.split("[[reference_point]]").next().unwrap().replace(
        "urdf = \"dlr_hit2.urdf\"",
        &format!("urdf = {:?}", root.join("dlr_hit2.urdf").to_str().unwrap()),
    );
    let dir = tempfile::tempdir().unwrap();
    let generated =
        warpgrasp::hand::load_hand_description(write(dir.path(), "dlr.toml", &stripped)).unwrap();
    assert_eq!(generated.reference_points.len(), 15);
    for r in &authored.reference_points {
        let g = generated
            .reference_points
            .iter()
            .find(|g| g.link == r.link)
            .expect("a point on every phalanx");
        assert!(
            (g.point - r.point).norm() < 1e-9,
            "{}: {} vs {}",
            authored.model.links[r.link],
            g.point,
            r.point
        );
        assert!((g.normal.into_inner() - r.normal.into_inner()).norm() < 1e-9);
    }
}

#[test]
fn reference_normal_jacobians_match_finite_differences_with_mimic_joints() {
    let hand = dlr();
    let model = &hand.model;
    let pose = Isometry3::from_parts(
        Translation3::new(0.05, -0.02, 0.3),
        UnitQuaternion::from_euler_angles(0.4, -0.3, 1.1),
    );
    let q: Vec<f64> = (0..model.dof()).map(|i| 0.05 + 0.03 * i as f64).collect();
    let mut kinematics = Kinematics::new(model);
    let h = 1e-6;
    let mut normal_at = |pose: &Isometry3<f64>, q: &[f64], link: usize, local: &Vector3<f64>| {
        kinematics.update(model, pose, q);
        kinematics.link_pose(link).rotation * local
    };
    let mut analytic = vec![Vector3::zeros(); 6 + model.dof()];
    for r in &hand.reference_points {
        let n = r.normal.into_inner();
        let mut numeric = Vec::new();
        for k in 0..6 {
            let delta = |s: f64| {
                let mut v = Vector3::zeros();
                let mut w = Vector3::zeros();
                if k < 3 {
                    v[k] = s
                } else {
                    w[k - 3] = s
                }
                Isometry3::from_parts(Translation3::from(v), UnitQuaternion::from_scaled_axis(w))
                    * pose
            };
            numeric.push(
                (normal_at(&delta(h), &q, r.link, &n) - normal_at(&delta(-h), &q, r.link, &n))
                    / (2.0 * h),
            );
        }
        for i in 0..q.len() {
            let (mut plus, mut minus) = (q.clone(), q.clone());
            plus[i] += h;
            minus[i] -= h;
            numeric.push(
                (normal_at(&pose, &plus, r.link, &n) - normal_at(&pose, &minus, r.link, &n))
                    / (2.0 * h),
            );
        }
        let mut k2 = Kinematics::new(model);
        k2.update(model, &pose, &q);
        direction_jacobian(model, &k2, r.link, &n, &mut analytic);
        for (k, (a, b)) in analytic.iter().zip(&numeric).enumerate() {
            let scale = b.norm().max(1e-3);
            assert!(
                (a - b).norm() / scale < 1e-6,
                "{}, parameter {k}: {a} vs {b}",
                model.links[r.link]
            );
        }
    }
}

#[test]
fn an_update_that_moves_one_finger_gives_the_poses_a_fresh_workspace_computes() {
    let hand = dlr();
    let model = &hand.model;
    let pose = Isometry3::from_parts(
        Translation3::new(0.01, -0.02, 0.3),
        UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
    );
    let mut q: Vec<f64> = (0..model.dof()).map(|i| 0.05 * i as f64).collect();
    let mut kept = Kinematics::new(model);
    kept.update(model, &pose, &q);
    // One finger's joint, then the hand pose alone, then nothing at all changes.
    let moved_pose = Isometry3::translation(0.0, 0.0, 0.001) * pose;
    for (step, hand_pose) in [pose, moved_pose, moved_pose].iter().enumerate() {
        if step == 0 {
            q[4] += 0.1;
        }
        kept.update(model, hand_pose, &q);
        let mut fresh = Kinematics::new(model);
        fresh.update(model, hand_pose, &q);
        for link in 0..model.links.len() {
            assert_eq!(kept.link_pose(link), fresh.link_pose(link), "link {link}, step {step}");
        }
    }
}
