//! Statistical checks of surflet sampling against exact geometry.

use std::f64::consts::PI;

use nalgebra::Point3;
use warpgrasp::geometry::{
    Mesh, PAPER_DENSITY, PAPER_PATCH_RADIUS, SampleSize, SamplingConfig, SurfletCloud, primitives,
    sample_surface,
};

/// Ten disjoint right triangles in the plane z = 0, alternating areas 1/2 and 3/2 (m^2).
fn two_area_mesh() -> Mesh {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for k in 0..10 {
        let x0 = 3.0 * k as f64;
        let leg = if k % 2 == 0 { 1.0 } else { 3f64.sqrt() };
        let base = vertices.len() as u32;
        vertices.extend([
            Point3::new(x0, 0.0, 0.0),
            Point3::new(x0 + leg, 0.0, 0.0),
            Point3::new(x0, leg, 0.0),
        ]);
        triangles.push([base, base + 1, base + 2]);
    }
    Mesh::new(vertices, triangles).unwrap()
}

#[test]
fn faces_are_chosen_in_proportion_to_their_area() {
    let mesh = two_area_mesh();
    let n = 40_000;
    // Chi-square with 9 degrees of freedom; 27.88 is the 0.1 % critical value.
    for seed in 0..5 {
        let samples =
            sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(n), seed }).unwrap();
        let mut counts = [0usize; 10];
        for o in &samples.origins {
            counts[o.face as usize] += 1;
        }
        let chi2: f64 = counts
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                let expected = n as f64 * if k % 2 == 0 { 0.5 } else { 1.5 } / 10.0;
                (c as f64 - expected).powi(2) / expected
            })
            .sum();
        assert!(chi2 < 27.88, "seed {seed}: chi2 = {chi2}, counts {counts:?}");
    }
}

#[test]
fn points_are_uniform_inside_a_triangle() {
    // Split the unit right triangle at x = 1/2: the part with x < 1/2 holds 3/4 of its area.
    let mesh = Mesh::new(
        vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let n = 40_000;
    let samples =
        sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(n), seed: 9 }).unwrap();
    let left = samples.surflets.iter().filter(|s| s.point.x < 0.5).count() as f64 / n as f64;
    // Binomial standard deviation is 0.0022; allow 4 sigma.
    assert!((left - 0.75).abs() < 0.009, "{left}");
}

#[test]
fn normals_point_out_of_a_sphere() {
    let mesh = primitives::icosphere(0.05, 4);
    let samples = sample_surface(&mesh, &SamplingConfig::default()).unwrap();
    assert!(samples.surflets.len() > 5_000);
    for s in &samples.surflets {
        assert!(s.normal.dot(&s.point.coords) > 0.0, "{s:?}");
    }
}

#[test]
fn the_paper_density_puts_100_surflets_in_a_13_mm_patch() {
    // On a sphere, the surface within chord distance r of a surface point is a cap of area exactly
    // pi r^2 (Archimedes), whatever the sphere's radius. At the paper's density a patch of
    // r = 13 mm therefore holds 100 surflets on average.
    let mesh = primitives::icosphere(0.06, 5);
    let samples = sample_surface(&mesh, &SamplingConfig::default()).unwrap();
    let expected_total = PAPER_DENSITY * mesh.area();
    assert!((samples.surflets.len() as f64 / expected_total - 1.0).abs() < 1e-3);
    let cloud = SurfletCloud::new(samples.surflets);
    let queries =
        sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(400), seed: 99 }).unwrap();
    let mean = queries
        .surflets
        .iter()
        .map(|q| cloud.within_radius(&q.point, PAPER_PATCH_RADIUS).len() as f64)
        .sum::<f64>()
        / queries.surflets.len() as f64;
    let expected = PAPER_DENSITY * PI * PAPER_PATCH_RADIUS * PAPER_PATCH_RADIUS;
    assert!(
        (mean / expected - 1.0).abs() < 0.05,
        "mean {mean} surflets per patch, expected {expected}"
    );
}
