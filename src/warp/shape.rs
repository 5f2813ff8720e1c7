//! The patch-shape distance of eq. 5: the mean displacement of the optimal injective assignment
//! of the smaller point set into the larger (a rectangular linear assignment problem, solved by
//! [`Assignment`]), and its cheap lower bound, the mean nearest-neighbour distance.
//!
//! Both read the same pairwise distances, computed by one expression and summed in row order, so
//! the bound never exceeds the distance even in floating point: pruning by it is exact.

use nalgebra::{Point3, Vector3};

use super::assignment::Assignment;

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
        for p in points {
            self.xs.push(p.x);
            self.ys.push(p.y);
            self.zs.push(p.z);
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.xs.len()
    }

    /// True when the patch has no point.
    pub fn is_empty(&self) -> bool {
        self.xs.is_empty()
    }

    fn point(&self, i: usize) -> [f64; 3] {
        [self.xs[i], self.ys[i], self.zs[i]]
    }
}

/// The smallest squared distance from `p` to `to`, in four lanes, which the compiler turns into
/// vector instructions. `dx * dx + dy * dy + dz * dz` here and in the cost matrix of
/// [`ShapeDistance::distance`]: the same expression, so the same values.
fn nearest_squared(p: [f64; 3], to: &Patch) -> f64 {
    let whole = to.len() - to.len() % 4;
    let mut lanes = [f64::INFINITY; 4];
    let points = to.xs[..whole]
        .chunks_exact(4)
        .zip(to.ys[..whole].chunks_exact(4))
        .zip(to.zs[..whole].chunks_exact(4));
    for ((x, y), z) in points {
        for k in 0..4 {
            let (dx, dy, dz) = (p[0] - x[k], p[1] - y[k], p[2] - z[k]);
            let d = dx * dx + dy * dy + dz * dz;
            lanes[k] = if d < lanes[k] { d } else { lanes[k] };
        }
    }
    let mut nearest = lanes[0].min(lanes[1]).min(lanes[2].min(lanes[3]));
    for j in whole..to.len() {
        let (dx, dy, dz) = (p[0] - to.xs[j], p[1] - to.ys[j], p[2] - to.zs[j]);
        let d = dx * dx + dy * dy + dz * dz;
        nearest = if d < nearest { d } else { nearest };
    }
    nearest
}

/// The smallest value of `values` (infinity when empty), in four lanes.
fn smallest(values: &[f64]) -> f64 {
    let mut lanes = [f64::INFINITY; 4];
    let chunks = values.chunks_exact(4);
    let tail = chunks.remainder();
    for chunk in chunks {
        for k in 0..4 {
            lanes[k] = if chunk[k] < lanes[k] { chunk[k] } else { lanes[k] };
        }
    }
    tail.iter().fold(lanes[0].min(lanes[1]).min(lanes[2].min(lanes[3])), |a, &b| a.min(b))
}

/// Reusable buffers for [`ShapeDistance::lower_bound`] and [`ShapeDistance::distance`].
#[derive(Debug, Clone, Default)]
pub struct ShapeDistance {
    costs: Vec<f64>,
    row_minima: Vec<f64>,
    column_minima: Vec<f64>,
    solver: Assignment,
}

impl ShapeDistance {
    /// A workspace with no buffers yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// A lower bound of [`ShapeDistance::distance`] (m): the mean, over the smaller set, of each
    /// point's distance to its nearest point of the larger (each assigned distance is at least
    /// that). 0 when either set is empty. With `cutoff` (m), stops once the bound is proven
    /// above it. Returns the bound (partial when stopped, still a lower bound) and whether it
    /// is complete.
    pub fn lower_bound(&mut self, a: &Patch, b: &Patch, cutoff: Option<f64>) -> (f64, bool) {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        let n = rows.len();
        if n == 0 {
            return (0.0, true);
        }
        let limit = cutoff.map_or(f64::INFINITY, |c| c * n as f64);
        let mut sum = 0.0;
        // From the last row down, as the assignment sums (so the bound never exceeds it), and
        // patches list their points nearest first: the large terms of the rim come first.
        for i in (0..n).rev() {
            sum += nearest_squared(rows.point(i), cols).sqrt();
            // The terms still to come are non-negative.
            if sum > limit {
                return (sum / n as f64, false);
            }
        }
        (sum / n as f64, true)
    }

    /// Delta of eq. 5 between two point sets (m): the mean distance of the optimal assignment of
    /// the smaller set into the larger. With `cutoff` (m), returns `None` as soon as Delta is
    /// proven greater. 0 when either set is empty.
    pub fn distance(&mut self, a: &Patch, b: &Patch, cutoff: Option<f64>) -> Option<f64> {
        let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
        let (n, m) = (rows.len(), cols.len());
        if n == 0 {
            return Some(0.0);
        }
        self.costs.clear();
        self.costs.resize(n * m, 0.0);
        self.row_minima.clear();
        for (i, row) in self.costs.chunks_exact_mut(m).enumerate() {
            // Squared distances, their minimum, then the roots: three loops that vectorise.
            let p = rows.point(i);
            let points = cols.xs.iter().zip(&cols.ys).zip(&cols.zs);
            for (cost, ((x, y), z)) in row.iter_mut().zip(points) {
                let (dx, dy, dz) = (p[0] - x, p[1] - y, p[2] - z);
                *cost = dx * dx + dy * dy + dz * dz;
            }
            self.row_minima.push(smallest(row).sqrt());
            row.iter_mut().for_each(|c| *c = c.sqrt());
        }
        let cutoff = cutoff.map(|c| c * n as f64);
        if let Some(cutoff) = cutoff
            && self.reduced_bound(n, m) > cutoff
        {
            return None;
        }
        let sum = self.solver.solve(&self.costs, n, m, &self.row_minima, cutoff)?;
        Some(sum / n as f64)
    }

    /// A lower bound of the optimal assignment's cost sum from the cost matrix: each row's
    /// minimum u_i, plus the n smallest column minima of the reduced costs c_ij - u_i (the
    /// assigned columns are distinct, and each adds at least its reduced minimum). Shaved by a
    /// relative 1e-10, since it is summed in another order than the optimum.
    fn reduced_bound(&mut self, n: usize, m: usize) -> f64 {
        self.column_minima.clear();
        self.column_minima.resize(m, f64::INFINITY);
        for (row, &u) in self.costs.chunks_exact(m).zip(&self.row_minima) {
            for (minimum, &c) in self.column_minima.iter_mut().zip(row) {
                let reduced = c - u;
                *minimum = if reduced < *minimum { reduced } else { *minimum };
            }
        }
        let smallest = if n < m {
            self.column_minima.select_nth_unstable_by(n - 1, f64::total_cmp);
            &self.column_minima[..n]
        } else {
            &self.column_minima[..]
        };
        let rows: f64 = self.row_minima.iter().sum();
        (rows + smallest.iter().map(|r| r.max(0.0)).sum::<f64>()) * (1.0 - 1e-10)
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
    fn patch_distances_equal_exhaustive_search_and_bound_it_from_below() {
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
            assert!(shapes.lower_bound(&pa, &pb, None).0 <= found);
            assert_eq!(shapes.distance(&pa, &pb, Some(found)), Some(found));
            assert_eq!(shapes.distance(&pa, &pb, Some(found * 0.5)).is_none(), found > 0.0);
        }
    }
}
