//! A fine grid of distances to the object's surface whose nodes are computed on first use, so
//! point queries far from any surface can be proved empty without parry, or answered
//! approximately by interpolation.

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

    /// Where the nodes lie.
    #[cfg(test)]
    pub(crate) fn layout(&self) -> &GridLayout {
        &self.layout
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

    /// The trilinear interpolation at `point` of the node values that `value(node)` gives (on
    /// first use), and its gradient (per m); `None` outside the grid or where a corner of the
    /// point's cell has no finite value (the function returns NaN where it does not know).
    pub(crate) fn interpolate(
        &self,
        point: &Point3<f64>,
        value: impl Fn(&Point3<f64>) -> f64,
    ) -> Option<(f64, Vector3<f64>)> {
        let (low, t) = self.layout.cell_position(point)?;
        let corner = |c: usize| {
            let index = [0, 1, 2].map(|k| low[k] + (c >> k & 1));
            self.value(index, &self.layout.node(index), &value)
        };
        let v: [f64; 8] = std::array::from_fn(corner);
        if v.iter().any(|x| !x.is_finite()) {
            return None;
        }
        // Along x first (corner bit 0), then y, then z; the gradient by the product rule.
        let lerp = |a: f64, b: f64, s: f64| a + (b - a) * s;
        let x: [f64; 4] = std::array::from_fn(|i| lerp(v[2 * i], v[2 * i + 1], t.x));
        let dx: [f64; 4] = std::array::from_fn(|i| v[2 * i + 1] - v[2 * i]);
        let (y0, y1) = (lerp(x[0], x[1], t.y), lerp(x[2], x[3], t.y));
        let (dx0, dx1) = (lerp(dx[0], dx[1], t.y), lerp(dx[2], dx[3], t.y));
        let (dy0, dy1) = (x[1] - x[0], x[3] - x[2]);
        let gradient = Vector3::new(lerp(dx0, dx1, t.z), lerp(dy0, dy1, t.z), y1 - y0);
        Some((lerp(y0, y1, t.z), gradient / self.layout.cell()))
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

    #[test]
    fn interpolation_is_exact_for_trilinear_functions_and_close_for_a_sphere() {
        let grid =
            LazyGrid::new(Point3::new(-0.1, -0.1, -0.1), Point3::new(0.1, 0.1, 0.1), 0.02, |_| {
                0.004
            });
        // A trilinear function is reproduced exactly, gradient included.
        let f = |p: &Point3<f64>| 0.3 + 2.0 * p.x - p.y + 0.5 * p.z + 7.0 * p.x * p.y * p.z;
        let gradient = |p: &Point3<f64>| {
            Vector3::new(2.0 + 7.0 * p.y * p.z, -1.0 + 7.0 * p.x * p.z, 0.5 + 7.0 * p.x * p.y)
        };
        for i in 0..500 {
            let t = i as f64;
            let p = Point3::new((t * 0.37).sin(), (t * 0.71).cos(), (t * 0.13).sin()) * 0.11;
            let (value, slope) = grid.interpolate(&p, f).unwrap();
            assert!((value - f(&p)).abs() < 1e-12, "{value} {}", f(&p));
            assert!((slope - gradient(&p)).norm() < 1e-9, "{slope} {}", gradient(&p));
        }
        // The signed distance to a sphere of radius 5 cm, 4 mm cells: within 0.2 mm, and the
        // gradient within 5 degrees of the radial direction, from 5 mm to 2 cm off the surface
        // (the error of a trilinear cell is about its size squared times the curvature / 8).
        let sphere =
            LazyGrid::new(Point3::new(-0.1, -0.1, -0.1), Point3::new(0.1, 0.1, 0.1), 0.02, |_| {
                0.004
            });
        let signed = |p: &Point3<f64>| p.coords.norm() - 0.05;
        for i in 0..500 {
            let t = i as f64;
            let direction =
                Vector3::new((t * 0.37).sin(), (t * 0.71).cos(), (t * 0.13).sin()).normalize();
            let r = 0.05
                + if i % 2 == 0 { 1.0 } else { -1.0 } * (0.005 + 0.015 * (t * 0.29).sin().abs());
            let p = Point3::from(direction * r);
            let (value, slope) = sphere.interpolate(&p, signed).unwrap();
            assert!((value - signed(&p)).abs() < 2e-4, "{value} {}", signed(&p));
            assert!(slope.normalize().dot(&direction) > 5f64.to_radians().cos(), "{slope}");
        }
        // Unknown corners and points outside the grid give nothing.
        assert!(grid.interpolate(&Point3::new(0.5, 0.0, 0.0), f).is_none());
        let unknown = |p: &Point3<f64>| if p.x > 0.05 { f64::NAN } else { 0.0 };
        let fresh =
            LazyGrid::new(Point3::new(-0.1, -0.1, -0.1), Point3::new(0.1, 0.1, 0.1), 0.02, |_| {
                0.004
            });
        assert!(fresh.interpolate(&Point3::new(0.06, 0.0, 0.0), unknown).is_none());
        assert!(fresh.interpolate(&Point3::new(0.0, 0.0, 0.0), unknown).is_some());
    }
}
