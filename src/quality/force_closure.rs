//! The force-closure test: is the origin strictly inside the convex hull of the wrenches?
//!
//! The origin is an interior point of the hull of `w_1..w_N` in R^6 exactly when the wrenches
//! span R^6 (rank 6) and the origin is a combination of them with **every** weight strictly
//! positive. The second part is one small linear programme, solved by the dense two-phase simplex
//! in `simplex.rs` (a general LP library spends more time building the model than this takes to
//! solve it; the tests check it against `good_lp` with `microlp`):
//!
//! maximise `t` subject to `sum_i (mu_i + t) w_i = 0`, `sum_i mu_i + N t = 1`, `mu_i >= 0`,
//! `t >= 0`,
//!
//! i.e. weights `lambda_i = mu_i + t >= t` summing to one. The optimum `t*` is the largest
//! achievable smallest weight; its relative value `N t*` lies in `[0, 1]` and is 0 when the
//! origin is on the hull's boundary or outside (then the programme is infeasible).

use nalgebra::Matrix6;

use super::simplex::{LpOutcome, Simplex};
use super::wrench::Wrench;

/// Force closure needs the relative LP margin `N t*` above this: weights may not all be
/// positive only through rounding.
pub const FC_MARGIN_TOLERANCE: f64 = 1e-9;

/// Force closure needs the wrenches' smallest singular value, relative to their largest, above
/// this: a numerically flat wrench set is not force closure.
pub const FC_RANK_TOLERANCE: f64 = 1e-6;

/// The outcome of [`force_closure`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceClosure {
    /// The origin is strictly inside the hull (both tolerances met).
    pub fc: bool,
    /// The relative LP margin `N t*` in `[0, 1]` (0 when the LP is infeasible).
    pub margin: f64,
    /// Smallest over largest singular value of the 6 x N wrench matrix.
    pub rank_ratio: f64,
}

/// Tests whether `wrenches` are force closure (see the module docs for the method and
/// [`FC_MARGIN_TOLERANCE`], [`FC_RANK_TOLERANCE`] for the tolerances). For many tests, reuse a
/// [`ForceClosureSolver`].
pub fn force_closure(wrenches: &[Wrench]) -> ForceClosure {
    ForceClosureSolver::default().test(wrenches)
}

/// The force-closure test with buffers kept between calls. One per thread.
#[derive(Debug, Clone, Default)]
pub struct ForceClosureSolver {
    simplex: Simplex,
    constraints: Vec<f64>,
    objective: Vec<f64>,
}

impl ForceClosureSolver {
    /// Tests whether `wrenches` are force closure; see [`force_closure`].
    pub fn test(&mut self, wrenches: &[Wrench]) -> ForceClosure {
        let rank_ratio = rank_ratio(wrenches);
        if wrenches.len() < 7 || rank_ratio.is_nan() || rank_ratio <= FC_RANK_TOLERANCE {
            return ForceClosure { fc: false, margin: 0.0, rank_ratio };
        }
        let margin = crate::profile::measure(crate::profile::Operation::ForceClosureLp, || {
            self.positive_combination_margin(wrenches)
        });
        ForceClosure { fc: margin > FC_MARGIN_TOLERANCE, margin, rank_ratio }
    }

    /// `N t*` of the LP in the module docs, 0 when infeasible. Variables `(mu_1..mu_N, t)`.
    fn positive_combination_margin(&mut self, wrenches: &[Wrench]) -> f64 {
        let n = wrenches.len();
        let vars = n + 1;
        let total: Wrench = wrenches.iter().sum();
        self.constraints.clear();
        self.constraints.resize(7 * vars, 0.0);
        for row in 0..6 {
            let line = &mut self.constraints[row * vars..(row + 1) * vars];
            for (x, w) in line.iter_mut().zip(wrenches) {
                *x = w[row];
            }
            line[n] = total[row];
        }
        let weights = &mut self.constraints[6 * vars..];
        weights.fill(1.0);
        weights[n] = n as f64;
        self.objective.clear();
        self.objective.resize(vars, 0.0);
        self.objective[n] = 1.0;
        let rhs = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        match self.simplex.solve(&self.constraints, &rhs, &self.objective, n) {
            LpOutcome::Optimal { watched, .. } => (n as f64 * watched).clamp(0.0, 1.0),
            LpOutcome::Infeasible | LpOutcome::Failed => 0.0,
        }
    }
}

/// sigma_min / sigma_max of the wrench matrix, from the eigenvalues of its 6 x 6 Gram matrix.
fn rank_ratio(wrenches: &[Wrench]) -> f64 {
    let gram: Matrix6<f64> = wrenches.iter().map(|w| w * w.transpose()).sum();
    let eigen = gram.symmetric_eigenvalues();
    let (lo, hi) = (eigen.min().max(0.0), eigen.max());
    if hi > 0.0 { (lo / hi).sqrt() } else { 0.0 }
}

/// `N t*` by `good_lp` with `microlp`: the reference the simplex is tested against.
#[cfg(test)]
pub(super) fn reference_margin(wrenches: &[Wrench]) -> f64 {
    use good_lp::{Expression, ProblemVariables, Solution, SolverModel, microlp, variable};
    let n = wrenches.len();
    let mut vars = ProblemVariables::new();
    let t = vars.add(variable().min(0.0));
    let mu = vars.add_vector(variable().min(0.0), n);
    let total: Wrench = wrenches.iter().sum();
    let mut problem = vars.maximise(t).using(microlp);
    for row in 0..6 {
        let mut expr = Expression::with_capacity(n + 1);
        for (w, &m) in wrenches.iter().zip(&mu) {
            expr.add_mul(w[row], m);
        }
        expr.add_mul(total[row], t);
        problem.add_constraint(expr.eq(0.0));
    }
    let mut weights = Expression::with_capacity(n + 1);
    for &m in &mu {
        weights.add_mul(1.0, m);
    }
    weights.add_mul(n as f64, t);
    problem.add_constraint(weights.eq(1.0));
    match problem.solve() {
        Ok(solution) => (n as f64 * solution.value(t)).clamp(0.0, 1.0),
        Err(_) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 12 vertices of the 6-D cross-polytope, shifted by `shift` along the first axis.
    fn shifted_cross_polytope(shift: f64) -> Vec<Wrench> {
        (0..12)
            .map(|k| {
                let mut w = Wrench::zeros();
                w[k / 2] = if k % 2 == 0 { 1.0 } else { -1.0 };
                w[0] += shift;
                w
            })
            .collect()
    }

    #[test]
    fn the_cross_polytope_is_force_closure_with_uniform_weights() {
        let fc = force_closure(&shifted_cross_polytope(0.0));
        assert!(fc.fc);
        assert!((fc.margin - 1.0).abs() < 1e-9, "{}", fc.margin);
        assert!((fc.rank_ratio - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_tolerance_separates_inside_boundary_and_outside() {
        // Shifting by s moves the origin to -s e_1 relative to the polytope, whose vertex on that
        // axis is at distance 1: inside for s < 1, on a vertex at s = 1, outside beyond.
        assert!(force_closure(&shifted_cross_polytope(1.0 - 1e-6)).fc);
        let on = force_closure(&shifted_cross_polytope(1.0));
        assert!(!on.fc && on.margin <= FC_MARGIN_TOLERANCE, "{on:?}");
        assert!(!force_closure(&shifted_cross_polytope(1.0 + 1e-6)).fc);
    }

    #[test]
    fn the_simplex_margin_equals_the_good_lp_reference() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (mut inside, mut outside) = (0, 0);
        for i in 0..300 {
            let n = rng.random_range(7..130);
            let shift = if i % 2 == 0 { rng.random_range(0.3..1.5) } else { 0.0 };
            let wrenches: Vec<Wrench> = (0..n)
                .map(|_| {
                    Wrench::from_fn(|r, _| {
                        rng.random_range(-1.0..1.0) + if r == 2 { shift } else { 0.0 }
                    })
                })
                .collect();
            let ours = ForceClosureSolver::default().positive_combination_margin(&wrenches);
            let reference = reference_margin(&wrenches);
            assert!(
                (ours - reference).abs() < 1e-9,
                "set {i} ({n} wrenches): {ours} vs {reference}"
            );
            if reference > 1e-6 { inside += 1 } else { outside += 1 }
        }
        assert!(inside > 50 && outside > 50, "{inside} inside, {outside} outside");
    }

    #[test]
    fn a_flat_wrench_set_is_not_force_closure() {
        // Symmetric in five dimensions, nothing in the sixth: positive weights exist, rank is 5.
        let flat: Vec<Wrench> =
            shifted_cross_polytope(0.0).into_iter().filter(|w| w[5] == 0.0).collect();
        let fc = force_closure(&flat);
        assert!(!fc.fc);
        assert!(fc.rank_ratio < FC_RANK_TOLERANCE);
        assert!(!force_closure(&[]).fc);
    }
}
