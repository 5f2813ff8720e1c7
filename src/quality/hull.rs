//! Ferrari-Canny epsilon and volume of the grasp wrench space, from the 6-D convex hull computed
//! by qhull (option `Qt`; qhull pre-merges exactly, `Qx`, by default in 6-D, so this is the hull SciPy's `ConvexHull` computes).
//!
//! Epsilon is the smallest distance from the origin to a facet hyperplane (qhull's facet offsets,
//! with outward unit normals). The volume is summed over qhull's simplicial facets as the cones
//! from the wrenches' centroid: `sum |det(v_1 - g, ..., v_6 - g)| / 6!`.

use nalgebra::Matrix6;
use qhull::Qh;

use super::wrench::Wrench;
use crate::error::{Error, Result};

/// Quality measures of a wrench hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullQuality {
    /// Radius of the largest origin-centred ball inside the hull (dimensionless); 0 when the
    /// origin is not strictly inside.
    pub epsilon: f64,
    /// The hull's 6-D volume (dimensionless).
    pub volume: f64,
    /// Facets of the triangulated hull.
    pub facets: usize,
}

/// The epsilon and volume of the hull of `wrenches`, or qhull's message when it cannot build one
/// (fewer than 7 points, or all in a hyperplane).
pub fn hull_quality(wrenches: &[Wrench]) -> Result<HullQuality> {
    hull_of(wrenches)
}

fn hull_of(wrenches: &[Wrench]) -> Result<HullQuality> {
    if wrenches.len() < 7 {
        return Err(Error::hull(format!(
            "{} wrenches cannot span a 6-D hull (7 needed)",
            wrenches.len()
        )));
    }
    let qh = Qh::builder()
        .qhull_args(["Qt"])
        .map_err(Error::hull)?
        .compute(true)
        .build_from_iter(wrenches.iter().map(|w| w.iter().copied().collect::<Vec<_>>()))
        .map_err(Error::hull)?;
    let centroid: Wrench = wrenches.iter().sum::<Wrench>() / wrenches.len() as f64;
    let mut epsilon = f64::INFINITY;
    let mut volume = 0.0;
    let mut facets = 0;
    for facet in qh.facets() {
        facets += 1;
        epsilon = epsilon.min(-facet.offset());
        let vertices = facet
            .vertices()
            .ok_or_else(|| Error::hull("qhull returned a facet without vertices"))?;
        let mut simplex = Matrix6::zeros();
        let mut count = 0;
        for (column, vertex) in vertices.iter().enumerate().take(6) {
            let point = vertex
                .point()
                .ok_or_else(|| Error::hull("qhull returned a vertex without coordinates"))?;
            for row in 0..6 {
                simplex[(row, column)] = point[row] - centroid[row];
            }
            count += 1;
        }
        if count != 6 {
            return Err(Error::hull(format!(
                "qhull returned a facet with {count} vertices; 6 expected"
            )));
        }
        volume += simplex.determinant().abs();
    }
    Ok(HullQuality { epsilon: epsilon.max(0.0), volume: volume / 720.0, facets })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_polytope_with_radii_has_the_closed_form_values() {
        // Vertices +-a_i e_i: facets sum_i (+-x_i / a_i) = 1, at distance 1 / sqrt(sum 1 / a_i^2)
        // from the origin; volume 2^6 prod a_i / 6!.
        let a = [1.0, 2.0, 0.5, 1.5, 3.0, 0.8];
        let points: Vec<Wrench> = (0..12)
            .map(|k| {
                let mut w = Wrench::zeros();
                w[k / 2] = if k % 2 == 0 { a[k / 2] } else { -a[k / 2] };
                w
            })
            .collect();
        let q = hull_quality(&points).unwrap();
        let epsilon = 1.0 / a.iter().map(|x| 1.0 / (x * x)).sum::<f64>().sqrt();
        let volume = 64.0 * a.iter().product::<f64>() / 720.0;
        assert!((q.epsilon / epsilon - 1.0).abs() < 1e-12, "{} vs {epsilon}", q.epsilon);
        assert!((q.volume / volume - 1.0).abs() < 1e-12, "{} vs {volume}", q.volume);
        assert_eq!(q.facets, 64);
    }

    #[test]
    fn box_corners_have_half_the_shortest_side_and_the_product_volume() {
        let half = [0.5, 1.0, 2.0, 1.0, 0.25, 1.5];
        let points: Vec<Wrench> = (0..64)
            .map(|bits: usize| {
                Wrench::from_fn(|i, _| if bits & (1 << i) != 0 { half[i] } else { -half[i] })
            })
            .collect();
        let q = hull_quality(&points).unwrap();
        assert!((q.epsilon - 0.25).abs() < 1e-12);
        let volume: f64 = half.iter().map(|h| 2.0 * h).product();
        assert!((q.volume / volume - 1.0).abs() < 1e-12);
    }

    #[test]
    fn flat_or_too_few_points_are_an_error_not_a_panic() {
        assert!(hull_quality(&[Wrench::zeros(); 3]).is_err());
        let flat: Vec<Wrench> = (0..20)
            .map(|i| Wrench::new(i as f64, (i * i) as f64, 1.0, 0.0, 0.0, (i % 3) as f64))
            .collect();
        assert!(hull_quality(&flat).is_err());
    }
}
