//! A surflet cloud with a k-d tree over its positions, for Euclidean and surflet-distance
//! neighbour queries.
//!
//! The trees (kiddo's immutable k-d trees, one over all positions and one per normal-direction
//! bin) are built once; every query takes `&self`, so one cloud serves any number of threads at
//! once.

use std::fmt;
use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;

use super::normal_bins::{self, NormalBin};
use super::surflet::Surflet;

type Tree = ImmutableKdTree<f64, 3>;

/// One query result: an index into the cloud and a distance (m for Euclidean queries, eq. 2's
/// units for surflet queries).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Index into [`SurfletCloud::surflets`].
    pub index: usize,
    /// Distance from the query.
    pub distance: f64,
}

/// Surflets in one object frame with a spatial index over their positions.
pub struct SurfletCloud {
    surflets: Vec<Surflet>,
    /// `None` exactly when there are no surflets (kiddo builds no empty tree).
    tree: Option<Tree>,
    /// A tree over the surflets embedded as `(p / 4, n / 100)`, whose Euclidean distances bound
    /// eq. 2 from below; `None` when empty.
    embedded: Option<ImmutableKdTree<f64, 6>>,
    /// The same surflets grouped by normal direction, for the surflet-distance search.
    bins: Vec<NormalBin>,
}

impl fmt::Debug for SurfletCloud {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SurfletCloud").field("len", &self.surflets.len()).finish_non_exhaustive()
    }
}

impl SurfletCloud {
    /// Indexes `surflets` (positions must be finite, as sampled surflets are).
    pub fn new(surflets: Vec<Surflet>) -> Self {
        let positions: Vec<[f64; 3]> = surflets.iter().map(|s| s.point.coords.into()).collect();
        let tree = (!positions.is_empty()).then(|| {
            Tree::new_from_slice(&positions).expect("a non-empty slice of finite points builds")
        });
        let embedded: Vec<[f64; 6]> = surflets.iter().map(embed).collect();
        let embedded = (!embedded.is_empty()).then(|| {
            ImmutableKdTree::new_from_slice(&embedded)
                .expect("a non-empty slice of finite points builds")
        });
        let bins = normal_bins::build(&surflets);
        Self { surflets, tree, embedded, bins }
    }

    pub(super) fn embedded_tree(&self) -> Option<&ImmutableKdTree<f64, 6>> {
        self.embedded.as_ref()
    }

    pub(super) fn normal_bins(&self) -> &[NormalBin] {
        &self.bins
    }

    /// The surflets, in the order given to [`SurfletCloud::new`].
    pub fn surflets(&self) -> &[Surflet] {
        &self.surflets
    }

    /// The number of surflets.
    pub fn len(&self) -> usize {
        self.surflets.len()
    }

    /// Whether the cloud is empty.
    pub fn is_empty(&self) -> bool {
        self.surflets.is_empty()
    }

    /// The `k` surflets nearest to `point` by Euclidean distance, nearest first (fewer if the
    /// cloud is smaller).
    pub fn k_nearest(&self, point: &Point3<f64>, k: usize) -> Vec<Neighbour> {
        let (Some(tree), Some(k)) = (&self.tree, NonZero::new(k)) else {
            return Vec::new();
        };
        tree.query(&point.coords.into())
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute()
            .into_iter()
            .map(|r| Neighbour { index: r.item as usize, distance: r.distance.sqrt() })
            .collect()
    }

    /// Every surflet within Euclidean distance `radius` (m, inclusive) of `point`, nearest first.
    pub fn within_radius(&self, point: &Point3<f64>, radius: f64) -> Vec<Neighbour> {
        let mut found = Vec::new();
        self.within_radius_into(point, radius, &mut found);
        found
    }

    /// [`SurfletCloud::within_radius`] into `found` (cleared first), reusing its buffer.
    pub fn within_radius_into(&self, point: &Point3<f64>, radius: f64, found: &mut Vec<Neighbour>) {
        found.clear();
        self.visit_within(point, radius, |index, squared| {
            found.push(Neighbour { index, distance: squared.sqrt() });
        });
        found
            .sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance).then(a.index.cmp(&b.index)));
    }

    /// Calls `visit(index, squared_distance)` for every surflet within `radius` (m, inclusive) of
    /// `point`, in no particular order, without allocating.
    pub fn visit_within(
        &self,
        point: &Point3<f64>,
        radius: f64,
        mut visit: impl FnMut(usize, f64),
    ) {
        let Some(tree) = &self.tree else { return };
        if radius.is_nan() || radius < 0.0 {
            return;
        }
        tree.query(&point.coords.into())
            .within::<SquaredEuclidean<f64>>(radius * radius)
            .unsorted()
            .visit(|r| visit(r.item as usize, r.distance));
    }
}

/// A surflet as the 6-D point `(p / 4, n / 100)`. The Euclidean distance between two embedded
/// surflets is at most `|dp| / 4 + |dn| / 100`, and `|dn|` (a chord) is at most the angle, so it
/// never exceeds the surflet distance of eq. 2.
#[inline]
pub(super) fn embed(s: &Surflet) -> [f64; 6] {
    let (p, n) = (s.point.coords * 0.25, s.normal.into_inner() * 0.01);
    [p.x, p.y, p.z, n.x, n.y, n.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn line_cloud(n: usize) -> SurfletCloud {
        let up = nalgebra::UnitVector3::new_normalize(Vector3::z());
        SurfletCloud::new(
            (0..n).map(|i| Surflet::new(Point3::new(i as f64, 0.0, 0.0), up)).collect(),
        )
    }

    #[test]
    fn k_nearest_and_radius_queries_on_a_line() {
        let cloud = line_cloud(10);
        let near = cloud.k_nearest(&Point3::new(3.2, 0.0, 0.0), 3);
        assert_eq!(near.iter().map(|n| n.index).collect::<Vec<_>>(), [3, 4, 2]);
        assert!((near[0].distance - 0.2).abs() < 1e-12);
        let within = cloud.within_radius(&Point3::new(5.0, 0.0, 0.0), 1.0);
        assert_eq!(within.iter().map(|n| n.index).collect::<Vec<_>>(), [5, 4, 6]);
        assert_eq!(cloud.k_nearest(&Point3::origin(), 50).len(), 10);
    }

    #[test]
    fn empty_cloud_answers_nothing() {
        let cloud = line_cloud(0);
        assert!(cloud.is_empty());
        assert!(cloud.k_nearest(&Point3::origin(), 3).is_empty());
        assert!(cloud.within_radius(&Point3::origin(), 1.0).is_empty());
    }
}
