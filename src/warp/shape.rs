//! The patch-shape distance of eq. 5: the mean displacement of the optimal injective assignment
//! of the smaller point set into the larger (a rectangular linear assignment problem, solved by
//! [`Assignment`]), in double precision. Its cheap lower bound, which prunes candidates before
//! any assignment, is in `bound.rs`.

use std::ops::{Add, Mul, Range, Sub};

use nalgebra::{Matrix3, Point3, Vector3};

use super::assignment::{Assignment, CostRows, Nearest};
use super::simd::{LANES, widest_method};

/// A point set stored by coordinate, for the distance kernels (m).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Patch {
    xs: Vec<f64>,
    ys: Vec<f64>,
    zs: Vec<f64>,
}

impl Patch {
    /// An empty patch.
    pub fn new() -> Self {
        Self::default()
    }

    /// The patch of `points`.
    pub fn from_points<'a>(points: impl IntoIterator<Item = &'a Point3<f64>>) -> Self {
        let mut patch = Self::new();
        patch.extend(points.into_iter().map(|p| p.coords));
        patch
    }

    /// Removes every point.
    pub fn clear(&mut self) {
        self.xs.clear();
        self.ys.clear();
        self.zs.clear();
    }

    /// Appends points given as coordinate vectors.
    pub fn extend(&mut self, points: impl IntoIterator<Item = Vector3<f64>>) {
        let points = points.into_iter();
        let (expected, _) = points.size_hint();
        for coordinate in [&mut self.xs, &mut self.ys, &mut self.zs] {
            coordinate.reserve(expected);
        }
        for p in points {
            self.xs.push(p.x);
            self.ys.push(p.y);
            self.zs.push(p.z);
        }
    }

    /// Makes this patch `source` with every point multiplied by `rotation`, bit for bit as
    /// nalgebra's `rotation * point` (each coordinate summed in column order), a coordinate
    /// array at a time so that it vectorises.
    pub fn rotate_from(&mut self, source: &Patch, rotation: &Matrix3<f64>) {
        for (out, r) in [&mut self.xs, &mut self.ys, &mut self.zs].into_iter().zip(0..3) {
            out.clear();
            out.extend(source.rotated(rotation, r));
        }
    }

    /// Coordinate `r` (0, 1, 2: x, y, z) of every point multiplied by `rotation`: the sum of
    /// three products in column order, as nalgebra's `rotation * point` computes it.
    #[inline(always)]
    pub(super) fn rotated(
        &self,
        rotation: &Matrix3<f64>,
        r: usize,
    ) -> impl Iterator<Item = f64> + '_ {
        let (a, b, c) = (rotation[(r, 0)], rotation[(r, 1)], rotation[(r, 2)]);
        let n = self.len();
        self.xs[..n]
            .iter()
            .zip(&self.ys[..n])
            .zip(&self.zs[..n])
            .map(move |((&x, &y), &z)| a * x + b * y + c * z)
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.xs.len()
    }

    /// True when the patch has no point.
    pub fn is_empty(&self) -> bool {
        self.xs.is_empty()
    }

    /// The x, y and z coordinates of every point (m).
    pub(super) fn coordinates(&self) -> [&[f64]; 3] {
        [&self.xs, &self.ys, &self.zs]
    }

    fn point(&self, i: usize) -> [f64; 3] {
        [self.xs[i], self.ys[i], self.zs[i]]
    }
}

/// A coordinate type the nearest-point kernel runs in: `f64` for Delta and its assignment,
/// `f32` for the pruning bound of `bound.rs`.
pub(super) trait Coordinate:
    Copy + PartialOrd + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self>
{
    /// Positive infinity.
    const INFINITY: Self;
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// A column index counted in this type (exact up to the width of its significand), as an
    /// index.
    fn index(self) -> usize;
}

impl Coordinate for f64 {
    const INFINITY: Self = f64::INFINITY;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn index(self) -> usize {
        self as usize
    }
}

impl Coordinate for f32 {
    const INFINITY: Self = f32::INFINITY;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn index(self) -> usize {
        self as usize
    }
}

/// The smallest squared distance from each point `rows[block]` (at most `L` of them; x, y and z
/// coordinates) to the points `to`, the index of the first point at it, and the second smallest
/// (over every point but that one; equal to the smallest on a tie), one row per lane so that it
/// vectorises. `dx * dx + dy * dy + dz * dz` here and in the cost matrix of
/// [`ShapeDistance::distance`]: the same expression, so the same values.
#[inline(always)]
pub(super) fn two_nearest_squared_block<T: Coordinate, const L: usize>(
    rows: [&[T]; 3],
    block: Range<usize>,
    to: [&[T]; 3],
) -> impl DoubleEndedIterator<Item = (T, usize, T)> + ExactSizeIterator {
    let width = block.len();
    // Unused lanes repeat the block's first row.
    let lanes = |values: &[T]| {
        let mut lanes = [values[block.start]; L];
        lanes[..width].copy_from_slice(&values[block.clone()]);
        lanes
    };
    let [px, py, pz] = rows.map(lanes);
    let mut nearest = [T::INFINITY; L];
    let mut second = [T::INFINITY; L];
    let mut at = [T::ZERO; L];
    let mut column = T::ZERO;
    let [xs, ys, zs] = to;
    for ((&x, &y), &z) in xs.iter().zip(ys).zip(zs) {
        for k in 0..L {
            let (dx, dy, dz) = (px[k] - x, py[k] - y, pz[k] - z);
            let d = dx * dx + dy * dy + dz * dz;
            // The second smallest is the smallest of the old second and the larger of the old
            // smallest and d (in this form, minima and maxima, it vectorises best).
            let larger = if d > nearest[k] { d } else { nearest[k] };
            second[k] = if larger < second[k] { larger } else { second[k] };
            at[k] = if d < nearest[k] { column } else { at[k] };
            nearest[k] = if d < nearest[k] { d } else { nearest[k] };
        }
        column = column + T::ONE;
    }
    (0..width).map(move |k| (nearest[k], at[k].index(), second[k]))
}

/// Reusable buffers for [`ShapeDistance::distance`].
#[derive(Debug, Clone, Default)]
pub struct ShapeDistance {
    costs: Vec<f64>,
    nearest: Vec<Nearest>,
    computed: Vec<bool>,
    solver: Assignment,
}

impl ShapeDistance {
    /// A workspace with no buffers yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Each point of `rows` (the smaller set)'s nearest point of `cols`, its distance and the
    /// second nearest distance (m), into `self.nearest`: the assignment starts from them. From
    /// the same expression as the cost matrix's entries, so the same values.
    #[inline(always)]
    fn nearest_kernel(&mut self, rows: &Patch, cols: &Patch) {
        let n = rows.len();
        self.nearest.clear();
        self.nearest.resize(n, Nearest { cost: 0.0, column: 0, second: 0.0 });
        let mut end = n;
        while end > 0 {
            let start = end.saturating_sub(LANES);
            let block = two_nearest_squared_block::<f64, LANES>(
                rows.coordinates(),
                start..end,
                cols.coordinates(),
            );
            for (k, (nearest, column, second)) in block.enumerate() {
                self.nearest[start + k] =
                    Nearest { cost: nearest.sqrt(), column, second: second.sqrt() };
            }
            end = start;
        }
    }

    /// Each point of the smaller set's nearest point of the larger and its distance (m), as
    /// the last [`ShapeDistance::distance`] found them.
    #[cfg(test)]
    fn nearest(&self) -> &[Nearest] {
        &self.nearest
    }

    widest_method! {
        /// Delta of eq. 5 between two point sets (m): the mean distance of the optimal assignment of
        /// the smaller set into the larger. With `cutoff` (m), returns `None` as soon as Delta is
        /// proven greater. 0 when either set is empty.
        pub fn distance(&mut ShapeDistance, a: &Patch, b: &Patch, cutoff: Option<f64>) -> Option<f64>
            => distance_kernel
    }

    #[inline(always)]
    fn distance_kernel(&mut self, a: &Patch, b: &Patch, cutoff: Option<f64>) -> Option<f64> {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        let (n, m) = (rows.len(), cols.len());
        // The nearest points first: the assignment starts from them.
        self.nearest_kernel(rows, cols);
        if n == 0 {
            return Some(0.0);
        }
        // The rows of costs are computed as the assignment reads them (a solve stopped by its
        // cut-off leaves many unread), into a buffer that is only ever grown.
        if self.costs.len() < n * m {
            self.costs.resize(n * m, 0.0);
        }
        self.computed.clear();
        self.computed.resize(n, false);
        let mut costs =
            ComputedOnRead { rows, cols, costs: &mut self.costs, computed: &mut self.computed };
        let cutoff = cutoff.map(|c| c * n as f64);
        let sum = self.solver.solve_kernel(&mut costs, n, m, &self.nearest, cutoff)?;
        Some(sum / n as f64)
    }
}

/// The distances between two point sets, each row computed when the assignment first reads it.
struct ComputedOnRead<'a> {
    rows: &'a Patch,
    cols: &'a Patch,
    costs: &'a mut [f64],
    computed: &'a mut [bool],
}

impl CostRows for ComputedOnRead<'_> {
    #[inline(always)]
    fn row(&mut self, i: usize) -> &[f64] {
        let m = self.cols.len();
        let row = &mut self.costs[i * m..(i + 1) * m];
        if !self.computed[i] {
            let p = self.rows.point(i);
            let points = self.cols.xs.iter().zip(&self.cols.ys).zip(&self.cols.zs);
            for (cost, ((x, y), z)) in row.iter_mut().zip(points) {
                let (dx, dy, dz) = (p[0] - x, p[1] - y, p[2] - z);
                *cost = (dx * dx + dy * dy + dz * dz).sqrt();
            }
            self.computed[i] = true;
        }
        row
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};

    use super::*;

    /// The best injective assignment by trying every one (for tiny sets).
    fn brute_force(a: &[Point3<f64>], b: &[Point3<f64>]) -> f64 {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        fn best(rows: &[Point3<f64>], cols: &[Point3<f64>], used: &mut Vec<bool>) -> f64 {
            let Some((p, rest)) = rows.split_first() else { return 0.0 };
            let mut min = f64::INFINITY;
            for j in 0..cols.len() {
                if !used[j] {
                    used[j] = true;
                    min = min.min((p - cols[j]).norm() + best(rest, cols, used));
                    used[j] = false;
                }
            }
            min
        }
        best(rows, cols, &mut vec![false; cols.len()]) / rows.len() as f64
    }

    #[test]
    fn patch_distances_equal_exhaustive_search() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut shapes = ShapeDistance::new();
        for _ in 0..200 {
            let (n, m) = (rng.random_range(1..6), rng.random_range(1..7));
            let point = |rng: &mut rand_chacha::ChaCha8Rng| {
                Point3::new(rng.random(), rng.random(), rng.random())
            };
            let a: Vec<_> = (0..n).map(|_| point(&mut rng)).collect();
            let b: Vec<_> = (0..m).map(|_| point(&mut rng)).collect();
            let (pa, pb) = (Patch::from_points(&a), Patch::from_points(&b));
            let exact = brute_force(&a, &b);
            let found = shapes.distance(&pa, &pb, None).unwrap();
            assert!((found - exact).abs() < 1e-12, "{n}x{m}: {found} vs {exact}");
            assert_eq!(shapes.distance(&pa, &pb, Some(found)), Some(found));
            assert_eq!(shapes.distance(&pa, &pb, Some(found * 0.5)).is_none(), found > 0.0);
        }
    }

    #[test]
    fn an_empty_patch_keeps_no_nearest_points_from_an_earlier_distance() {
        let points = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0)];
        let (full, empty) = (Patch::from_points(&points), Patch::new());
        let mut shapes = ShapeDistance::new();
        assert_eq!(shapes.distance(&full, &full, None), Some(0.0));
        assert_eq!(shapes.nearest().len(), 2);
        assert_eq!(shapes.distance(&empty, &full, None), Some(0.0));
        assert!(shapes.nearest().is_empty());
    }

    #[test]
    fn a_rotated_patch_equals_nalgebras_rotation_of_each_point_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        let mut rotated = Patch::new();
        for _ in 0..50 {
            let points: Vec<Point3<f64>> = (0..rng.random_range(0..40))
                .map(|_| Point3::new(rng.random(), rng.random(), rng.random()) * 0.02)
                .collect();
            let axis = nalgebra::UnitVector3::new_normalize(Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(0.1..1.0),
            ));
            let rotation = nalgebra::Rotation3::from_axis_angle(&axis, rng.random_range(-3.0..3.0));
            rotated.rotate_from(&Patch::from_points(&points), rotation.matrix());
            let expected =
                Patch::from_points(&points.iter().map(|p| rotation * p).collect::<Vec<_>>());
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&rotated.xs), bits(&expected.xs));
            assert_eq!(bits(&rotated.ys), bits(&expected.ys));
            assert_eq!(bits(&rotated.zs), bits(&expected.zs));
        }
    }

    #[test]
    fn the_avx512_copy_gives_the_baseline_values_bit_for_bit() {
        // `distance` runs the AVX-512 copy where the CPU has it; the kernel called directly
        // here is compiled for the baseline. (Without AVX-512 both are the baseline and this
        // checks nothing more.)
        eprintln!("AVX-512 copy in use: {}", super::super::simd::has_avx512());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let (mut wide, mut base) = (ShapeDistance::new(), ShapeDistance::new());
        let bits = |v: Option<f64>| v.map(f64::to_bits);
        for _ in 0..60 {
            // Patch-like sets of different densities: points on a bumpy disc of radius 13 mm.
            let disc = |rng: &mut rand_chacha::ChaCha8Rng| {
                let len = rng.random_range(1..130);
                let points: Vec<Point3<f64>> = (0..len)
                    .map(|_| {
                        let (x, y): (f64, f64) =
                            (rng.random_range(-0.013..0.013), rng.random_range(-0.013..0.013));
                        Point3::new(x, y, 0.002 * (x * 300.0).sin() + rng.random_range(0.0..1e-4))
                    })
                    .collect();
                Patch::from_points(&points)
            };
            let (a, b) = (disc(&mut rng), disc(&mut rng));
            let exact = wide.distance(&a, &b, None);
            assert_eq!(bits(exact), bits(base.distance_kernel(&a, &b, None)));
            assert_eq!(wide.nearest(), base.nearest());
            let cutoff = exact.map(|e| e * rng.random_range(0.9..1.1));
            assert_eq!(
                bits(wide.distance(&a, &b, cutoff)),
                bits(base.distance_kernel(&a, &b, cutoff))
            );
        }
    }
}
