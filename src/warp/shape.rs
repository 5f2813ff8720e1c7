//! The patch-shape distance of eq. 5: the mean displacement of the optimal injective assignment
//! of the smaller point set into the larger (a rectangular linear assignment problem, solved by
//! the `lsap` crate's shortest-augmenting-path algorithm), and its cheap lower bound.

use nalgebra::Point3;

/// Fills `costs` with the distances between `a` and `b` (rows: the smaller set) and returns the
/// number of rows and columns.
fn cost_matrix(a: &[Point3<f64>], b: &[Point3<f64>], costs: &mut Vec<f64>) -> (usize, usize) {
    let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    costs.clear();
    costs.extend(rows.iter().flat_map(|p| cols.iter().map(move |q| (p - q).norm())));
    (rows.len(), cols.len())
}

/// Delta of eq. 5 between two point sets (m): the mean distance of the optimal assignment of the
/// smaller set into the larger. `costs` is a reusable buffer. 0 when either set is empty.
pub fn assignment_distance(a: &[Point3<f64>], b: &[Point3<f64>], costs: &mut Vec<f64>) -> f64 {
    let (n, m) = cost_matrix(a, b, costs);
    if n == 0 {
        return 0.0;
    }
    let (rows, cols) =
        lsap::solve(n, m, costs, false).expect("finite costs always have an assignment");
    rows.iter().zip(&cols).map(|(&r, &c)| costs[r * m + c]).sum::<f64>() / n as f64
}

/// A lower bound of [`assignment_distance`]: the mean, over the smaller set, of each point's
/// distance to its nearest point of the larger (each assigned distance is at least that).
pub fn assignment_lower_bound(a: &[Point3<f64>], b: &[Point3<f64>]) -> f64 {
    let (rows, cols) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    if rows.is_empty() {
        return 0.0;
    }
    // Nearest by squared distance, one square root per row.
    let sum: f64 = rows
        .iter()
        .map(|p| cols.iter().map(|q| (p - q).norm_squared()).fold(f64::INFINITY, f64::min).sqrt())
        .sum();
    sum / rows.len() as f64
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
    fn lsap_assignments_equal_exhaustive_search_on_small_sets() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut costs = Vec::new();
        for _ in 0..200 {
            let (n, m) = (rng.random_range(1..6), rng.random_range(1..7));
            let point = |rng: &mut rand_chacha::ChaCha8Rng| {
                Point3::new(rng.random(), rng.random(), rng.random())
            };
            let a: Vec<_> = (0..n).map(|_| point(&mut rng)).collect();
            let b: Vec<_> = (0..m).map(|_| point(&mut rng)).collect();
            let exact = brute_force(&a, &b);
            let found = assignment_distance(&a, &b, &mut costs);
            assert!((found - exact).abs() < 1e-12, "{n}x{m}: {found} vs {exact}");
            assert!(assignment_lower_bound(&a, &b) <= found + 1e-15);
        }
    }
}
