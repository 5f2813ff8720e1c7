//! A small dense two-phase simplex for the force-closure LP: `maximise c . x` subject to
//! `A x = b`, `x >= 0`, with few rows (7) and a hundred or so columns.
//!
//! Written for this one shape of problem, where a general LP library spends more time building
//! the model than solving it. Entering columns by Dantzig's rule (largest reduced cost), falling
//! back to Bland's rule after a run of degenerate pivots so that it cannot cycle; leaving rows by
//! the minimum ratio, ties to the lowest basic index. The reference implementation in the tests is
//! `good_lp` with `microlp`.

/// Entries smaller than this are treated as zero when choosing pivots.
const PIVOT_TOLERANCE: f64 = 1e-11;

/// Phase 1 must bring the artificial variables' sum below this for the LP to be feasible.
const FEASIBILITY_TOLERANCE: f64 = 1e-9;

/// Degenerate pivots in a row after which Bland's rule takes over.
const DEGENERATE_RUN: usize = 20;

/// Pivots per phase before giving up (never reached in the tests).
const MAX_PIVOTS: usize = 10_000;

/// A reusable tableau. `solve` overwrites it completely.
#[derive(Debug, Clone, Default)]
pub(crate) struct Simplex {
    rows: usize,
    /// Columns: the structural variables, then one artificial per row, then the right-hand side.
    width: usize,
    tableau: Vec<f64>,
    reduced: Vec<f64>,
    basis: Vec<usize>,
}

/// How an LP ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LpOutcome {
    /// An optimal solution with this objective value and this value of the watched variable.
    Optimal { objective: f64, watched: f64 },
    /// No `x >= 0` satisfies `A x = b`.
    Infeasible,
    /// The objective is unbounded, or the pivot limit was hit.
    Failed,
}

impl Simplex {
    /// Solves `max c . x, A x = b, x >= 0`, with `a` row-major `rows x c.len()` and `b >= 0`,
    /// and reports the optimal value of variable `watch`.
    pub(crate) fn solve(&mut self, a: &[f64], b: &[f64], c: &[f64], watch: usize) -> LpOutcome {
        let (rows, vars) = (b.len(), c.len());
        debug_assert_eq!(a.len(), rows * vars);
        debug_assert!(b.iter().all(|&v| v >= 0.0));
        self.rows = rows;
        self.width = vars + rows + 1;
        self.tableau.clear();
        self.tableau.resize(rows * self.width, 0.0);
        for r in 0..rows {
            let row = &mut self.tableau[r * self.width..(r + 1) * self.width];
            row[..vars].copy_from_slice(&a[r * vars..(r + 1) * vars]);
            row[vars + r] = 1.0;
            row[self.width - 1] = b[r];
        }
        self.basis.clear();
        self.basis.extend(vars..vars + rows);

        // Phase 1: maximise -(sum of artificials).
        self.reduced.clear();
        self.reduced.resize(self.width, 0.0);
        for r in 0..rows {
            for j in 0..vars {
                self.reduced[j] += self.tableau[r * self.width + j];
            }
            self.reduced[self.width - 1] += self.tableau[r * self.width + self.width - 1];
        }
        if !self.iterate(self.width - 1) {
            return LpOutcome::Failed;
        }
        // reduced[rhs] holds the artificials' remaining sum.
        if self.reduced[self.width - 1] > FEASIBILITY_TOLERANCE {
            return LpOutcome::Infeasible;
        }
        self.drive_out_artificials(vars);

        // Phase 2: the real objective; artificial columns may no longer enter.
        self.reduced.clear();
        self.reduced.extend_from_slice(c);
        self.reduced.resize(self.width, 0.0);
        for r in 0..rows {
            let cb = self.basis[r];
            let coefficient = if cb < vars { c[cb] } else { 0.0 };
            if coefficient != 0.0 {
                for j in 0..self.width {
                    self.reduced[j] -= coefficient * self.tableau[r * self.width + j];
                }
            }
        }
        if !self.iterate(vars) {
            return LpOutcome::Failed;
        }
        let value_of = |var: usize| {
            (0..rows)
                .find(|&r| self.basis[r] == var)
                .map_or(0.0, |r| self.tableau[r * self.width + self.width - 1])
        };
        let objective = (0..vars).map(|j| c[j] * value_of(j)).sum();
        LpOutcome::Optimal { objective, watched: value_of(watch) }
    }

    /// The value of structural variable `var` in the last optimal solution (0 where it is not
    /// basic).
    pub(crate) fn value(&self, var: usize) -> f64 {
        (0..self.rows)
            .find(|&r| self.basis[r] == var)
            .map_or(0.0, |r| self.tableau[r * self.width + self.width - 1])
    }

    /// Pivots until no column below `enter_limit` has a positive reduced cost. False if the
    /// problem is unbounded or the pivot limit is hit.
    fn iterate(&mut self, enter_limit: usize) -> bool {
        let rhs = self.width - 1;
        let mut degenerate = 0;
        for _ in 0..MAX_PIVOTS {
            let bland = degenerate >= DEGENERATE_RUN;
            let entering = if bland {
                (0..enter_limit).find(|&j| self.reduced[j] > PIVOT_TOLERANCE)
            } else {
                (0..enter_limit)
                    .filter(|&j| self.reduced[j] > PIVOT_TOLERANCE)
                    .max_by(|&i, &j| self.reduced[i].total_cmp(&self.reduced[j]))
            };
            let Some(j) = entering else { return true };
            let mut leaving: Option<(usize, f64)> = None;
            for r in 0..self.rows {
                let entry = self.tableau[r * self.width + j];
                if entry > PIVOT_TOLERANCE {
                    let ratio = self.tableau[r * self.width + rhs] / entry;
                    let better = match leaving {
                        None => true,
                        Some((best, best_ratio)) => {
                            ratio < best_ratio
                                || (ratio == best_ratio && self.basis[r] < self.basis[best])
                        }
                    };
                    if better {
                        leaving = Some((r, ratio));
                    }
                }
            }
            let Some((r, ratio)) = leaving else { return false };
            degenerate = if ratio <= 0.0 { degenerate + 1 } else { 0 };
            self.pivot(r, j);
        }
        false
    }

    /// After phase 1, replaces artificials still basic (at zero) by structural columns where the
    /// row allows; a row with no structural entry is redundant and keeps its artificial at zero.
    fn drive_out_artificials(&mut self, vars: usize) {
        for r in 0..self.rows {
            if self.basis[r] >= vars {
                let row = r * self.width;
                if let Some(j) = (0..vars).find(|&j| self.tableau[row + j].abs() > PIVOT_TOLERANCE)
                {
                    self.pivot(r, j);
                }
            }
        }
    }

    fn pivot(&mut self, r: usize, j: usize) {
        let w = self.width;
        let inverse = 1.0 / self.tableau[r * w + j];
        for k in 0..w {
            self.tableau[r * w + k] *= inverse;
        }
        self.tableau[r * w + j] = 1.0;
        let (before, rest) = self.tableau.split_at_mut(r * w);
        let (pivot_row, after) = rest.split_at_mut(w);
        for row in before.chunks_exact_mut(w).chain(after.chunks_exact_mut(w)) {
            let factor = row[j];
            if factor != 0.0 {
                for (x, &p) in row.iter_mut().zip(pivot_row.iter()) {
                    *x -= factor * p;
                }
                row[j] = 0.0;
            }
        }
        let factor = self.reduced[j];
        if factor != 0.0 {
            for (x, &p) in self.reduced.iter_mut().zip(pivot_row.iter()) {
                *x -= factor * p;
            }
            self.reduced[j] = 0.0;
        }
        self.basis[r] = j;
    }
}
