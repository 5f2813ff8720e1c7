//! The rectangular linear assignment problem behind eq. 5, solved by shortest augmenting paths
//! (Crouse 2016, the algorithm of SciPy's `linear_sum_assignment`), with a reusable workspace and
//! an optional cut-off.
//!
//! The solve starts from a dual solution of the whole problem built from each row's two
//! smallest costs (the bound of `shape.rs`): every column goes to the row that would lose the
//! most by going elsewhere. The other rows are then added one at a time, from the last to the
//! first, by shortest augmenting paths that keep the duals feasible. The dual objective is a
//! lower bound of the optimum at every step, equal to the cost of the current matching plus the
//! second smallest cost of every row still to come, and it rises by each path's length; a solve
//! given a cut-off stops as soon as it exceeds the cut-off. (Patches list their points nearest
//! the centre first, so the costly rows of the rim come first and the bound rises early.)

use super::simd::{LANES, widest_method};

/// A cost matrix read row by row, so that rows can be computed when first read.
pub trait CostRows {
    /// The costs of row `i`, one per column: finite and non-negative.
    fn row(&mut self, i: usize) -> &[f64];
}

/// A row's smallest cost, its column, and the row's second smallest cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// The smallest cost of the row.
    pub cost: f64,
    /// A column where the row has it.
    pub column: usize,
    /// The smallest cost of the row over every other column (equal to `cost` on a tie);
    /// infinite or `cost` itself when the row has one column. Any value from `cost` up to it
    /// gives the same optimum; the larger, the earlier a cut-off can stop the solve.
    pub second: f64,
}

impl Nearest {
    /// The smallest cost of `row` (the first column at it) and the smallest of the others.
    ///
    /// # Panics
    /// If `row` is empty.
    fn of_row(row: &[f64]) -> Self {
        let (column, &cost) = row
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("rows <= cols, so a row has a column");
        let second = row
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != column)
            .fold(f64::INFINITY, |a, (_, &b)| a.min(b));
        Nearest { cost, column, second }
    }

    /// The row's dual to start from: its second smallest cost where that is finite.
    #[inline(always)]
    fn start_dual(&self) -> f64 {
        if self.second.is_finite() { self.second } else { self.cost }
    }
}

/// A dense row-major matrix as [`CostRows`].
struct Dense<'a> {
    costs: &'a [f64],
    cols: usize,
}

impl CostRows for Dense<'_> {
    #[inline(always)]
    fn row(&mut self, i: usize) -> &[f64] {
        &self.costs[i * self.cols..(i + 1) * self.cols]
    }
}

/// The smallest of `values` (infinity when empty), in [`LANES`] lanes so that it vectorises.
#[inline(always)]
fn smallest(values: &[f64]) -> f64 {
    let mut lanes = [f64::INFINITY; LANES];
    let chunks = values.chunks_exact(LANES);
    let tail = chunks.remainder();
    for chunk in chunks {
        for k in 0..LANES {
            lanes[k] = if chunk[k] < lanes[k] { chunk[k] } else { lanes[k] };
        }
    }
    lanes.iter().chain(tail).fold(f64::INFINITY, |a, &b| if b < a { b } else { a })
}

/// Marks an unassigned row or column.
const NONE: usize = usize::MAX;

/// Reusable buffers of [`Assignment::solve`]: one per thread, no allocation once warm.
#[derive(Debug, Default, Clone)]
pub struct Assignment {
    u: Vec<f64>,
    v: Vec<f64>,
    /// The tentative path length of each column not yet scanned; infinity once scanned.
    shortest: Vec<f64>,
    /// 0 for a column not yet scanned, infinity once scanned (so it is never relaxed again).
    closed: Vec<f64>,
    /// The path length of each scanned column, fixed when it was scanned.
    settled: Vec<f64>,
    /// The row each column's shortest path comes from.
    path: Vec<usize>,
    col_of_row: Vec<usize>,
    row_of_col: Vec<usize>,
    /// The columns scanned by the last path search, in order.
    scanned_cols: Vec<usize>,
    /// Rows not matched to their nearest column at the start, in the order they are added.
    pending: Vec<usize>,
    /// Entry `k`: the starting duals of the rows pending after the k-th, summed.
    pending_duals: Vec<f64>,
    /// The cost of the current matching, kept up to date along each augmenting path.
    matched_cost: f64,
}

impl Assignment {
    /// A workspace with no buffers yet.
    pub fn new() -> Self {
        Self::default()
    }

    widest_method! {
        /// The optimal assignment of every row of the `rows x cols` matrix `costs` (row-major,
        /// `rows <= cols`, finite, non-negative) to a distinct column, as the sum of its costs
        /// added from the last row to the first. With `cutoff`, returns `None` as soon as the
        /// optimum is proven greater than it.
        ///
        /// # Panics
        /// If `rows > cols` or `costs` does not hold `rows * cols` values.
        pub fn solve(
            &mut Assignment,
            costs: &[f64],
            rows: usize,
            cols: usize,
            cutoff: Option<f64>,
        ) -> Option<f64>
            => solve_dense
    }

    #[inline(always)]
    fn solve_dense(
        &mut self,
        costs: &[f64],
        rows: usize,
        cols: usize,
        cutoff: Option<f64>,
    ) -> Option<f64> {
        assert_eq!(costs.len(), rows * cols);
        let nearest: Vec<Nearest> =
            costs.chunks_exact(cols.max(1)).take(rows).map(Nearest::of_row).collect();
        self.solve_kernel(&mut Dense { costs, cols }, rows, cols, &nearest, cutoff)
    }

    /// [`Assignment::solve`] on costs read row by row, given each row's smallest cost, its
    /// column and its second smallest cost (`nearest`; the cost must equal the row's entry
    /// there, bit for bit, and `second` must not exceed any other entry of the row), as
    /// compiled for the caller, which inlines it into its own vectorised kernel.
    ///
    /// Each row's dual starts at its second smallest cost. Each column that is some rows'
    /// nearest starts matched to the one of them with the largest gap between second smallest
    /// and smallest cost (the last such row on a tie), with minus that gap as its dual: then
    /// every reduced cost is non-negative and the matched ones are zero, a dual solution of the
    /// whole problem whose value is the nearest-neighbour bound with its shared-nearest-point
    /// part. The other rows are added by shortest augmenting paths, the rim first. Reads only
    /// the rows its paths scan; every row when it completes.
    #[inline(always)]
    pub(super) fn solve_kernel<C: CostRows>(
        &mut self,
        costs: &mut C,
        rows: usize,
        cols: usize,
        nearest: &[Nearest],
        cutoff: Option<f64>,
    ) -> Option<f64> {
        assert!(rows <= cols, "{rows} rows cannot be assigned to {cols} columns");
        assert_eq!(nearest.len(), rows);
        self.reset(rows, cols);
        let gap = |row: usize| nearest[row].start_dual() - nearest[row].cost;
        // Each claimed column's row with the largest gap, the last on a tie (row_of_col).
        for row in (0..rows).rev() {
            let column = nearest[row].column;
            let claimant = self.row_of_col[column];
            if claimant == NONE || gap(row) > gap(claimant) {
                self.row_of_col[column] = row;
            }
        }
        for row in (0..rows).rev() {
            let Nearest { cost, column, .. } = nearest[row];
            self.u[row] = nearest[row].start_dual();
            if self.row_of_col[column] == row {
                self.col_of_row[row] = column;
                self.v[column] = cost - self.u[row];
                self.matched_cost += cost;
            } else {
                self.pending.push(row);
            }
        }
        self.pending_duals.resize(self.pending.len() + 1, 0.0);
        for k in (0..self.pending.len()).rev() {
            self.pending_duals[k] = self.pending_duals[k + 1] + self.u[self.pending[k]];
        }
        // The dual objective: matched pairs have zero reduced cost and free columns a zero
        // dual. It differs from the sum of the duals by rounding only, far inside the relative
        // margin that keeps rounding from cutting an optimum equal to the cut-off.
        let beyond = |bound: f64| cutoff.is_some_and(|c| bound > c + c.abs() * 1e-9);
        if beyond(self.matched_cost + self.pending_duals[0]) {
            return None;
        }
        for k in 0..self.pending.len() {
            let row = self.pending[k];
            let (sink, min_value) = self.augmenting_path(costs, row);
            self.update_duals(row, min_value);
            self.augment(costs, sink, row);
            if beyond(self.matched_cost + self.pending_duals[k + 1]) {
                return None;
            }
        }
        Some(self.total_cost(costs))
    }

    /// The column assigned to each row by the last complete [`Assignment::solve`].
    pub fn columns(&self) -> &[usize] {
        &self.col_of_row
    }

    #[inline(always)]
    fn reset(&mut self, rows: usize, cols: usize) {
        let fill = |buffer: &mut Vec<f64>, len: usize, value: f64| {
            buffer.clear();
            buffer.resize(len, value);
        };
        fill(&mut self.u, rows, 0.0);
        fill(&mut self.v, cols, 0.0);
        fill(&mut self.shortest, cols, f64::INFINITY);
        fill(&mut self.closed, cols, 0.0);
        fill(&mut self.settled, cols, 0.0);
        self.path.clear();
        self.path.resize(cols, NONE);
        self.col_of_row.clear();
        self.col_of_row.resize(rows, NONE);
        self.row_of_col.clear();
        self.row_of_col.resize(cols, NONE);
        self.scanned_cols.clear();
        self.matched_cost = 0.0;
        self.pending.clear();
        self.pending_duals.clear();
    }

    /// Dijkstra over reduced costs from the free row `row` to the nearest free column. Returns
    /// that column and the path length; `path`, `settled` and `scanned_cols` describe the tree.
    #[inline(always)]
    fn augmenting_path<C: CostRows>(&mut self, costs: &mut C, row: usize) -> (usize, f64) {
        let mut min_value = 0.0;
        self.shortest.fill(f64::INFINITY);
        for &j in &self.scanned_cols {
            self.closed[j] = 0.0;
        }
        self.scanned_cols.clear();
        let mut i = row;
        loop {
            let base = min_value - self.u[i];
            let lowest = self.relax(costs.row(i), base, i);
            assert!(lowest < f64::INFINITY, "finite costs always leave a free column");
            let j = self.nearest_column(lowest);
            min_value = lowest;
            self.settled[j] = lowest;
            self.shortest[j] = f64::INFINITY;
            self.closed[j] = f64::INFINITY;
            self.scanned_cols.push(j);
            if self.row_of_col[j] == NONE {
                return (j, min_value);
            }
            i = self.row_of_col[j];
        }
    }

    /// Relaxes every open column through row `i`, whose reduced costs are `base` plus its
    /// cost less the column's dual, and returns the smallest tentative length. Branch-free, so
    /// that it vectorises; a scanned column adds infinity and so is left alone.
    #[inline(always)]
    fn relax(&mut self, costs_of_i: &[f64], base: f64, i: usize) -> f64 {
        let cols = costs_of_i.len();
        let (v, closed) = (&self.v[..cols], &self.closed[..cols]);
        let (shortest, path) = (&mut self.shortest[..cols], &mut self.path[..cols]);
        for j in 0..cols {
            let reduced = base + costs_of_i[j] - v[j] + closed[j];
            let old = shortest[j];
            let shorter = reduced < old;
            shortest[j] = if shorter { reduced } else { old };
            path[j] = if shorter { i } else { path[j] };
        }
        smallest(shortest)
    }

    /// The open column to scan next: of those at the tentative length `lowest`, the first free
    /// one, else the first (which ends the search at once when it can). Finds the chunks of
    /// [`LANES`] that hold `lowest` without branching, then looks inside them.
    #[inline(always)]
    fn nearest_column(&self, lowest: f64) -> usize {
        let mut first = NONE;
        for (c, chunk) in self.shortest.chunks(LANES).enumerate() {
            if !chunk.iter().fold(false, |hit, &s| hit | (s == lowest)) {
                continue;
            }
            for (k, &s) in chunk.iter().enumerate() {
                let j = c * LANES + k;
                if s == lowest {
                    if self.row_of_col[j] == NONE {
                        return j;
                    }
                    if first == NONE {
                        first = j;
                    }
                }
            }
        }
        first
    }

    /// Moves the duals so that reduced costs stay non-negative and the path's are zero.
    #[inline(always)]
    fn update_duals(&mut self, row: usize, min_value: f64) {
        self.u[row] += min_value;
        // The other scanned rows are those of the scanned columns (all but the free sink).
        for &j in &self.scanned_cols {
            let change = min_value - self.settled[j];
            self.v[j] -= change;
            let i = self.row_of_col[j];
            if i != NONE {
                self.u[i] += change;
            }
        }
    }

    /// Flips the matching along the path from `sink` back to `row`.
    #[inline(always)]
    fn augment<C: CostRows>(&mut self, costs: &mut C, sink: usize, row: usize) {
        let mut j = sink;
        loop {
            let i = self.path[j];
            self.row_of_col[j] = i;
            let costs_of_i = costs.row(i);
            self.matched_cost += costs_of_i[j];
            std::mem::swap(&mut self.col_of_row[i], &mut j);
            if j != NONE {
                self.matched_cost -= costs_of_i[j];
            }
            if i == row {
                break;
            }
        }
    }

    /// The cost of the complete matching, summed from the last row down (the order the bounds
    /// of `shape.rs` sum in, so none exceeds it in floating point).
    #[inline(always)]
    fn total_cost<C: CostRows>(&self, costs: &mut C) -> f64 {
        self.col_of_row.iter().enumerate().rev().map(|(i, &j)| costs.row(i)[j]).sum()
    }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// The best assignment by trying every one (for tiny matrices).
    fn exhaustive(costs: &[f64], rows: usize, cols: usize) -> f64 {
        fn best(costs: &[f64], cols: usize, row: usize, rows: usize, used: &mut [bool]) -> f64 {
            if row == rows {
                return 0.0;
            }
            let mut min = f64::INFINITY;
            for j in 0..cols {
                if !used[j] {
                    used[j] = true;
                    min = min.min(costs[row * cols + j] + best(costs, cols, row + 1, rows, used));
                    used[j] = false;
                }
            }
            min
        }
        best(costs, cols, 0, rows, &mut vec![false; cols])
    }

    fn random(rng: &mut ChaCha8Rng, rows: usize, cols: usize, levels: Option<u32>) -> Vec<f64> {
        (0..rows * cols)
            .map(|_| match levels {
                // Few distinct values: many ties.
                Some(levels) => rng.random_range(0..levels) as f64,
                None => rng.random::<f64>(),
            })
            .collect()
    }

    #[test]
    fn optimum_equals_exhaustive_search_on_small_matrices_with_and_without_ties() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut solver = Assignment::new();
        for trial in 0..400 {
            let rows = rng.random_range(1..6);
            let cols = rng.random_range(rows..8);
            let costs = random(&mut rng, rows, cols, (trial % 2 == 0).then_some(3));
            let found = solver.solve(&costs, rows, cols, None).unwrap();
            let exact = exhaustive(&costs, rows, cols);
            assert!((found - exact).abs() < 1e-12, "{rows}x{cols}: {found} vs {exact}");
            // The reported columns are distinct and add up to the optimum.
            let mut columns = solver.columns().to_vec();
            let sum: f64 =
                columns.iter().enumerate().rev().map(|(i, &j)| costs[i * cols + j]).sum();
            assert_eq!(sum, found);
            columns.sort_unstable();
            columns.dedup();
            assert_eq!(columns.len(), rows);
        }
    }

    #[test]
    fn optimum_equals_the_lsap_crate_on_patch_sized_matrices() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut solver = Assignment::new();
        for _ in 0..20 {
            let rows = rng.random_range(60..110);
            let cols = rng.random_range(rows..120);
            let costs = random(&mut rng, rows, cols, None);
            let found = solver.solve(&costs, rows, cols, None).unwrap();
            let (r, c) = lsap::solve(rows, cols, &costs, false).unwrap();
            let reference: f64 = r.iter().zip(&c).map(|(&i, &j)| costs[i * cols + j]).sum();
            assert!((found - reference).abs() < 1e-9 * reference, "{found} vs {reference}");
        }
    }

    /// Dense costs that count the rows read.
    struct Counted<'a> {
        costs: &'a [f64],
        cols: usize,
        read: usize,
    }

    impl CostRows for Counted<'_> {
        fn row(&mut self, i: usize) -> &[f64] {
            self.read += 1;
            &self.costs[i * self.cols..(i + 1) * self.cols]
        }
    }

    #[test]
    fn the_start_from_second_smallest_costs_changes_no_optimum_and_bounds_like_shared_nearest_points()
     {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let mut solver = Assignment::new();
        for trial in 0..300 {
            let rows = rng.random_range(1..40);
            let cols = rng.random_range(rows..50);
            let costs = random(&mut rng, rows, cols, (trial % 3 == 0).then_some(4));
            let nearest: Vec<Nearest> = costs.chunks_exact(cols).map(Nearest::of_row).collect();
            // Without second smallest costs (each equal to the smallest) the duals start at the
            // row minima: the same optimum.
            let plain: Vec<Nearest> =
                nearest.iter().map(|n| Nearest { second: n.cost, ..*n }).collect();
            let dense = |n: &[Nearest], solver: &mut Assignment, cutoff| {
                let mut counted = Counted { costs: &costs, cols, read: 0 };
                let value = solver.solve_kernel(&mut counted, rows, cols, n, cutoff);
                (value, counted.read)
            };
            let (warm, _) = dense(&nearest, &mut solver, None);
            let (cold, _) = dense(&plain, &mut solver, None);
            let exact = exhaustive_or_lsap(&costs, rows, cols);
            for value in [warm.unwrap(), cold.unwrap()] {
                assert!((value - exact).abs() <= 1e-12 * exact.max(1.0), "{value} vs {exact}");
            }
            // The starting dual is the nearest-neighbour bound plus, for each column nearest to
            // several rows, the gaps (second smallest less smallest) of all but the largest:
            // a cut-off below it stops the solve before it reads a row.
            let mut gaps = vec![Vec::new(); cols];
            for n in &nearest {
                gaps[n.column].push(if n.second.is_finite() { n.second - n.cost } else { 0.0 });
            }
            let extra: f64 = gaps
                .iter()
                .filter(|g| g.len() > 1)
                .map(|g| g.iter().sum::<f64>() - g.iter().cloned().fold(0.0, f64::max))
                .sum();
            let bound = nearest.iter().map(|n| n.cost).sum::<f64>() + extra;
            assert!(bound <= exact * (1.0 + 1e-12) + 1e-12, "bound {bound} above {exact}");
            if bound > 1e-9 {
                let (stopped, read) = dense(&nearest, &mut solver, Some(bound * (1.0 - 1e-6)));
                assert_eq!((stopped, read), (None, 0), "cut-off below the starting bound {bound}");
            }
        }
    }

    /// The optimum by exhaustive search where that is cheap, else by the `lsap` crate.
    fn exhaustive_or_lsap(costs: &[f64], rows: usize, cols: usize) -> f64 {
        if cols <= 7 {
            return exhaustive(costs, rows, cols);
        }
        let (r, c) = lsap::solve(rows, cols, &costs.to_vec(), false).unwrap();
        r.iter().zip(&c).map(|(&i, &j)| costs[i * cols + j]).sum()
    }

    #[test]
    fn a_cutoff_stops_only_solves_whose_optimum_exceeds_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut solver = Assignment::new();
        let mut stopped = 0;
        for _ in 0..300 {
            let rows = rng.random_range(1..30);
            let cols = rng.random_range(rows..40);
            let costs = random(&mut rng, rows, cols, None);
            let optimum = solver.solve(&costs, rows, cols, None).unwrap();
            let cutoff = optimum * rng.random_range(0.8..1.2);
            match solver.solve(&costs, rows, cols, Some(cutoff)) {
                Some(value) => assert_eq!(value, optimum),
                None => {
                    assert!(optimum > cutoff, "stopped although {optimum} <= {cutoff}");
                    stopped += 1;
                }
            }
            // An optimum exactly at the cut-off always completes.
            assert_eq!(solver.solve(&costs, rows, cols, Some(optimum)), Some(optimum));
        }
        assert!(stopped > 50, "the cut-off stopped only {stopped} of 300 solves");
    }
}
