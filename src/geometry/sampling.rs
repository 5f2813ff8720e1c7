//! Area-weighted uniform sampling of surflets from a mesh.
//!
//! Each sample picks a triangle with probability proportional to its area, then a point uniformly
//! inside it (the square-root barycentric map). The normal is the triangle's, so it points out
//! when the mesh is oriented outward. A seeded ChaCha8 stream makes the result the same on every
//! machine and thread count.

use nalgebra::{Point3, UnitVector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::mesh::Mesh;
use super::surflet::{PAPER_DENSITY, Surflet};
use crate::error::{Error, Result};

/// How many surflets to draw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleSize {
    /// A density in surflets per square metre: `round(density * area)` surflets.
    Density(f64),
    /// An exact count.
    Count(usize),
}

/// Options for [`sample_surface`]. The default is the paper's density
/// ([`PAPER_DENSITY`], 100 surflets per patch of radius 13 mm) with seed 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SamplingConfig {
    /// How many surflets. Default: `SampleSize::Density(PAPER_DENSITY)`.
    pub size: SampleSize,
    /// Seed of the random stream. Default: 0.
    pub seed: u64,
}

impl Default for SamplingConfig {
    fn default() -> Self {
        Self { size: SampleSize::Density(PAPER_DENSITY), seed: 0 }
    }
}

impl SamplingConfig {
    /// The number of surflets this config draws from a surface of `area` m^2.
    pub fn count_for_area(&self, area: f64) -> Result<usize> {
        match self.size {
            SampleSize::Count(n) => Ok(n),
            SampleSize::Density(d) if d.is_finite() && d > 0.0 => Ok((d * area).round() as usize),
            SampleSize::Density(d) => Err(Error::InvalidParameter {
                name: "sampling density",
                detail: format!("{d} surflets per m^2; it must be positive and finite"),
            }),
        }
    }
}

/// Where a sampled surflet lies on the mesh, to interpolate per-vertex attributes there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SampleOrigin {
    /// The triangle, an index into [`Mesh::triangles`].
    pub face: u32,
    /// Barycentric weights of the triangle's three corners (they sum to 1).
    pub barycentric: [f64; 3],
}

/// Surflets sampled from a mesh, with where each came from.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSamples {
    /// The surflets, in the object frame.
    pub surflets: Vec<Surflet>,
    /// For each surflet, its triangle and barycentric coordinates.
    pub origins: Vec<SampleOrigin>,
}

impl SurfaceSamples {
    /// A per-vertex attribute of `mesh` interpolated at every sample, or `None` if the mesh has
    /// no attribute of that name. `mesh` must be the mesh the samples came from.
    pub fn interpolate(&self, mesh: &Mesh, attribute: &str) -> Option<Vec<f64>> {
        let values = mesh.attribute(attribute)?;
        Some(
            self.origins
                .iter()
                .map(|o| {
                    let t = mesh.triangles()[o.face as usize];
                    (0..3).map(|k| o.barycentric[k] * values[t[k] as usize]).sum()
                })
                .collect(),
        )
    }
}

/// Draws surflets from `mesh`, area-weighted and uniform, deterministic for `config.seed`.
///
/// Errors only on an invalid density.
pub fn sample_surface(mesh: &Mesh, config: &SamplingConfig) -> Result<SurfaceSamples> {
    let faces = mesh.triangles().len();
    let mut cumulative = Vec::with_capacity(faces);
    let mut normals = Vec::with_capacity(faces);
    let mut total = 0.0;
    for f in 0..faces {
        let scaled = mesh.scaled_normal(f);
        total += 0.5 * scaled.norm();
        cumulative.push(total);
        normals.push(UnitVector3::new_normalize(scaled));
    }
    let count = config.count_for_area(total)?;

    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut samples =
        SurfaceSamples { surflets: Vec::with_capacity(count), origins: Vec::with_capacity(count) };
    for _ in 0..count {
        let target = rng.random::<f64>() * total;
        let face = cumulative.partition_point(|&c| c <= target).min(faces - 1);
        let (r1, r2): (f64, f64) = (rng.random(), rng.random());
        let s = r1.sqrt();
        let barycentric = [1.0 - s, s * (1.0 - r2), s * r2];
        let [a, b, c] = mesh.corners(face);
        let point = Point3::from(
            a.coords * barycentric[0] + b.coords * barycentric[1] + c.coords * barycentric[2],
        );
        samples.surflets.push(Surflet::new(point, normals[face]));
        samples.origins.push(SampleOrigin { face: face as u32, barycentric });
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::primitives;

    #[test]
    fn same_seed_same_samples_other_seed_other_samples() {
        let mesh = primitives::icosphere(0.05, 2);
        let config = SamplingConfig { size: SampleSize::Count(500), seed: 7 };
        let a = sample_surface(&mesh, &config).unwrap();
        assert_eq!(a, sample_surface(&mesh, &config).unwrap());
        let b = sample_surface(&mesh, &SamplingConfig { seed: 8, ..config }).unwrap();
        assert_ne!(a.surflets, b.surflets);
    }

    #[test]
    fn samples_lie_on_their_face_with_its_normal() {
        let mesh = primitives::cuboid([0.1, 0.2, 0.3]);
        let samples = sample_surface(&mesh, &SamplingConfig::default()).unwrap();
        for (s, o) in samples.surflets.iter().zip(&samples.origins) {
            let [a, ..] = mesh.corners(o.face as usize);
            let n = mesh.scaled_normal(o.face as usize).normalize();
            assert!((s.point - a).dot(&n).abs() < 1e-15);
            assert!((s.normal.into_inner() - n).norm() < 1e-15);
            assert!((o.barycentric.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            assert!(o.barycentric.iter().all(|&w| w >= 0.0));
        }
    }

    #[test]
    fn interpolating_vertex_x_gives_back_sample_x() {
        let mut raw = crate::geometry::RawMesh::default();
        let cube = primitives::cuboid([1.0, 1.0, 1.0]);
        raw.positions = cube.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
        raw.faces = cube.triangles().iter().map(|t| t.map(i64::from)).collect();
        raw.attributes.insert("x".into(), cube.vertices().iter().map(|p| p.x).collect());
        let mesh = raw.into_mesh().unwrap();
        let samples =
            sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(50), seed: 1 })
                .unwrap();
        let xs = samples.interpolate(&mesh, "x").unwrap();
        for (s, x) in samples.surflets.iter().zip(xs) {
            assert!((s.point.x - x).abs() < 1e-12);
        }
        assert!(samples.interpolate(&mesh, "nope").is_none());
    }

    #[test]
    fn invalid_density_is_an_error() {
        let mesh = primitives::cuboid([1.0, 1.0, 1.0]);
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let config = SamplingConfig { size: SampleSize::Density(d), seed: 0 };
            assert!(sample_surface(&mesh, &config).is_err());
        }
    }
}
