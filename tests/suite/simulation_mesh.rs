//! The physics test's simplified contact mesh (`validate::contact_mesh`): against analytic surfaces
//! (a finely cut box is a box, a sphere's cut keeps to the sphere) and on the real meshes of the
//! default set and YCB, the simplified surface stays within the tolerance of the exact one,
//! measured both ways (`validate::deviation`, and analytically where the surface is known), with far fewer triangles; a zero
//! tolerance keeps the exact mesh.

use nalgebra::{Point3, Vector3};
use warpgrasp::geometry::Mesh;
use warpgrasp::geometry::primitives::{cuboid, icosphere};
use warpgrasp::io::load_mesh;
use warpgrasp::validate::{contact_mesh as simplify, deviation};

use crate::common::{repo, shared};

/// The tolerance measured against the exact mesh (`ValidateConfig::mesh_tolerance = 0.0005`).
const TOLERANCE: f64 = 0.0005;

/// A box of `size` (m) whose every face is cut into `n` x `n` squares of two triangles each.
fn cut_box(size: [f64; 3], n: usize) -> Mesh {
    let half = Vector3::from(size) / 2.0;
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    let mut triangles = Vec::new();
    // Each face: its normal axis, its sign and two in-plane axes (right-handed with the normal).
    for (axis, u, v) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
        for sign in [1.0, -1.0] {
            let start = vertices.len() as u32;
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = Point3::origin();
                    p[axis] = sign * half[axis];
                    p[u] = (i as f64 / n as f64 * 2.0 - 1.0) * half[u];
                    p[v] = (j as f64 / n as f64 * 2.0 - 1.0) * half[v];
                    vertices.push(p);
                }
            }
            let at = |i: usize, j: usize| start + (i * (n + 1) + j) as u32;
            for i in 0..n {
                for j in 0..n {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    if sign > 0.0 {
                        triangles.extend([[a, b, c], [a, c, d]]);
                    } else {
                        triangles.extend([[a, c, b], [a, d, c]]);
                    }
                }
            }
        }
    }
    // The shared edges' duplicate vertices are welded by the loader's checks.
    Mesh::new(vertices, triangles).unwrap()
}

#[test]
fn a_finely_cut_box_simplifies_to_a_few_triangles_of_the_same_box() {
    let fine = cut_box([0.06, 0.04, 0.1], 20);
    let coarse = simplify(&fine, TOLERANCE);
    assert!(fine.triangles().len() >= 4800, "{}", fine.triangles().len());
    assert!(coarse.triangles().len() <= 200, "{} triangles left", coarse.triangles().len());
    // A box's surface is flat on each face: every kept point lies on the box, every face
    // centre too (each coordinate's extreme on at least one axis, within the others).
    for f in 0..coarse.triangles().len() {
        let [a, b, c] = coarse.corners(f);
        let centre = Point3::from((a.coords + b.coords + c.coords) / 3.0);
        let on_face = (0..3).any(|k| (centre[k].abs() - [0.03, 0.02, 0.05][k]).abs() < 1e-9);
        assert!(on_face, "face centre {centre} is off the box");
    }
    let volume = coarse.mass_properties().volume;
    assert!((volume - 0.06 * 0.04 * 0.1).abs() < 1e-9, "volume {volume}");
}

#[test]
fn a_sphere_simplifies_within_the_tolerance_of_the_sphere() {
    let radius = 0.04;
    let fine = icosphere(radius, 5);
    let coarse = simplify(&fine, TOLERANCE);
    let (before, after) = (fine.triangles().len(), coarse.triangles().len());
    eprintln!("sphere: {before} -> {after} triangles");
    assert!(after * 4 < before, "{before} -> {after} triangles");
    // Analytic truth: the fine sphere's vertices lie on the sphere and its chords sink at most
    // r (1 - cos(half the edge's angle)) inside; the simplified faces may cut deeper, by at most
    // the tolerance, and no point of them leaves the ball.
    let chord = fine_chord_sag(&fine, radius);
    for f in 0..after {
        let [a, b, c] = coarse.corners(f);
        for w in [[1.0, 1.0, 1.0], [1.0, 1.0, 0.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]] {
            let s: f64 = w.iter().sum();
            let p = (a.coords * w[0] + b.coords * w[1] + c.coords * w[2]) / s;
            let inside = radius - p.norm();
            assert!(inside > -1e-9, "a face point leaves the sphere by {}", -inside);
            assert!(inside <= chord + TOLERANCE, "a face point sinks {inside} m into it");
        }
    }
}

/// The deepest point of `mesh`'s edges below the sphere of `radius` (its chords' sag).
fn fine_chord_sag(mesh: &Mesh, radius: f64) -> f64 {
    let mut sag = 0.0f64;
    for f in 0..mesh.triangles().len() {
        let [a, b, c] = mesh.corners(f);
        for (p, q) in [(a, b), (b, c), (c, a)] {
            sag = sag.max(radius - ((p.coords + q.coords) / 2.0).norm());
        }
        sag = sag.max(radius - ((a.coords + b.coords + c.coords) / 3.0).norm());
    }
    sag
}

#[test]
fn a_zero_tolerance_keeps_the_exact_mesh() {
    let fine = cut_box([0.06, 0.04, 0.1], 4);
    let same = simplify(&fine, 0.0);
    assert_eq!(same.vertices(), fine.vertices());
    assert_eq!(same.triangles(), fine.triangles());
    assert!(deviation(&fine, &cuboid([0.06, 0.04, 0.1])) < 1e-12);
}

/// The real meshes the evaluation simulates: each simplified within the tolerance, measured,
/// the default set's (smooth, generated) to at most a fifth of their triangles, YCB's scans
/// (noisy at the tolerance's scale) to at most three quarters.
#[test]
fn real_meshes_simplify_within_the_tolerance() {
    let mut paths: Vec<_> = [
        "bottle_00",
        "drill_00",
        "hammer_00",
        "joystick_00",
        "mug_00",
        "spray_bottle_00",
        "shovel_handle_00",
    ]
    .iter()
    .map(|name| repo(&format!("datasets/default/{name}.ply")))
    .collect();
    let generated = paths.len();
    for name in ["035_power_drill", "025_mug"] {
        match shared(&format!("objects/ycb/{name}/nontextured.ply")) {
            Some(path) => paths.push(path),
            None => return,
        }
    }
    for (i, path) in paths.into_iter().enumerate() {
        let mesh = load_mesh(&path, &Default::default()).unwrap();
        let coarse = simplify(&mesh, TOLERANCE);
        let measured = deviation(&mesh, &coarse);
        let (before, after) = (mesh.triangles().len(), coarse.triangles().len());
        eprintln!("{}: {before} -> {after} triangles, {measured:.6} m", path.display());
        assert!(measured <= TOLERANCE, "{}: {measured} m from the exact mesh", path.display());
        let share = if i < generated { 0.2 } else { 0.75 };
        assert!(
            after as f64 <= share * before as f64,
            "{}: {before} -> {after} triangles",
            path.display()
        );
    }
}
