//! A coarse grid of lower bounds of the distance to the object's surface, for O(1) bounds in
//! conservative advancement far from the surface.

use nalgebra::{Point3, Vector3};

/// Lower bounds (m) of the distance from grid nodes to the surface, and whether each node is
/// inside, over the object's bounding box grown by a margin. The distance to the surface is
/// 1-Lipschitz, so a node's value minus the distance to the node bounds it from below anywhere;
/// where that bound is positive, no surface separates the point from the node, so it is on the
/// node's side.
#[derive(Debug, Clone)]
pub(crate) struct DistanceGrid {
    origin: Point3<f64>,
    cell: f64,
    dims: [usize; 3],
    values: Vec<(f64, bool)>,
}

impl DistanceGrid {
    /// A grid over `lo..hi` grown by `margin` (m), about 48 cells along the box's diagonal and
    /// no finer than 2 mm; `lower_bound(point)` gives a node's lower bound.
    pub(crate) fn new(
        lo: Point3<f64>,
        hi: Point3<f64>,
        margin: f64,
        lower_bound: impl Fn(&Point3<f64>) -> f64,
        inside: impl Fn(&Point3<f64>) -> bool,
    ) -> Self {
        let origin = lo - Vector3::repeat(margin);
        let size = hi - lo + Vector3::repeat(2.0 * margin);
        let cell = (size.norm() / 48.0).max(0.002);
        let dims = [0, 1, 2].map(|k| (size[k] / cell).ceil() as usize + 1);
        let mut values = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let node = origin + Vector3::new(i as f64, j as f64, k as f64) * cell;
                    let bound = lower_bound(&node);
                    // The side matters only where the bound can be positive.
                    values.push((bound, bound > 0.0 && inside(&node)));
                }
            }
        }
        Self { origin, cell, dims, values }
    }

    /// A lower bound of the distance from `point` to the surface and, where it is positive,
    /// whether `point` is inside, from the node nearest to it; `None` outside the grid.
    pub(crate) fn nearest_node_bound(&self, point: &Point3<f64>) -> Option<(f64, bool)> {
        let local = (point - self.origin) / self.cell;
        let mut index = [0; 3];
        for k in 0..3 {
            let n = local[k].round();
            if n < 0.0 || n >= self.dims[k] as f64 {
                return None;
            }
            index[k] = n as usize;
        }
        Some(self.node_bound(index, point))
    }

    /// The bound at `point` from the node `index`.
    fn node_bound(&self, index: [usize; 3], point: &Point3<f64>) -> (f64, bool) {
        let node = self.origin
            + Vector3::new(index[0] as f64, index[1] as f64, index[2] as f64) * self.cell;
        let (value, inside) =
            self.values[(index[0] * self.dims[1] + index[1]) * self.dims[2] + index[2]];
        let bound = (value - (point - node).norm()).max(0.0);
        (bound, bound > 0.0 && inside)
    }
}
