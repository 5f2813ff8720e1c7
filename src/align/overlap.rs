//! The overlap score of eq. 1.

use nalgebra::Isometry3;

use crate::geometry::{Surflet, SurfletCloud};

/// The overlap of eq. 1, normalised by the number of source surflets: the mean over `source` of
/// `1 / (1 + 10 |A(p) - nn_T(A(p))|)`, with the distance in metres and `nn_T` the target surflet
/// nearest under the surflet distance of eq. 2 (exact). 1 for a perfect fit, towards 0 for none.
/// Multiply by `source.len()` for the paper's unnormalised sum.
pub fn overlap(source: &[Surflet], target: &SurfletCloud, transform: &Isometry3<f64>) -> f64 {
    overlap_above(source, target, transform, f64::NEG_INFINITY).unwrap_or(0.0)
}

/// [`overlap`], or `None` as soon as it is certain to be below `threshold`: each source surflet
/// adds at most 1, so once the sum so far plus the number of surflets left cannot reach
/// `threshold * n`, the rest is skipped. Exact whenever it returns a value.
pub(super) fn overlap_above(
    source: &[Surflet],
    target: &SurfletCloud,
    transform: &Isometry3<f64>,
    threshold: f64,
) -> Option<f64> {
    if source.is_empty() || target.is_empty() {
        return Some(0.0);
    }
    let n = source.len() as f64;
    let mut sum = 0.0;
    for (k, s) in source.iter().enumerate() {
        let moved = Surflet::new(transform * s.point, transform.rotation * s.normal);
        let nearest = target.nearest_surflet(&moved).expect("the target is not empty");
        let gap = (target.surflets()[nearest.index].point - moved.point).norm();
        sum += 1.0 / (1.0 + 10.0 * gap);
        if sum + (n - k as f64 - 1.0) < threshold * n {
            return None;
        }
    }
    Some(sum / n)
}
