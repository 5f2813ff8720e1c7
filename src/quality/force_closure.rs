//! The force-closure test: is the origin strictly inside the convex hull of the wrenches?
//!
//! The origin is an interior point of the hull of `w_1..w_N` in R^6 exactly when the wrenches
//! span R^6 (rank 6) and the origin is a combination of them with **every** weight strictly
//! positive. The second part is one small linear programme, solved with `good_lp`'s pure-Rust
//! `microlp` simplex:
//!
//! maximise `t` subject to `sum_i (mu_i + t) w_i = 0`, `sum_i mu_i + N t = 1`, `mu_i >= 0`,
//! `t >= 0`,
//!
//! i.e. weights `lambda_i = mu_i + t >= t` summing to one. The optimum `t*` is the largest
//! achievable smallest weight; its relative value `N t*` lies in `[0, 1]` and is 0 when the
//! origin is on the hull's boundary or outside (then the programme is infeasible).

use good_lp::{Expression, ProblemVariables, Solution, SolverModel, microlp, variable};
use nalgebra::Matrix6;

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
/// [`FC_MARGIN_TOLERANCE`], [`FC_RANK_TOLERANCE`] for the tolerances).
pub fn force_closure(wrenches: &[Wrench]) -> ForceClosure {
    let rank_ratio = rank_ratio(wrenches);
    if wrenches.len() < 7 || rank_ratio.is_nan() || rank_ratio <= FC_RANK_TOLERANCE {
        return ForceClosure { fc: false, margin: 0.0, rank_ratio };
    }
    let margin = positive_combination_margin(wrenches);
    ForceClosure { fc: margin > FC_MARGIN_TOLERANCE, margin, rank_ratio }
}

/// sigma_min / sigma_max of the wrench matrix, from the eigenvalues of its 6 x 6 Gram matrix.
fn rank_ratio(wrenches: &[Wrench]) -> f64 {
    let gram: Matrix6<f64> = wrenches.iter().map(|w| w * w.transpose()).sum();
    let eigen = gram.symmetric_eigenvalues();
    let (lo, hi) = (eigen.min().max(0.0), eigen.max());
    if hi > 0.0 { (lo / hi).sqrt() } else { 0.0 }
}

/// `N t*` of the LP in the module docs, 0 when infeasible.
fn positive_combination_margin(wrenches: &[Wrench]) -> f64 {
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
