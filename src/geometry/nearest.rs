//! Exact nearest neighbours under the surflet distance (eq. 2).
//!
//! Eq. 2 is no metric a k-d tree can index, but it has lower bounds a search can use:
//!
//! - by position alone, `d(q, s) >= |q.p - s.p| / 4`;
//! - by the embedding `(p / 4, n / 100)` in 6-D, whose Euclidean distance never exceeds eq. 2
//!   (the normal chord is at most the angle);
//! - for surflets whose normals are at least `theta` from the query's and whose positions are at
//!   least `e` away, `d >= e * (1/4 + theta) + theta / 100`.
//!
//! The search first takes the nearest surflets in the embedding as candidates. If even the
//! farthest of them is farther than `bound` (the k-th best distance so far), nothing else can win
//! and it stops. Otherwise, while the bound is small, it re-ranks the embedding's ball of radius
//! `bound`; when the bound is large (normals far from every nearby surface normal), it visits the
//! normal bins (see `normal_bins`) in order of their lower bound, and in each bin only the ball of
//! positions that the third bound leaves open. Ties go to the lower index, as in the brute-force reference, so the result is exactly
//! the brute-force result.

use std::num::NonZero;

use kiddo::SquaredEuclidean;

use super::cloud::{Neighbour, SurfletCloud, embed};
use super::surflet::{Surflet, surflet_distance};

/// How many Euclidean neighbours seed the search (at least `k`).
const SEED_NEIGHBOURS: usize = 4;

/// Below this bound (eq. 2 units) the search re-ranks the ball of the 6-D embedding, whose
/// normal axes then prune; above it the normals prune little (a chord of `100 * bound`) and the
/// normal bins, which also use the product term, do better.
const EMBEDDED_BALL_LIMIT: f64 = 0.01;

/// Relative slack on search radii, so that rounding never excludes a surflet on the bound.
const RADIUS_SLACK: f64 = 1e-9;

impl SurfletCloud {
    /// The surflet nearest to `query` under eq. 2, exactly (the same answer as
    /// [`nearest_surflet_brute_force`]), or `None` for an empty cloud.
    pub fn nearest_surflet(&self, query: &Surflet) -> Option<Neighbour> {
        self.k_nearest_surflets(query, 1).pop()
    }

    /// The `k` surflets nearest to `query` under eq. 2, nearest first, ties to the lower index
    /// (fewer if the cloud is smaller). Exact: equal to [`k_nearest_surflets_brute_force`].
    pub fn k_nearest_surflets(&self, query: &Surflet, k: usize) -> Vec<Neighbour> {
        let mut best = Best::new(k);
        if k == 0 || self.is_empty() {
            return best.into_vec();
        }
        let surflets = self.surflets();
        let embedded = self.embedded_tree().expect("a non-empty cloud has its trees");
        let query_point = embed(query);
        let seeds = embedded
            .query(&query_point)
            .nearest_n::<SquaredEuclidean<f64>>(
                NonZero::new(k.max(SEED_NEIGHBOURS)).expect("k > 0"),
            )
            .execute();
        for seed in &seeds {
            let index = seed.item as usize;
            best.offer(index, surflet_distance(query, &surflets[index]));
        }
        // Every other surflet is at least as far in the embedding as the farthest seed, and the
        // embedding distance bounds eq. 2 from below.
        let farthest_seed = seeds.last().map_or(0.0, |s| s.distance.sqrt());
        let bound = best.bound();
        if seeds.len() == self.len() || farthest_seed > bound {
            return best.into_vec();
        }
        if bound < EMBEDDED_BALL_LIMIT {
            embedded
                .query(&query_point)
                .within::<SquaredEuclidean<f64>>((bound * (1.0 + RADIUS_SLACK)).powi(2))
                .unsorted()
                .visit(|r| {
                    let index = r.item as usize;
                    best.offer(index, surflet_distance(query, &surflets[index]));
                });
            return best.into_vec();
        }

        let mut bins: Vec<(f64, f64, usize)> = self
            .normal_bins()
            .iter()
            .enumerate()
            .map(|(b, bin)| {
                let (lower, theta) = bin.lower_bound(query);
                (lower, theta, b)
            })
            .collect();
        bins.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for (lower, theta, b) in bins {
            let bound = best.bound();
            if lower > bound {
                break;
            }
            let bin = &self.normal_bins()[b];
            let radius = (bound - 0.01 * theta) / (0.25 + theta) * (1.0 + RADIUS_SLACK);
            bin.tree
                .query(&query.point.coords.into())
                .within::<SquaredEuclidean<f64>>(radius * radius)
                .unsorted()
                .visit(|r| {
                    let index = bin.members[r.item as usize] as usize;
                    best.offer(index, surflet_distance(query, &surflets[index]));
                });
        }
        best.into_vec()
    }
}

/// The best `k` candidates so far, sorted by (distance, index), without duplicates.
struct Best {
    k: usize,
    found: Vec<Neighbour>,
}

impl Best {
    fn new(k: usize) -> Self {
        Self { k, found: Vec::with_capacity(k + 1) }
    }

    /// The distance a candidate must not exceed to enter: the k-th best, or infinity.
    #[inline]
    fn bound(&self) -> f64 {
        if self.found.len() < self.k { f64::INFINITY } else { self.found[self.k - 1].distance }
    }

    #[inline]
    fn offer(&mut self, index: usize, distance: f64) {
        let key = |n: &Neighbour| (n.distance, n.index);
        if self.found.len() == self.k && (distance, index) >= key(&self.found[self.k - 1]) {
            return;
        }
        let at = self.found.partition_point(|n| key(n) < (distance, index));
        if self.found.get(at).is_some_and(|n| n.index == index) {
            return; // already a candidate
        }
        self.found.insert(at, Neighbour { index, distance });
        self.found.truncate(self.k);
    }

    fn into_vec(self) -> Vec<Neighbour> {
        self.found
    }
}

/// The reference answer for [`SurfletCloud::nearest_surflet`]: a scan of every surflet, ties to
/// the lower index. O(n) per query; for tests and benchmarks.
pub fn nearest_surflet_brute_force(surflets: &[Surflet], query: &Surflet) -> Option<Neighbour> {
    k_nearest_surflets_brute_force(surflets, query, 1).pop()
}

/// The reference answer for [`SurfletCloud::k_nearest_surflets`]: every distance computed and
/// sorted by (distance, index). O(n log n) per query; for tests and benchmarks.
pub fn k_nearest_surflets_brute_force(
    surflets: &[Surflet],
    query: &Surflet,
    k: usize,
) -> Vec<Neighbour> {
    let mut all: Vec<_> = surflets
        .iter()
        .enumerate()
        .map(|(index, s)| Neighbour { index, distance: surflet_distance(query, s) })
        .collect();
    all.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance).then(a.index.cmp(&b.index)));
    all.truncate(k);
    all
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, UnitVector3, Vector3};

    use super::*;
    use crate::geometry::{SampleSize, SamplingConfig, primitives, sample_surface};

    #[test]
    fn a_far_aligned_surflet_beats_a_near_opposed_one() {
        // Query at the origin facing +z. A surflet 1 mm away facing -z costs
        // 0.00025 + pi/100 + 0.001 pi = 0.0351; one 10 mm away facing +z costs only 0.0025.
        let up = UnitVector3::new_normalize(Vector3::z());
        let down = -up;
        let mut surflets: Vec<_> = (0..20)
            .map(|i| Surflet::new(Point3::new(0.001 + 1e-4 * i as f64, 0.0, 0.0), down))
            .collect();
        surflets.push(Surflet::new(Point3::new(0.0, 0.01, 0.0), up));
        let cloud = SurfletCloud::new(surflets);
        let best = cloud.nearest_surflet(&Surflet::new(Point3::origin(), up)).unwrap();
        assert_eq!(best.index, 20);
        assert!((best.distance - 0.0025).abs() < 1e-15);
    }

    #[test]
    fn sphere_queries_match_brute_force_for_1_and_100_neighbours() {
        let mesh = primitives::icosphere(0.05, 3);
        let sample = |count, seed| {
            sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(count), seed })
                .unwrap()
                .surflets
        };
        let cloud = SurfletCloud::new(sample(3000, 3));
        for (i, q) in sample(200, 4).iter().enumerate() {
            // Every other query gets a flipped normal: the hard case for the position bound.
            let q = if i % 2 == 0 { *q } else { Surflet::new(q.point, -q.normal) };
            assert_eq!(
                cloud.nearest_surflet(&q),
                nearest_surflet_brute_force(cloud.surflets(), &q)
            );
            assert_eq!(
                cloud.k_nearest_surflets(&q, 100),
                k_nearest_surflets_brute_force(cloud.surflets(), &q, 100)
            );
        }
    }

    #[test]
    fn asking_for_more_than_the_cloud_holds_returns_all_sorted() {
        let cloud = SurfletCloud::new(
            (0..5)
                .map(|i| Surflet::new(Point3::new(i as f64, 0.0, 0.0), Vector3::z_axis()))
                .collect(),
        );
        let q = Surflet::new(Point3::new(2.2, 0.0, 0.0), Vector3::z_axis());
        let all = cloud.k_nearest_surflets(&q, 50);
        assert_eq!(all.iter().map(|n| n.index).collect::<Vec<_>>(), [2, 3, 1, 4, 0]);
        assert!(cloud.k_nearest_surflets(&q, 0).is_empty());
    }
}
