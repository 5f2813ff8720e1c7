//! Grids over the object's bounding box: the layout they share, and the coarse grid of lower
//! bounds of the distance to the surface, for O(1) bounds in conservative advancement far from
//! the surface.

use nalgebra::{Point3, Vector3};

/// Where the nodes of a grid over a box lie and how they are numbered: `dims` nodes per axis,
/// `cell` (m) apart from `origin`, numbered x-major.
#[derive(Debug, Clone)]
pub(crate) struct GridLayout {
    origin: Point3<f64>,
    cell: f64,
    dims: [usize; 3],
}

impl GridLayout {
    /// Nodes over `lo..hi` grown by `margin` (m), with the cell (m) that `cell` chooses for the
    /// grown box's size.
    pub(crate) fn new(
        lo: Point3<f64>,
        hi: Point3<f64>,
        margin: f64,
        cell: impl FnOnce(&Vector3<f64>) -> f64,
    ) -> Self {
        let origin = lo - Vector3::repeat(margin);
        let size = hi - lo + Vector3::repeat(2.0 * margin);
        let cell = cell(&size);
        let dims = [0, 1, 2].map(|k| (size[k] / cell).ceil() as usize + 1);
        Self { origin, cell, dims }
    }

    /// The number of nodes.
    pub(crate) fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// The node `index` (object frame, m).
    pub(crate) fn node(&self, index: [usize; 3]) -> Point3<f64> {
        self.origin + Vector3::new(index[0] as f64, index[1] as f64, index[2] as f64) * self.cell
    }

    /// The number of node `index`, in `0..len()`.
    pub(crate) fn flat(&self, index: [usize; 3]) -> usize {
        (index[0] * self.dims[1] + index[1]) * self.dims[2] + index[2]
    }

    /// The node nearest to `point`; `None` outside the grid.
    pub(crate) fn nearest(&self, point: &Point3<f64>) -> Option<[usize; 3]> {
        let local = (point - self.origin) / self.cell;
        let mut index = [0; 3];
        for k in 0..3 {
            let n = local[k].round();
            if n < 0.0 || n >= self.dims[k] as f64 {
                return None;
            }
            index[k] = n as usize;
        }
        Some(index)
    }

    /// The lowest corner of the cell holding `point` and where in the cell the point lies
    /// (each coordinate in `0..=1`); `None` outside the grid.
    pub(crate) fn cell_position(&self, point: &Point3<f64>) -> Option<([usize; 3], Vector3<f64>)> {
        let local = (point - self.origin) / self.cell;
        let mut low = [0; 3];
        let mut within = Vector3::zeros();
        for k in 0..3 {
            let n = local[k].floor();
            if !(n >= 0.0 && n + 1.0 < self.dims[k] as f64) {
                return None;
            }
            low[k] = n as usize;
            within[k] = local[k] - n;
        }
        Some((low, within))
    }

    /// The distance between neighbouring nodes (m).
    pub(crate) fn cell(&self) -> f64 {
        self.cell
    }

    /// The lowest corner of the cell holding `point` and, bit k set where the point lies in the
    /// upper half of the cell along axis k, which corner is nearest; `None` outside the grid.
    pub(crate) fn cell_of(&self, point: &Point3<f64>) -> Option<([usize; 3], usize)> {
        let (low, within) = self.cell_position(point)?;
        let near = (0..3).filter(|&k| within[k] > 0.5).fold(0, |bits, k| bits | 1 << k);
        Some((low, near))
    }
}

/// Lower bounds (m) of the distance from grid nodes to the surface, and whether each node is
/// inside, over the object's bounding box grown by a margin. The distance to the surface is
/// 1-Lipschitz, so a node's value minus the distance to the node bounds it from below anywhere;
/// where that bound is positive, no surface separates the point from the node, so it is on the
/// node's side.
#[derive(Debug, Clone)]
pub(crate) struct DistanceGrid {
    layout: GridLayout,
    values: Vec<(f64, bool)>,
}

/// What the coarse grid asks of the object at its nodes.
pub(crate) trait GridOracle {
    /// What the bounds of one node tell of its neighbour's, to speed the search there.
    type Hint: Copy;
    /// Bounds (m) of the distance from `node` to the surface, a lower and an upper one, and
    /// the hint they leave for the next node. `hint` is the previous node's (one cell away),
    /// where there is one; the bounds must not depend on it.
    fn bounds(&self, node: &Point3<f64>, hint: Option<Self::Hint>) -> (f64, f64, Self::Hint);
    /// Whether `node` is inside, given that the surface lies within `reach` (m) of it.
    fn inside(&self, node: &Point3<f64>, reach: f64) -> bool;
    /// Whether the surface is closed, so that two points with no surface between them are on
    /// the same side and a node may take its side from a neighbour.
    fn closed(&self) -> bool;
}

impl DistanceGrid {
    /// A grid over `lo..hi` grown by `margin` (m), about 48 cells along the box's diagonal and
    /// no finer than 2 mm, with `oracle`'s lower bound at each node and, where that is positive,
    /// the node's side. On a closed surface a node takes its side from an earlier neighbour
    /// when the ball of either one's lower bound holds the other (no surface lies between
    /// them), and asks the oracle only otherwise: that skips the inside test at most nodes far
    /// from the surface, the slowest ones, with the same answer.
    pub(crate) fn new(
        lo: Point3<f64>,
        hi: Point3<f64>,
        margin: f64,
        oracle: &impl GridOracle,
    ) -> Self {
        let layout = GridLayout::new(lo, hi, margin, |size| (size.norm() / 48.0).max(0.002));
        let [ni, nj, nk] = layout.dims;
        let cell = layout.cell;
        let mut values: Vec<(f64, bool)> = Vec::with_capacity(layout.len());
        let mut hint = None;
        for i in 0..ni {
            for j in 0..nj {
                for k in 0..nk {
                    let node = layout.node([i, j, k]);
                    // The previous node (along k) lies one cell away.
                    let (bound, far, next) = oracle.bounds(&node, hint.filter(|_| k > 0));
                    hint = Some(next);
                    // The side from an earlier neighbour with no surface between the two.
                    let carried = || {
                        let earlier = [
                            i.checked_sub(1).map(|i| [i, j, k]),
                            j.checked_sub(1).map(|j| [i, j, k]),
                            k.checked_sub(1).map(|k| [i, j, k]),
                        ];
                        earlier.into_iter().flatten().find_map(|index| {
                            let (other, side) = values[layout.flat(index)];
                            (other > 0.0 && other.max(bound) > cell).then_some(side)
                        })
                    };
                    let inside = bound > 0.0
                        && oracle
                            .closed()
                            .then(carried)
                            .flatten()
                            .unwrap_or_else(|| oracle.inside(&node, far));
                    values.push((bound, inside));
                }
            }
        }
        Self { layout, values }
    }

    /// Every node's lower bound and side, in node order.
    #[cfg(test)]
    pub(crate) fn values(&self) -> &[(f64, bool)] {
        &self.values
    }

    /// A lower bound of the distance from `point` to the surface and, where it is positive,
    /// whether `point` is inside, from the node nearest to it; `None` outside the grid.
    pub(crate) fn nearest_node_bound(&self, point: &Point3<f64>) -> Option<(f64, bool)> {
        let index = self.layout.nearest(point)?;
        let (value, inside) = self.values[self.layout.flat(index)];
        let bound = (value - (point - self.layout.node(index)).norm()).max(0.0);
        Some((bound, bound > 0.0 && inside))
    }
}
