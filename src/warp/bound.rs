//! The nearest-neighbour lower bound of Delta (eq. 5) in single precision: the test that prunes
//! most of the warp's candidates before any assignment.
//!
//! Single precision holds twice the lanes of double precision in a vector register, so the
//! kernel, the largest part of a warp, takes about half the time. Its rounding is bounded, and
//! every distance it computes is lowered by a margin that covers it: the rounding of the
//! single-precision copies of the points (at most 2^-24 of each coordinate) and of the
//! arithmetic (five roundings of 2^-24 in a squared distance). The margin is a relative 1e-6 of
//! the distance plus 1e-7 of the two points' largest distances from the origin (patches are
//! centred on their surflets, so about a nanometre), far below the micrometres that separate
//! candidates. So the bound stays below the double-precision Delta, and pruning by it stays
//! exact. The assignment itself, and the nearest points it starts from, are computed in double
//! precision (`shape.rs`).

use nalgebra::Matrix3;

use super::shape::{Patch, two_nearest_squared_block};
use super::simd::widest_method;

/// Single-precision lanes in one AVX-512 register: the rows of the nearest-point kernel
/// (`shape.rs`) computed at once.
const LANES: usize = 16;

/// The relative part of the margin: above the 2.5 x 2^-24 of a square root of five roundings.
const RELATIVE_MARGIN: f64 = 1e-6;

/// The part of the margin per metre of the points' largest distance from the origin: above the
/// 2^-24 rounding of each coordinate.
const REACH_MARGIN: f64 = 1e-7;

/// The absolute part of the margin (m): above the error of squared distances that fall below
/// single precision's normal range.
const ABSOLUTE_MARGIN: f64 = 1e-20;

/// A patch's points in single precision (m), with the largest distance of the double-precision
/// points from the origin.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Patch32 {
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    reach: f64,
}

impl Patch32 {
    /// An empty patch.
    pub fn new() -> Self {
        Self::default()
    }

    /// The single-precision copy of `patch`.
    pub fn from_patch(patch: &Patch) -> Self {
        let mut copy = Self::new();
        copy.copy_from(patch);
        copy
    }

    /// Makes this patch the single-precision copy of `patch`, reusing its buffers.
    pub fn copy_from(&mut self, patch: &Patch) {
        let [xs, ys, zs] = patch.coordinates();
        let mut reach = 0.0f64;
        for (out, from) in [(&mut self.xs, xs), (&mut self.ys, ys), (&mut self.zs, zs)] {
            out.clear();
            out.extend(from.iter().map(|&x| x as f32));
        }
        for ((x, y), z) in xs.iter().zip(ys).zip(zs) {
            reach = reach.max(x * x + y * y + z * z);
        }
        // The square root of a sum of three squares can round below the norm: a part in 1e15
        // more keeps it above.
        self.reach = reach.sqrt() * (1.0 + 1e-15);
    }

    /// Makes this patch the single-precision copy of `source` with every point multiplied by
    /// `rotation`: the double-precision products of [`Patch::rotate_from`], rounded, in one
    /// pass. `rotation` must be a rotation: the points' largest distance from the origin is
    /// taken as `source`'s, `source_reach`, and a part in 1e12 more (far above the rounding of
    /// the products and of a matrix made from a unit quaternion).
    pub fn rotate_from(&mut self, source: &Patch, rotation: &Matrix3<f64>, source_reach: f64) {
        for (out, r) in [&mut self.xs, &mut self.ys, &mut self.zs].into_iter().zip(0..3) {
            out.clear();
            out.extend(source.rotated(rotation, r).map(|x| x as f32));
        }
        self.reach = source_reach * (1.0 + 1e-12);
    }

    /// The largest distance of the double-precision points from the origin (m), rounded up.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.xs.len()
    }

    fn coordinates(&self) -> [&[f32]; 3] {
        [&self.xs, &self.ys, &self.zs]
    }

    /// True when the patch has no point.
    pub fn is_empty(&self) -> bool {
        self.xs.is_empty()
    }
}

/// The points of the smaller set whose nearest point of the larger is one point: the gaps
/// between their second nearest and nearest distances (m), summed, and the largest.
#[derive(Debug, Clone, Copy, Default)]
struct Claim {
    count: usize,
    gaps: f64,
    largest: f64,
}

impl Claim {
    fn add(&mut self, gap: f64) {
        self.count += 1;
        self.gaps += gap;
        self.largest = if gap > self.largest { gap } else { self.largest };
    }

    /// The least the claimants pay beyond their nearest distances: all but one go elsewhere.
    fn extra(&self) -> f64 {
        if self.count < 2 { 0.0 } else { self.gaps - self.largest }
    }
}

/// Reusable buffers for [`NearestBound::lower_bound`].
#[derive(Debug, Clone, Default)]
pub struct NearestBound {
    claims: Vec<Claim>,
}

impl NearestBound {
    /// A workspace with no buffers yet.
    pub fn new() -> Self {
        Self::default()
    }

    widest_method! {
        /// A lower bound of Delta between the sets `a` and `b` (m; see
        /// [`ShapeDistance::distance`](super::ShapeDistance::distance)). Each point of the
        /// smaller set is assigned at least its nearest distance into the larger, and of the
        /// points that share a nearest point at most one gets it: the others pay at least their
        /// second nearest distance, and the one with the largest such gap is left out of the
        /// count. 0 when either set is empty. With `cutoff` (m), stops once the bound is proven
        /// above it. Returns the bound (partial when stopped, still a lower bound) and whether it
        /// is not above the cut-off.
        pub fn lower_bound(&mut NearestBound, a: &Patch32, b: &Patch32, cutoff: Option<f64>) -> (f64, bool)
            => lower_bound_kernel
    }

    #[inline(always)]
    fn lower_bound_kernel(&mut self, a: &Patch32, b: &Patch32, cutoff: Option<f64>) -> (f64, bool) {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        let n = rows.len();
        if n == 0 {
            return (0.0, true);
        }
        let absolute = REACH_MARGIN * (rows.reach + cols.reach) + ABSOLUTE_MARGIN;
        // A distance computed in single precision, lowered below the double-precision one.
        let lower =
            |squared: f32| ((squared as f64).sqrt() * (1.0 - RELATIVE_MARGIN) - absolute).max(0.0);
        let limit = cutoff.map_or(f64::INFINITY, |c| c * n as f64);
        self.claims.clear();
        self.claims.resize(cols.len(), Claim::default());
        let mut sum = 0.0;
        // From the last row down: patches list their points nearest first, so the large terms
        // of the rim come first and a cut-off stops the sum early.
        let mut end = n;
        while end > 0 {
            let start = end.saturating_sub(LANES);
            let block = two_nearest_squared_block::<f32, LANES>(
                rows.coordinates(),
                start..end,
                cols.coordinates(),
            );
            for (nearest, column, second) in block.rev() {
                let nearest = lower(nearest);
                sum += nearest;
                // The terms still to come are non-negative.
                if sum > limit {
                    return (sum / n as f64, false);
                }
                self.claims[column].add(lower(second) - nearest);
            }
            end = start;
        }
        // A dual solution of the assignment: each row's second nearest distance, and minus the
        // largest claimant's gap for each column. Its value bounds the optimum; rounding can
        // order the sums of different terms either way, and a relative 1e-12 (far beyond the
        // rounding of a few hundred terms) keeps it below.
        let extra: f64 = self.claims.iter().map(Claim::extra).sum();
        let bound = ((sum + extra) * (1.0 - 1e-12)).max(sum);
        (bound / n as f64, bound <= limit)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;
    use rand::{RngExt, SeedableRng};

    use super::*;
    use crate::warp::ShapeDistance;

    /// The same bound in double precision, written out plainly: each row's nearest and second
    /// nearest distances by scanning every column, and the shared-nearest-point part.
    fn reference_bound(a: &[Point3<f64>], b: &[Point3<f64>]) -> f64 {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        if rows.is_empty() {
            return 0.0;
        }
        let mut sum = 0.0;
        let mut claims: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
        for p in rows {
            let distances: Vec<f64> = cols.iter().map(|q| (p - q).norm()).collect();
            let (at, nearest) =
                distances.iter().copied().enumerate().min_by(|x, y| x.1.total_cmp(&y.1)).unwrap();
            let second = distances
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != at)
                .map(|(_, &d)| d)
                .fold(f64::INFINITY, f64::min);
            sum += nearest;
            claims[at].push(second - nearest);
        }
        let extra: f64 = claims
            .iter()
            .filter(|gaps| gaps.len() > 1)
            .map(|gaps| gaps.iter().sum::<f64>() - gaps.iter().copied().fold(0.0, f64::max))
            .sum();
        (sum + extra) / rows.len() as f64
    }

    fn patch32(points: &[Point3<f64>]) -> Patch32 {
        Patch32::from_patch(&Patch::from_points(points))
    }

    /// Patch-like point sets: a bumpy disc of radius 13 mm, with `len` points.
    fn disc(rng: &mut rand_chacha::ChaCha8Rng, len: usize) -> Vec<Point3<f64>> {
        (0..len)
            .map(|_| {
                let (x, y): (f64, f64) =
                    (rng.random_range(-0.013..0.013), rng.random_range(-0.013..0.013));
                Point3::new(x, y, 0.002 * (x * 300.0).sin() + rng.random_range(0.0..1e-4))
            })
            .collect()
    }

    #[test]
    fn the_bound_never_exceeds_delta_and_loses_under_a_part_in_a_hundred_thousand() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        let (mut bound, mut exact) = (NearestBound::new(), ShapeDistance::new());
        for case in 0..300 {
            let (n, m) = (rng.random_range(1..130), rng.random_range(1..130));
            let a = disc(&mut rng, n);
            // A third of the cases: b is a copy of a moved by up to a micrometre, so that
            // distances nearly tie and the bound is nearly Delta; some of them exactly a.
            let b = if case % 3 == 0 {
                let shift = if case % 2 == 0 { 0.0 } else { 1e-6 };
                a.iter().map(|p| p + nalgebra::Vector3::new(shift, -shift, shift)).collect()
            } else {
                disc(&mut rng, m)
            };
            let delta =
                exact.distance(&Patch::from_points(&a), &Patch::from_points(&b), None).unwrap();
            let reference = reference_bound(&a, &b);
            let (a32, b32) = (patch32(&a), patch32(&b));
            let (value, complete) = bound.lower_bound(&a32, &b32, None);
            assert!(complete);
            assert!(value <= delta, "case {case}: bound {value} above Delta {delta}");
            assert!(
                value >= reference * (1.0 - 1e-5) - 1e-8,
                "case {case}: bound {value} far below the double-precision one {reference}"
            );
            // With a cut-off: complete at or above the bound, stopped (and still a lower bound)
            // well below it.
            assert_eq!(bound.lower_bound(&a32, &b32, Some(value * (1.0 + 1e-12))), (value, true));
            let (partial, complete) = bound.lower_bound(&a32, &b32, Some(value * 0.5));
            assert!(partial <= value && complete == (value == 0.0), "case {case}");
        }
    }

    #[test]
    fn points_sharing_a_nearest_point_raise_the_bound_to_the_optimum_where_one_must_move() {
        // Both rows have their nearest column at x = 0 (0.1 away); one of them must take the
        // column at x = 1 (0.9 or 1.1 away): the optimum is (0.1 + 0.9) / 2 = 0.5, the nearest
        // distances alone give only 0.1.
        let rows = [Point3::new(0.1, 0.0, 0.0), Point3::new(-0.1, 0.0, 0.0)];
        let cols = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
        let delta = ShapeDistance::new()
            .distance(&Patch::from_points(&rows), &Patch::from_points(&cols), None)
            .unwrap();
        assert!((delta - 0.5).abs() < 1e-15, "Delta {delta}");
        let (rows, cols) = (patch32(&rows), patch32(&cols));
        let mut bound = NearestBound::new();
        let (value, complete) = bound.lower_bound(&rows, &cols, None);
        assert!(complete && value <= 0.5 && value > 0.5 - 1e-6, "bound {value}");
        // Proven above a cut-off between the nearest distances and the optimum.
        assert!(!bound.lower_bound(&rows, &cols, Some(0.3)).1);
    }

    #[test]
    fn identical_or_empty_sets_bound_at_zero_and_tiny_distances_stay_below() {
        let mut bound = NearestBound::new();
        let points = [Point3::new(0.0, 0.0, 0.0), Point3::new(0.01, 0.0, 0.0)];
        let same = patch32(&points);
        assert_eq!(bound.lower_bound(&same, &same, None), (0.0, true));
        assert_eq!(bound.lower_bound(&Patch32::new(), &same, None), (0.0, true));
        // Points 1e-25 m apart: their squared distance is below single precision's range.
        let apart = [Point3::new(1e-25, 0.0, 0.0), Point3::new(0.01, 1e-25, 0.0)];
        let (value, _) = bound.lower_bound(&same, &patch32(&apart), None);
        assert!(value <= 1e-25, "bound {value}");
    }

    #[test]
    fn a_rotated_copy_rounds_the_double_precision_rotation_and_keeps_its_reach_above() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(37);
        let mut rotated = Patch32::new();
        for _ in 0..50 {
            let n = rng.random_range(0..130);
            let source = Patch::from_points(&disc(&mut rng, n));
            let axis = nalgebra::UnitVector3::new_normalize(nalgebra::Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(0.1..1.0),
            ));
            let rotation = nalgebra::Rotation3::from_axis_angle(&axis, rng.random_range(-3.0..3.0));
            rotated.rotate_from(&source, rotation.matrix(), Patch32::from_patch(&source).reach());
            let mut expected = Patch::new();
            expected.rotate_from(&source, rotation.matrix());
            let expected = Patch32::from_patch(&expected);
            assert_eq!(
                (&rotated.xs, &rotated.ys, &rotated.zs),
                (&expected.xs, &expected.ys, &expected.zs)
            );
            assert!(rotated.reach() >= expected.reach());
        }
    }

    #[test]
    fn the_avx512_copy_gives_the_baseline_values_bit_for_bit() {
        // Pruning decisions, and so the work done, are the same on every machine.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let (mut wide, mut base) = (NearestBound::new(), NearestBound::new());
        for _ in 0..60 {
            let (n, m) = (rng.random_range(1..130), rng.random_range(1..130));
            let (a, b) = (patch32(&disc(&mut rng, n)), patch32(&disc(&mut rng, m)));
            let cutoff = Some(rng.random_range(0.0..0.004));
            for cutoff in [None, cutoff] {
                let (x, xd) = wide.lower_bound(&a, &b, cutoff);
                let (y, yd) = base.lower_bound_kernel(&a, &b, cutoff);
                assert_eq!((x.to_bits(), xd), (y.to_bits(), yd));
            }
        }
    }
}
