//! Rows a simulator can use as they are: a database names its hand and lists the actuated
//! joints' URDF names in the order of the `joints` column. Checked on the LEAP hand, whose joints
//! are named "0" to "15" and whose chains do not run in name order: one grasp's joint vector,
//! replayed through the URDF by name with a forward kinematics written here from the URDF alone,
//! puts every link where warpgrasp's kinematics does.

use std::collections::HashMap;
use std::process::Command;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::hand::{Kinematics, load_hand_description};
use warpgrasp::output::{read_metadata, read_rows};
use warpgrasp::pipeline::{JOINT_NAMES, metadata_value};

use crate::common::repo;

/// Every link's pose (root frame to `pose`) from the URDF alone: origins, axes and the joint
/// values by name (joints not named are at 0).
fn urdf_link_poses(
    robot: &urdf_rs::Robot,
    pose: &Isometry3<f64>,
    values: &HashMap<String, f64>,
) -> HashMap<String, Isometry3<f64>> {
    let mut poses = HashMap::new();
    let children: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = robot.links.iter().find(|l| !children.contains(&l.name.as_str())).unwrap();
    poses.insert(root.name.clone(), *pose);
    // Joints in any order: place each once its parent is placed.
    while poses.len() < robot.links.len() {
        for joint in &robot.joints {
            let (Some(parent), false) =
                (poses.get(&joint.parent.link).copied(), poses.contains_key(&joint.child.link))
            else {
                continue;
            };
            let [x, y, z] = joint.origin.xyz.0;
            let [r, p, w] = joint.origin.rpy.0;
            let origin = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(r, p, w),
            );
            let axis = Vector3::from(joint.axis.xyz.0);
            let q = values.get(&joint.name).copied().unwrap_or(0.0);
            let motion = match joint.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Isometry3::rotation(axis.normalize() * q)
                }
                urdf_rs::JointType::Prismatic => {
                    Isometry3::translation(q * axis.x, q * axis.y, q * axis.z)
                }
                _ => Isometry3::identity(),
            };
            poses.insert(joint.child.link.clone(), parent * origin * motion);
        }
    }
    poses
}

#[test]
fn a_leap_grasp_replayed_by_joint_name_through_the_urdf_gives_the_same_link_poses() {
    let Some(urdf) = crate::common::shared("hands/leap_hand/leap_hand_right.urdf") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("leap.parquet");
    let output = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(["transfer", "--source", "datasets/demo/bottle.obj"])
        .args(["--grasp", "datasets/demo/bottle_grasp_leap.toml"])
        .args(["--target", "datasets/default/bottle_01.ply"])
        .args(["--variants", "1", "--pose-samples", "3", "--realignments", "1"])
        .args(["--validate", "none", "-q", "--out", out.to_str().unwrap()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(output.status.code().is_some_and(|c| c == 0 || c == 3), "{output:?}");
    let metadata = read_metadata(&out).unwrap();
    let value = |key: &str| metadata_value(&metadata, key).map(str::to_string);
    assert_eq!(value("hand_name").as_deref(), Some("leap_right"));
    assert!(value("hand_frame").is_some_and(|f| f.contains("root link")));
    let names: Vec<String> = serde_json::from_str(&value(JOINT_NAMES).unwrap()).unwrap();
    // Every actuated joint once; not the URDF's file order (its chains run "1", "0", "2", "3").
    let mut sorted = names.clone();
    sorted.sort_by_key(|n| n.parse::<u32>().unwrap());
    assert_eq!(sorted, (0..16).map(|i| i.to_string()).collect::<Vec<_>>());

    let robot = urdf_rs::read_file(&urdf).unwrap();
    let hand = load_hand_description(repo("datasets/hands/leap/leap_hand_right.toml")).unwrap();
    let rows = read_rows(&out).unwrap();
    let row = rows.iter().find(|r| r.joints.len() == 16 && !r.contact_links.is_empty()).unwrap();
    let values: HashMap<String, f64> =
        names.iter().cloned().zip(row.joints.iter().copied()).collect();
    let replayed = urdf_link_poses(&robot, &row.pose(), &values);
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &row.pose(), &row.joints);
    for (link, name) in hand.model.links.iter().enumerate() {
        let ours = kinematics.link_pose(link);
        let theirs = replayed[name];
        let offset = (ours.translation.vector - theirs.translation.vector).norm();
        let turn = ours.rotation.angle_to(&theirs.rotation);
        assert!(offset < 1e-9 && turn < 1e-9, "{name}: {offset} m, {turn} rad");
    }
    // A joint vector read in another order would not replay: swapping two joints moves links.
    let mut swapped = values.clone();
    swapped.insert("0".into(), values["1"]);
    swapped.insert("1".into(), values["0"]);
    let moved = urdf_link_poses(&robot, &row.pose(), &swapped);
    assert!(
        (moved["fingertip"].translation.vector - replayed["fingertip"].translation.vector).norm()
            > 1e-3
    );
}
