//! Hand-object collision, finger closing and collision removal, checked against analytic
//! geometry (a cylinder) and against parry's exact shape-mesh contact queries, which the
//! library's own probe-based queries do not use.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{SharedShape, TriMesh, TriMeshFlags};
use rand::{RngExt, SeedableRng};
use warpgrasp::geometry::{Mesh, primitives};
use warpgrasp::hand::*;

use crate::common::{dlr, repo, shared};

/// The Allegro hand; where ../shared/hands is absent, a failure, or `None` with
/// `WARPGRASP_NO_SHARED` set.
fn allegro() -> Option<Hand> {
    shared("hands/allegro_hand/allegro_hand_right.urdf")?;
    Some(load_hand_description(repo("datasets/hands/allegro/allegro_hand_right.toml")).unwrap())
}

/// A cylinder of radius 0.03 m and `length` along the object frame's y axis through `(x, 0, z)`.
fn cylinder(x: f64, z: f64, length: f64) -> Mesh {
    let along_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    primitives::cylinder(0.03, length, 64)
        .transformed(&Isometry3::from_parts(Translation3::new(x, 0.0, z), along_y))
}

/// Points on the surface of every collision shape of the hand (object frame): rings on
/// capsules and cylinders, grids on box faces, vertices of meshes, about 1 mm apart.
fn surface_points(hand: &Hand, kinematics: &Kinematics) -> Vec<(usize, Point3<f64>)> {
    let mut points = Vec::new();
    for (link, shapes) in hand.model.collisions.iter().enumerate() {
        for shape in shapes {
            let frame = kinematics.link_pose(link) * shape.origin;
            let mut local = Vec::new();
            match &shape.geometry {
                CollisionGeometry::Capsule { radius, half_length }
                | CollisionGeometry::Cylinder { radius, half_length } => {
                    let rings = (2.0 * half_length / 0.001).ceil() as usize;
                    for i in 0..=rings {
                        let z = -half_length + 2.0 * half_length * i as f64 / rings as f64;
                        for k in 0..64 {
                            let a = std::f64::consts::TAU * k as f64 / 64.0;
                            local.push(Point3::new(radius * a.cos(), radius * a.sin(), z));
                        }
                    }
                    if let CollisionGeometry::Capsule { .. } = shape.geometry {
                        for k in 0..200 {
                            let d = fibonacci(k, 200);
                            let cap = if d.z > 0.0 { *half_length } else { -half_length };
                            local.push(Point3::from(d * *radius + Vector3::z() * cap));
                        }
                    }
                }
                CollisionGeometry::Box { half_extents: h } => {
                    for axis in 0..3 {
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let (nu, nv) = ((h[u] / 0.0005) as usize, (h[v] / 0.0005) as usize);
                        for side in [-1.0, 1.0] {
                            for i in 0..=nu {
                                for j in 0..=nv {
                                    let mut p = Point3::origin();
                                    p[axis] = side * h[axis];
                                    p[u] = -h[u] + 2.0 * h[u] * i as f64 / nu as f64;
                                    p[v] = -h[v] + 2.0 * h[v] * j as f64 / nv as f64;
                                    local.push(p);
                                }
                            }
                        }
                    }
                }
                CollisionGeometry::Sphere { radius } => {
                    local.extend((0..400).map(|k| Point3::from(fibonacci(k, 400) * *radius)));
                }
                CollisionGeometry::Mesh { path, scale, .. } => {
                    let mesh = warpgrasp::io::load_mesh(path, &Default::default()).unwrap();
                    local.extend(
                        mesh.vertices().iter().map(|v| Point3::from(v.coords.component_mul(scale))),
                    );
                }
            }
            points.extend(local.into_iter().map(|p| (link, frame * p)));
        }
    }
    points
}

/// The k-th of n points spread evenly over the unit sphere.
fn fibonacci(k: usize, n: usize) -> Vector3<f64> {
    let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
    let a = k as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let r = (1.0 - z * z).sqrt();
    Vector3::new(r * a.cos(), r * a.sin(), z)
}

/// The open hand at the identity pose closed onto `object`, with the kinematics it left.
fn close_onto(hand: &Hand, object: &Mesh) -> (Closing, Kinematics) {
    let shapes = HandShapes::new(hand).unwrap();
    let object = ObjectCollider::new(object).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    let closing = close_fingers(
        hand,
        &shapes,
        &object,
        &Isometry3::identity(),
        &hand.open,
        &ClosingConfig::default(),
        &mut kinematics,
    );
    (closing, kinematics)
}

/// Closes `hand` at the identity pose around a cylinder through (x, 0, z) and checks every
/// finger touches it, nothing penetrates it and the contacts lie on it.
fn closes_around_a_cylinder(hand: &Hand, x: f64, z: f64) {
    let config = ClosingConfig::default();
    let (closing, mut kinematics) = close_onto(hand, &cylinder(x, z, 0.25));
    let axis_distance = |p: &Point3<f64>| ((p.x - x).powi(2) + (p.z - z).powi(2)).sqrt();
    // The 64-gon's flat sides lie between these radii.
    let (inscribed, outer) = (0.03 * (std::f64::consts::PI / 64.0).cos(), 0.03);
    for finger in &hand.fingers {
        let touched = closing.contacts.iter().any(|c| {
            finger.joints.iter().any(|&j| {
                let child = hand.model.joints[j].child;
                c.link == child
                    || hand.model.joints.iter().any(|f| f.parent == child && f.child == c.link)
            })
        });
        assert!(
            touched,
            "{}: finger {} makes no contact: {:?}",
            hand.model.name, finger.name, closing.contacts
        );
    }
    for c in &closing.contacts {
        let r = axis_distance(&c.point);
        assert!((inscribed - 1e-9..=outer + 1e-9).contains(&r), "contact off the surface: r = {r}");
        assert!(c.distance <= config.contact_distance);
        // The outward normal of a cylinder points away from its axis.
        let radial = Vector3::new(c.point.x - x, 0.0, c.point.z - z).normalize();
        assert!(c.normal.dot(&radial) > 0.99, "normal {:?} at {:?}", c.normal, c.point);
    }
    kinematics.update(&hand.model, &Isometry3::identity(), &closing.q);
    for (link, p) in surface_points(hand, &kinematics) {
        if p.y.abs() < 0.12 {
            let r = axis_distance(&p);
            assert!(
                r > inscribed - config.contact_distance,
                "{}: {} penetrates the cylinder by {:.5} m",
                hand.model.name,
                hand.model.links[link],
                inscribed - r
            );
        }
    }
    for (j, &v) in closing.q.iter().enumerate() {
        let (lo, hi) = hand.model.joints[hand.model.dofs[j]].limits;
        assert!((lo..=hi).contains(&v));
    }
}

/// The LEAP hand; where ../shared/hands is absent, a failure, or `None` with
/// `WARPGRASP_NO_SHARED` set.
fn leap() -> Option<Hand> {
    shared("hands/leap_hand/leap_hand_right.urdf")?;
    Some(load_hand_description(repo("datasets/hands/leap/leap_hand_right.toml")).unwrap())
}

/// Closing the open hand onto a 5 x 25 x 5 cm box (long along y) centred at `(x, 0, z)`: every
/// finger touches it, every contact lies on a face with that face's outward normal, and no
/// hand surface point ends up inside it.
fn closes_around_a_box(hand: &Hand, x: f64, z: f64) {
    let half = Vector3::new(0.025, 0.125, 0.025);
    let centre = Point3::new(x, 0.0, z);
    let mesh =
        primitives::cuboid([0.05, 0.25, 0.05]).transformed(&Isometry3::translation(x, 0.0, z));
    let config = ClosingConfig::default();
    let (closing, mut kinematics) = close_onto(hand, &mesh);
    for finger in &hand.fingers {
        let links: Vec<usize> = finger.joints.iter().map(|&j| hand.model.joints[j].child).collect();
        let touched = closing.contacts.iter().any(|c| {
            links.contains(&c.link)
                || hand.model.joints.iter().any(|j| links.contains(&j.parent) && j.child == c.link)
        });
        assert!(touched, "{}: finger {} misses the box", hand.model.name, finger.name);
    }
    for c in &closing.contacts {
        let d = c.point - centre;
        let faces: Vec<Vector3<f64>> = (0..3)
            .filter(|&k| (d[k].abs() - half[k]).abs() < 1e-6)
            .map(|k| Vector3::ith(k, d[k].signum()))
            .collect();
        assert!(!faces.is_empty(), "{}: contact off the box at {d:?}", hand.model.name);
        assert!(
            faces.iter().any(|n| c.normal.dot(n) > 0.99),
            "{}: normal {:?} at {d:?}",
            hand.model.name,
            c.normal
        );
    }
    kinematics.update(&hand.model, &Isometry3::identity(), &closing.q);
    for (link, p) in surface_points(hand, &kinematics) {
        let d = p - centre;
        let depth = (0..3).map(|k| half[k] - d[k].abs()).fold(f64::INFINITY, f64::min);
        assert!(
            depth < config.contact_distance,
            "{}: {} is {depth:.5} m inside the box",
            hand.model.name,
            hand.model.links[link]
        );
    }
}

#[test]
fn every_finger_of_each_hand_closes_onto_a_box() {
    closes_around_a_box(&dlr(), 0.05, 0.15);
    if let Some(hand) = allegro() {
        closes_around_a_box(&hand, 0.045, 0.0);
    }
    if let Some(hand) = leap() {
        closes_around_a_box(&hand, 0.06, 0.10);
    }
}

#[test]
fn every_leap_finger_closes_onto_a_cylinder_held_in_the_palm() {
    let Some(hand) = leap() else { return };
    closes_around_a_cylinder(&hand, 0.065, 0.10);
}

#[test]
fn every_dlr_finger_closes_onto_a_cylinder_held_in_the_palm() {
    closes_around_a_cylinder(&dlr(), 0.05, 0.15);
}

#[test]
fn every_allegro_finger_closes_onto_a_cylinder_held_in_the_palm() {
    let Some(hand) = allegro() else { return };
    closes_around_a_cylinder(&hand, 0.045, 0.0);
}

/// A 2 cm cube 1 m from the hand: an object no finger can reach.
fn far_away() -> ObjectCollider {
    ObjectCollider::new(
        &primitives::cuboid([0.01; 3]).transformed(&Isometry3::translation(1.0, 0.0, 0.0)),
    )
    .unwrap()
}

/// Every finger's closing joints at their closing limits: where preshaping heads in the tests.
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

// Closing and preshaping with no object in reach (fingers close to their limits or stop at
// the hand): tests/suite/self_collision.rs.

#[test]
fn preshaping_stops_each_finger_on_a_cylinder_along_its_straight_line() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let (x, z) = (0.05, 0.15);
    let object = ObjectCollider::new(&cylinder(x, z, 0.25)).unwrap();
    let config = ClosingConfig::default();
    let to = curled(&hand);
    let mut kinematics = Kinematics::new(&hand.model);
    let q = preshape_fingers(
        &hand,
        &shapes,
        &object,
        &Isometry3::identity(),
        &hand.open,
        &to,
        &config,
        &mut kinematics,
    );
    kinematics.update(&hand.model, &Isometry3::identity(), &q);
    let inscribed = 0.03 * (std::f64::consts::PI / 64.0).cos();
    let axis_distance = |p: &Point3<f64>| ((p.x - x).powi(2) + (p.z - z).powi(2)).sqrt();
    let points = surface_points(&hand, &kinematics);
    for finger in &hand.fingers {
        // One path parameter for all the finger's moving joints: the straight line.
        let moving: Vec<usize> = finger
            .joints
            .iter()
            .filter_map(|&j| hand.model.joints[j].dof)
            .filter(|&dof| to[dof] != hand.open[dof])
            .collect();
        let t: Vec<f64> =
            moving.iter().map(|&d| (q[d] - hand.open[d]) / (to[d] - hand.open[d])).collect();
        assert!(t.iter().all(|v| (v - t[0]).abs() < 1e-9), "{}: off the line {t:?}", finger.name);
        assert!(t[0] > 0.0 && t[0] < 1.0, "{}: t = {}", finger.name, t[0]);
        // It stopped touching: a link of the finger within the contact distance of the
        // surface, and none inside it.
        let mut links: Vec<usize> =
            finger.joints.iter().map(|&j| hand.model.joints[j].child).collect();
        let children: Vec<usize> = (hand.model.joints.iter())
            .filter(|joint| links.contains(&joint.parent))
            .map(|joint| joint.child)
            .collect();
        links.extend(children);
        let nearest = points
            .iter()
            .filter(|(link, p)| links.contains(link) && p.y.abs() < 0.12)
            .map(|(_, p)| axis_distance(p) - inscribed)
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest > -config.contact_distance && nearest < 2.0 * config.contact_distance,
            "{}: the nearest surface point of the finger is {nearest:.5} m from the cylinder",
            finger.name
        );
    }
}

/// parry's exact view of the hand against a mesh: the deepest penetration of any link shape
/// (by GJK/EPA contact with the triangles, or the shape's depth when its centre is inside).
struct ExactCheck {
    mesh: TriMesh,
}

impl ExactCheck {
    fn new(mesh: &Mesh) -> Self {
        let vertices = mesh.vertices().iter().map(|v| Vector::new(v.x, v.y, v.z)).collect();
        let mesh = TriMesh::with_flags(
            vertices,
            mesh.triangles().to_vec(),
            TriMeshFlags::ORIENTED | TriMeshFlags::MERGE_DUPLICATE_VERTICES,
        )
        .unwrap();
        Self { mesh }
    }

    fn depth(&self, hand: &Hand, kinematics: &Kinematics) -> f64 {
        let mut deepest = 0.0f64;
        for (link, shapes) in hand.model.collisions.iter().enumerate() {
            for shape in shapes {
                let frame = kinematics.link_pose(link) * shape.origin;
                let (parry, frame) = match &shape.geometry {
                    CollisionGeometry::Box { half_extents: h } => {
                        (SharedShape::cuboid(h.x, h.y, h.z), frame)
                    }
                    CollisionGeometry::Capsule { radius, half_length } => {
                        (SharedShape::capsule_z(*half_length, *radius), frame)
                    }
                    CollisionGeometry::Sphere { radius } => (SharedShape::ball(*radius), frame),
                    CollisionGeometry::Cylinder { radius, half_length } => (
                        SharedShape::cylinder(*half_length, *radius),
                        frame
                            * UnitQuaternion::from_axis_angle(
                                &Vector3::x_axis(),
                                std::f64::consts::FRAC_PI_2,
                            ),
                    ),
                    CollisionGeometry::Mesh { path, scale, .. } => {
                        let mesh = warpgrasp::io::load_mesh(path, &Default::default()).unwrap();
                        let points: Vec<_> = mesh
                            .vertices()
                            .iter()
                            .map(|v| Vector::new(v.x * scale.x, v.y * scale.y, v.z * scale.z))
                            .collect();
                        (SharedShape::convex_hull(&points).unwrap(), frame)
                    }
                };
                let q = frame.rotation.quaternion();
                let t = frame.translation.vector;
                let pose = Pose::from_parts(
                    Vector::new(t.x, t.y, t.z),
                    Rotation::from_xyzw(q.i, q.j, q.k, q.w),
                );
                if let Ok(Some(c)) = parry3d_f64::query::contact(
                    &pose,
                    parry.as_ref(),
                    &Pose::IDENTITY,
                    &self.mesh,
                    0.0,
                ) {
                    deepest = deepest.max(-c.dist);
                }
                if self.mesh.contains_local_point(Vector::new(t.x, t.y, t.z)) {
                    deepest = f64::INFINITY;
                }
            }
        }
        deepest
    }
}

/// The YCB mustard bottle (16k faces); where ../shared/objects is absent, a failure, or `None`
/// with `WARPGRASP_NO_SHARED` set.
fn ycb_bottle() -> Option<Mesh> {
    let path = shared("objects/ycb/006_mustard_bottle/nontextured.ply")?;
    Some(warpgrasp::io::load_mesh(&path, &Default::default()).unwrap())
}

#[test]
fn collision_removal_frees_100_random_penetrating_poses_around_a_ycb_bottle() {
    let Some(mesh) = ycb_bottle() else { return };
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let object = ObjectCollider::new(&mesh).unwrap();
    let exact = ExactCheck::new(&mesh);
    let config = RemovalConfig::default();
    let mut kinematics = Kinematics::new(&hand.model);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let centre = mesh.bounds().centre();
    let mut moves = Vec::new();
    let mut steps = (0, 0);
    while moves.len() < 100 {
        let axis = Vector3::from_fn(|_, _| rng.random::<f64>() - 0.5).normalize();
        let rotation = UnitQuaternion::from_scaled_axis(axis * rng.random::<f64>() * 3.0);
        let offset = Vector3::from_fn(|_, _| rng.random::<f64>() - 0.5) * 0.1;
        let palm_centre = Vector3::new(0.0, 0.0, 0.05);
        let pose = Isometry3::from_parts(
            Translation3::from(centre.coords + offset - rotation * palm_centre),
            rotation,
        );
        kinematics.update(&hand.model, &pose, &hand.open);
        if exact.depth(&hand, &kinematics) <= config.tolerance {
            continue;
        }
        let remove = |config: &RemovalConfig, kinematics: &mut Kinematics| {
            remove_collisions(
                &hand,
                &shapes,
                &object,
                &pose,
                &hand.open,
                &Push::Free,
                config,
                kinematics,
            )
        };
        let removal = remove(&config, &mut kinematics);
        if !removal.resolved {
            kinematics.update(&hand.model, &removal.pose, &removal.q);
            let mut left = Vec::new();
            object_penetrations(&shapes, &kinematics, &object, 0.0, Exactness::Exact, &mut left);
            let names: Vec<_> = left
                .iter()
                .map(|p| (hand.model.links[p.link].as_str(), p.depth, p.point))
                .collect();
            panic!("unresolved, depth {}: {names:?} {removal:?}", removal.depth);
        }
        kinematics.update(&hand.model, &removal.pose, &removal.q);
        let left = exact.depth(&hand, &kinematics);
        assert!(left <= config.tolerance + 2e-4, "parry still finds a penetration of {left} m");
        let mut self_left = Vec::new();
        self_penetrations(&shapes, &kinematics, config.tolerance, &mut self_left);
        assert!(self_left.is_empty());
        moves.push(removal.translation);
        // The fast removal frees it too, as exactly, with the stall rule too; without the rule
        // the pushes that stalled run on.
        let patient = RemovalConfig::fast();
        let fast = RemovalConfig { stall_iterations: 6, ..patient };
        let (quick, without) = (remove(&fast, &mut kinematics), remove(&patient, &mut kinematics));
        assert!(quick.resolved && without.resolved, "{quick:?} {without:?}");
        steps.0 += quick.steps;
        steps.1 += without.steps;
        kinematics.update(&hand.model, &quick.pose, &quick.q);
        let left = exact.depth(&hand, &kinematics);
        assert!(left <= config.tolerance + 2e-4, "fast: parry still finds {left} m");
        self_left.clear();
        self_penetrations(&shapes, &kinematics, config.tolerance, &mut self_left);
        assert!(self_left.is_empty());
    }
    eprintln!(
        "least-squares steps of the fast removal: {} with a stall rule of 6, {} without",
        steps.0, steps.1
    );
    assert!(steps.0 < steps.1, "{steps:?}");
    moves.sort_by(f64::total_cmp);
    let (median, max) = (moves[50], moves[99]);
    eprintln!("palm moved: median {median:.4} m, max {max:.4} m");
    // The bottle is 0.19 m tall: no push needs more than its size plus the hand's.
    assert!(max < 0.35, "moved {max} m");
    assert!(median < 0.08, "median move {median} m");
}

#[test]
fn a_thumb_curled_into_the_palm_self_collides_and_removal_separates_them() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
    let mut found = Vec::new();
    self_penetrations(&shapes, &kinematics, 0.0, &mut found);
    assert!(found.is_empty(), "the open hand self-collides: {found:?}");
    // The thumb curled fully into the palm.
    let mut curled = hand.open.clone();
    for &j in &hand.fingers[0].joints {
        if let Some(dof) = hand.model.joints[j].dof {
            curled[dof] = hand.model.joints[j].limits.1;
        }
    }
    kinematics.update(&hand.model, &Isometry3::identity(), &curled);
    self_penetrations(&shapes, &kinematics, 0.0, &mut found);
    let names: Vec<_> = found
        .iter()
        .map(|p| (hand.model.links[p.link].as_str(), hand.model.links[p.other.unwrap().0].as_str()))
        .collect();
    assert!(names.contains(&("palm", "thumb_distal")), "{names:?}");
    let far = far_away();
    let config = RemovalConfig::default();
    let removal = remove_collisions(
        &hand,
        &shapes,
        &far,
        &Isometry3::identity(),
        &curled,
        &Push::Free,
        &config,
        &mut kinematics,
    );
    assert!(removal.resolved, "{removal:?}");
    kinematics.update(&hand.model, &removal.pose, &removal.q);
    found.clear();
    self_penetrations(&shapes, &kinematics, config.tolerance, &mut found);
    assert!(found.is_empty(), "{found:?}");
}

#[test]
fn a_directed_push_moves_only_along_the_given_direction() {
    let hand = dlr();
    let shapes = HandShapes::new(&hand).unwrap();
    // A box in front of the palm that the palm overlaps by 5 mm.
    let object = ObjectCollider::new(
        &primitives::cuboid([0.02, 0.2, 0.2]).transformed(&Isometry3::translation(0.02, 0.0, 0.05)),
    )
    .unwrap();
    let mut kinematics = Kinematics::new(&hand.model);
    let mut back = vec![0.0; 6 + hand.model.dof()];
    back[0] = -1.0;
    let removal = remove_collisions(
        &hand,
        &shapes,
        &object,
        &Isometry3::identity(),
        &hand.open,
        &Push::Along(back),
        &RemovalConfig::default(),
        &mut kinematics,
    );
    assert!(removal.resolved);
    let t = removal.pose.translation.vector;
    assert!(
        t.y.abs() < 1e-12 && t.z.abs() < 1e-12 && removal.rotation < 1e-9 && removal.joints == 0.0
    );
    // The palm's front face is at x = 0.015 and the box starts at x = 0.01: 5 mm to go.
    assert!((-t.x - 0.005).abs() < 0.001, "moved {} m", -t.x);
}

#[test]
fn a_urdf_with_a_missing_collision_mesh_names_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("hand.urdf");
    std::fs::write(&urdf, r#"<robot name="h"><link name="palm"><collision><geometry><mesh filename="package://h/meshes/tip.stl"/></geometry></collision></link></robot>"#).unwrap();
    let message = load_hand(&urdf).unwrap_err().to_string();
    assert!(
        message.contains("hand.urdf") && message.contains("palm") && message.contains("tip.stl"),
        "{message}"
    );
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    let mesh = primitives::cuboid([0.01; 3]);
    warpgrasp::io::write_ply(dir.path().join("meshes/tip.ply"), &mesh, &[]).unwrap();
    let text = std::fs::read_to_string(&urdf).unwrap().replace("tip.stl", "tip.ply");
    std::fs::write(&urdf, text).unwrap();
    let model = load_hand(&urdf).unwrap();
    assert!(
        matches!(&model.collisions[0][0].geometry, CollisionGeometry::Mesh { path, .. } if path.ends_with("meshes/tip.ply"))
    );
}

#[test]
fn the_distance_grid_bounds_the_exact_distance_and_changes_no_query_answer() {
    let Some(mesh) = ycb_bottle() else { return };
    let object = ObjectCollider::new(&mesh).unwrap();
    let exact = ExactCheck::new(&mesh);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let bounds = mesh.bounds();
    let (lo, hi) = (bounds.min - Vector3::repeat(0.02), bounds.max + Vector3::repeat(0.02));
    let points: Vec<Point3<f64>> = (0..3000)
        .map(|_| Point3::from(Vector3::from_fn(|k, _| rng.random_range(lo[k]..hi[k]))))
        .collect();
    let radii: Vec<f64> = points.iter().map(|_| rng.random_range(0.0..0.03)).collect();
    // Answers of the queries before the grid exists (parry alone) ...
    let answers = |p: &Point3<f64>, r: f64| {
        (object.distance_within(p, r), object.nearest_within(p, r), object.contains(p))
    };
    let before: Vec<_> = points.iter().zip(&radii).map(|(p, &r)| answers(p, r)).collect();
    // ... and after the grids are made (the first `clearance` builds the coarse one, the
    // next query makes the exact one and fills its nodes as it goes): the same, bit for bit,
    // though many skip parry.
    for ((p, &r), answer) in points.iter().zip(&radii).zip(&before) {
        let (bound, inside) = object.clearance(p);
        let point = Vector::new(p.x, p.y, p.z);
        // parry's distance is negative inside.
        let distance = exact.mesh.distance_to_local_point(point, false).abs();
        assert!(bound <= distance + 1e-12, "bound {bound} above the distance {distance} at {p}");
        if bound > 0.0 {
            assert_eq!(inside, exact.mesh.contains_local_point(point), "side wrong at {p}");
        }
        assert_eq!(&answers(p, r), answer, "at {p} within {r}");
    }
}
