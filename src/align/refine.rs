//! Optional local refinement of an alignment by point-to-plane ICP.
//!
//! Not part of the paper's method (set `refine_iterations` to 0 for it exactly): a few
//! Gauss-Newton steps on the sum of squared point-to-plane distances between source surflets and
//! their Euclidean-nearest target surflets, ignoring pairs farther apart than three times the
//! median distance (and a reach of a few percent of the object) or whose normals differ by more
//! than 60 degrees. The reach keeps small features, such as a mug's handle that the pose is a
//! few degrees off, in the fit while the rest already lies flush.

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};

use crate::geometry::{Surflet, SurfletCloud};

/// Pairs whose normals are less aligned than this (cos 60 degrees) are ignored.
const NORMAL_AGREEMENT: f64 = 0.5;

/// Refines `transform` by `iterations` point-to-plane steps. Pairs farther apart than both three
/// times the median distance and `reach` (m) are ignored.
pub(super) fn refine(
    source: &[Surflet],
    target: &SurfletCloud,
    mut transform: Isometry3<f64>,
    iterations: usize,
    reach: f64,
) -> Isometry3<f64> {
    let mut pairs = Vec::with_capacity(source.len());
    for _ in 0..iterations {
        pairs.clear();
        for s in source {
            let p = transform * s.point;
            let n = transform.rotation * s.normal;
            let Some(nearest) = target.k_nearest(&p, 1).pop() else { continue };
            let t = &target.surflets()[nearest.index];
            if t.normal.dot(&n) >= NORMAL_AGREEMENT {
                pairs.push((p, t.point, t.normal.into_inner(), nearest.distance));
            }
        }
        if pairs.len() < 6 {
            break;
        }
        let mut distances: Vec<f64> = pairs.iter().map(|p| p.3).collect();
        distances.sort_by(f64::total_cmp);
        let cutoff = (3.0 * distances[distances.len() / 2]).max(reach);
        let (mut h, mut g) = (Matrix6::zeros(), Vector6::zeros());
        for &(p, q, n, d) in &pairs {
            if d > cutoff {
                continue;
            }
            // Residual n . (p + w x p + v - q), linearised in (w, v).
            let j = Vector6::new(
                p.coords.cross(&n).x,
                p.coords.cross(&n).y,
                p.coords.cross(&n).z,
                n.x,
                n.y,
                n.z,
            );
            let r = n.dot(&(p - q));
            h += j * j.transpose();
            g += j * r;
        }
        let Some(step) = h.lu().solve(&(-g)) else { break };
        let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(step[0], step[1], step[2]));
        let delta = Isometry3::from_parts(Translation3::new(step[3], step[4], step[5]), rotation);
        transform = delta * transform;
        if step.norm() < 1e-9 {
            break;
        }
    }
    transform
}
