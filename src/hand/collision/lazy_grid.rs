//! A fine grid of distances to the object's surface whose nodes are computed on first use, so
//! point queries far from any surface can be proved empty without parry.

use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::{Point3, Vector3};

use super::grid::GridLayout;

/// The bit pattern of a node not computed yet (a NaN no distance function returns).
const UNSET: u64 = u64::MAX;

/// Distances (m) from grid nodes to the surface over a box, each computed by the caller's
/// function the first time a query needs it and kept. The function must be a pure function of
/// the node (it is called from many threads, possibly more than once per node), so what a
/// query sees never depends on which thread computed a node, or when.
#[derive(Debug)]
pub(crate) struct LazyGrid {
    layout: GridLayout,
    /// `f64::to_bits` of each node's value, or [`UNSET`].
    values: Vec<AtomicU64>,
}

impl LazyGrid {
    /// A grid over `lo..hi` grown by `margin` (m) with the cell (m) that `cell` chooses for the
    /// grown box's size, none of its nodes computed yet.
    pub(crate) fn new(
        lo: Point3<f64>,
        hi: Point3<f64>,
        margin: f64,
        cell: impl FnOnce(&Vector3<f64>) -> f64,
    ) -> Self {
        let layout = GridLayout::new(lo, hi, margin, cell);
        let values = (0..layout.len()).map(|_| AtomicU64::new(UNSET)).collect();
        Self { layout, values }
    }

    /// Whether the grid proves the surface farther than `max` (m) from `point`: some node of
    /// the point's cell is farther from the surface than `max` plus its distance from the point
    /// (the distance to a set is 1-Lipschitz). `distance(node)` gives a node's distance, or a
    /// lower bound of it, on first use. False outside the grid. Nodes are tried nearest first
    /// and only until one proves it.
    pub(crate) fn proves_farther(
        &self,
        point: &Point3<f64>,
        max: f64,
        distance: impl Fn(&Point3<f64>) -> f64,
    ) -> bool {
        let Some((low, near)) = self.layout.cell_of(point) else {
            return false;
        };
        // Corner `near ^ c` for c = 0, 1, ...: the nearest corner first, the farthest last.
        (0..8).any(|c| {
            let index = [0, 1, 2].map(|k| low[k] + ((near ^ c) >> k & 1));
            let node = self.layout.node(index);
            self.value(index, &node, &distance) > max + (point - node).norm()
        })
    }

    /// The value of node `index` (at `node`), computed now if it is not yet.
    fn value(
        &self,
        index: [usize; 3],
        node: &Point3<f64>,
        distance: &impl Fn(&Point3<f64>) -> f64,
    ) -> f64 {
        let slot = &self.values[self.layout.flat(index)];
        match slot.load(Ordering::Relaxed) {
            UNSET => {
                let value = distance(node);
                slot.store(value.to_bits(), Ordering::Relaxed);
                value
            }
            bits => f64::from_bits(bits),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicUsize;

    use super::*;

    #[test]
    fn proves_only_true_gaps_and_computes_each_node_once() {
        // The distance to a sphere of radius 0.1 about the origin is | |p| - 0.1 |.
        let exact = |p: &Point3<f64>| (p.coords.norm() - 0.1).abs();
        let grid =
            LazyGrid::new(Point3::new(-0.1, -0.1, -0.1), Point3::new(0.1, 0.1, 0.1), 0.02, |_| {
                0.004
            });
        let calls = AtomicUsize::new(0);
        let counted = |p: &Point3<f64>| {
            calls.fetch_add(1, Ordering::Relaxed);
            exact(p)
        };
        let diagonal = 0.004 * 3f64.sqrt();
        let points: Vec<Point3<f64>> = (0..2000)
            .map(|i| {
                let t = i as f64;
                Point3::new((t * 0.37).sin(), (t * 0.71).cos(), (t * 0.13).sin()) * 0.115
            })
            .collect();
        let (mut proved, mut missed) = (0, 0);
        for (i, p) in points.iter().enumerate() {
            let max = 0.02 * (i % 7) as f64 / 6.0;
            let truth = exact(p);
            if grid.proves_farther(p, max, counted) {
                assert!(truth > max, "{truth} <= {max} at {p}");
                proved += 1;
            } else if truth > max + diagonal {
                // A gap larger than a cell's diagonal is always proved.
                missed += 1;
            }
        }
        assert_eq!(missed, 0);
        assert!(proved > 500, "{proved}");
        let first = calls.load(Ordering::Relaxed);
        // The same queries again compute nothing more.
        for p in &points {
            grid.proves_farther(p, 0.01, counted);
        }
        assert!(calls.load(Ordering::Relaxed) <= first + 8 * points.len());
        let again = calls.load(Ordering::Relaxed);
        for p in &points {
            grid.proves_farther(p, 0.01, counted);
        }
        assert_eq!(calls.load(Ordering::Relaxed), again);
        assert!(!grid.proves_farther(&Point3::new(0.5, 0.0, 0.0), 0.0, exact));
    }
}
