//! Ferrari-Canny epsilon without the whole hull: only the facets near the origin decide it.

use nalgebra::Matrix6;
use qhull::Qh;

use super::wrench::Wrench;
use crate::error::{Error, Result};

/// Relative gap between the upper and lower bound at which [`epsilon()`] stops.
const EPSILON_RELATIVE_GAP: f64 = 1e-10;

/// qhull options for the subset hulls.
const SUBSET_OPTIONS: &str = "QJ";

/// How many of the subset hull's nearest facets have their support wrench added per round. All
/// of those nearer than the upper bound (as this did before) made larger hulls: on the default
/// manifest's force-closure candidates 2.1 ms per epsilon, against 1.4 ms with 4 (1.6 with 1,
/// 1.7 with 16), each round's hull costing more than the rounds saved.
const GROWTH: usize = 4;

/// The Ferrari-Canny epsilon of the hull of `wrenches` without building the whole hull, or
/// qhull's message when even a subset hull cannot be built. Equal to
/// [`hull_quality`](super::hull_quality)`.epsilon` up to rounding; much faster for large wrench sets, whose hulls have
/// tens of thousands of facets while only those near the origin decide epsilon.
///
/// It grows a subset `S` of the wrenches. The hull of `S` lies inside the full hull, so its
/// smallest facet distance `lower` bounds epsilon from below; for every facet normal `u` of that
/// hull, the full hull's support value `max_i u . w_i` bounds epsilon from above (`upper`, the
/// smallest). While `upper - lower` is not negligible, the four facets of `hull(S)` nearest the
/// origin, of those nearer than `upper`, get their support wrenches added to `S`. The nearest
/// facet's support is in `S` only when that facet is one of the full hull's, and then `upper ==
/// lower` (up to the joggle), so every round that goes on adds a wrench, and the loop ends at
/// the latest when `S` holds every wrench. Subset hulls are built with
/// qhull's joggle (`QJ`, which never merges facets and is several times faster here); the result
/// is then made exact by recomputing the final facets' hyperplanes from the original wrenches.
pub fn epsilon(wrenches: &[Wrench]) -> Result<f64> {
    epsilon_of(wrenches)
}

fn epsilon_of(wrenches: &[Wrench]) -> Result<f64> {
    if wrenches.len() < 7 {
        return Err(Error::hull(format!(
            "{} wrenches cannot span a 6-D hull (7 needed)",
            wrenches.len()
        )));
    }
    let support = |u: &[f64]| {
        let mut best = (f64::NEG_INFINITY, 0);
        for (i, w) in wrenches.iter().enumerate() {
            let v = (0..6).map(|k| u[k] * w[k]).sum::<f64>();
            if v > best.0 {
                best = (v, i);
            }
        }
        best
    };
    let mut in_subset = vec![false; wrenches.len()];
    let mut subset = Vec::new();
    let mut add = |i: usize, subset: &mut Vec<usize>| {
        if !in_subset[i] {
            in_subset[i] = true;
            subset.push(i);
        }
    };
    // Start from the supports along the 12 axis directions; more directions while flat.
    for k in 0..6 {
        for sign in [1.0, -1.0] {
            let mut u = [0.0; 6];
            u[k] = sign;
            add(support(&u).1, &mut subset);
        }
    }
    let mut directions = 0u64;
    loop {
        let hull = subset_hull(wrenches, &subset);
        let qh = match hull {
            Ok(qh) => qh,
            // A flat subset: add supports along further (quasi-random, fixed) directions.
            Err(_) if subset.len() < wrenches.len() && directions < 4096 => {
                for _ in 0..8 {
                    directions += 1;
                    add(support(&halton_direction(directions)).1, &mut subset);
                }
                continue;
            }
            Err(message) => return Err(message),
        };
        let (mut lower, mut upper) = (f64::INFINITY, f64::INFINITY);
        let mut candidates = Vec::new();
        for facet in qh.facets() {
            let normal = facet
                .normal()
                .ok_or_else(|| Error::hull("qhull returned a facet without a normal"))?;
            let distance = -facet.offset();
            let (value, index) = support(normal);
            lower = lower.min(distance);
            upper = upper.min(value);
            candidates.push((distance, index));
        }
        let before = subset.len();
        if upper - lower > EPSILON_RELATIVE_GAP * upper.abs().max(1e-300) {
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
            for &(_, index) in candidates.iter().take_while(|c| c.0 < upper).take(GROWTH) {
                add(index, &mut subset);
            }
        }
        if subset.len() == before {
            return Ok(polish(wrenches, &subset, &qh, &support).max(0.0));
        }
    }
}

/// The exact support value along each facet of the (joggled) subset hull, with the facet's
/// hyperplane recomputed through its six unjoggled vertices; the smallest is epsilon. Every
/// value bounds epsilon from above, and the full hull's nearest facet is among the subset
/// hull's facets once the subset has converged, so the minimum is epsilon itself.
fn polish(
    wrenches: &[Wrench],
    subset: &[usize],
    qh: &Qh,
    support: &impl Fn(&[f64]) -> (f64, usize),
) -> f64 {
    let mut best = f64::INFINITY;
    for facet in qh.facets() {
        let joggled = facet.normal().map_or(f64::INFINITY, |n| support(n).0);
        let exact = facet.vertices().and_then(|vertices| {
            let mut rows = Matrix6::zeros();
            let mut count = 0;
            for (k, vertex) in vertices.iter().enumerate().take(6) {
                let point = wrenches[subset[vertex.index(qh)?]];
                rows.set_row(k, &point.transpose());
                count += 1;
            }
            // The hyperplane n . x = 1 through the six vertices (it misses the origin, which
            // is inside); its unit normal is n / |n|.
            let n = (count == 6).then(|| rows.lu().solve(&Wrench::repeat(1.0))).flatten()?;
            let unit = n.normalize();
            unit.iter().all(|c| c.is_finite()).then(|| support(unit.as_slice()).0)
        });
        best = best.min(exact.unwrap_or(joggled));
    }
    best
}

/// A fixed direction in R^6 from the Halton sequence (bases 2, 3, 5, 7, 11, 13), centred.
fn halton_direction(index: u64) -> [f64; 6] {
    let mut u = [0.0; 6];
    for (k, base) in [2u64, 3, 5, 7, 11, 13].into_iter().enumerate() {
        let (mut i, mut f, mut value) = (index, 1.0, 0.0);
        while i > 0 {
            f /= base as f64;
            value += f * (i % base) as f64;
            i /= base;
        }
        u[k] = 2.0 * value - 1.0;
    }
    u
}

fn subset_hull(wrenches: &[Wrench], subset: &[usize]) -> Result<Qh<'static>> {
    Qh::builder()
        .qhull_args([SUBSET_OPTIONS])
        .map_err(Error::hull)?
        .compute(true)
        .build_from_iter(subset.iter().map(|&i| wrenches[i].iter().copied().collect::<Vec<_>>()))
        .map_err(Error::hull)
}
