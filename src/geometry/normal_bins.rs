//! Surflets grouped by normal direction, each group with its own position k-d tree, so that the
//! surflet-distance search can bound the angle term as well as the position term.
//!
//! Normals are binned on a cube map: the dominant axis (6 faces) and a `GRID x GRID` grid on that
//! face. Each bin records the exact cone of its members' normals (centre and half-angle) and the
//! bounding box of their positions, which together bound eq. 2 from below for every member.

use kiddo::ImmutableKdTree;
use nalgebra::{Point3, UnitVector3, Vector3};

use super::bounds::Aabb;
use super::surflet::Surflet;

/// Grid cells per cube-map face edge: 6 * GRID^2 bins.
const GRID: usize = 2;

/// One bin: its members, their normal cone, their bounding box and a tree over their positions.
pub(super) struct NormalBin {
    /// Indices into the cloud of the members; tree item `i` is `members[i]`.
    pub members: Vec<u32>,
    /// Unit centre of the members' normal cone.
    pub axis: UnitVector3<f64>,
    /// Half-angle of the cone (rad): no member normal is farther than this from `axis`.
    pub half_angle: f64,
    /// Bounding box of the members' positions.
    pub bounds: Aabb,
    /// k-d tree over the members' positions.
    pub tree: ImmutableKdTree<f64, 3>,
}

impl NormalBin {
    /// A lower bound of eq. 2 from `query` to any member, and the smallest angle (rad) between
    /// the query normal and any member normal.
    #[inline]
    pub fn lower_bound(&self, query: &Surflet) -> (f64, f64) {
        let to_axis = query.normal.dot(&self.axis).clamp(-1.0, 1.0).acos();
        let theta = (to_axis - self.half_angle).max(0.0);
        let gap = distance_to_box(&query.point, &self.bounds);
        (gap * (0.25 + theta) + 0.01 * theta, theta)
    }
}

/// Groups `surflets` into non-empty normal bins.
pub(super) fn build(surflets: &[Surflet]) -> Vec<NormalBin> {
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); 6 * GRID * GRID];
    for (i, s) in surflets.iter().enumerate() {
        members[bin_of(&s.normal)].push(i as u32);
    }
    members
        .into_iter()
        .filter(|m| !m.is_empty())
        .map(|members| {
            let sum = members
                .iter()
                .fold(Vector3::zeros(), |a, &i| a + surflets[i as usize].normal.into_inner());
            // Members share a cube-map cell, which spans less than a hemisphere: the sum is not zero.
            let axis = UnitVector3::new_normalize(sum);
            let half_angle = members
                .iter()
                .map(|&i| surflets[i as usize].normal.dot(&axis).clamp(-1.0, 1.0).acos())
                .fold(0.0, f64::max)
                + 1e-12;
            let positions: Vec<[f64; 3]> =
                members.iter().map(|&i| surflets[i as usize].point.coords.into()).collect();
            let bounds = Aabb::from_points(members.iter().map(|&i| &surflets[i as usize].point))
                .expect("the bin is not empty");
            let tree =
                ImmutableKdTree::new_from_slice(&positions).expect("finite, non-empty points");
            NormalBin { members, axis, half_angle, bounds, tree }
        })
        .collect()
}

/// The cube-map cell of a unit normal.
fn bin_of(n: &UnitVector3<f64>) -> usize {
    let a = n.abs();
    let (axis, u, v) = if a.x >= a.y && a.x >= a.z {
        (0, n.y / a.x, n.z / a.x)
    } else if a.y >= a.z {
        (1, n.x / a.y, n.z / a.y)
    } else {
        (2, n.x / a.z, n.y / a.z)
    };
    let face = 2 * axis + usize::from(n[axis] < 0.0);
    let cell = |t: f64| (((t + 1.0) * 0.5 * GRID as f64) as usize).min(GRID - 1);
    (face * GRID + cell(u)) * GRID + cell(v)
}

/// Euclidean distance from a point to a box (0 inside).
#[inline]
fn distance_to_box(p: &Point3<f64>, b: &Aabb) -> f64 {
    let below = b.min - p;
    let above = p - b.max;
    below.sup(&above).sup(&Vector3::zeros()).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_direction_has_a_bin_and_opposites_differ() {
        for n in [
            Vector3::x(),
            -Vector3::x(),
            Vector3::new(0.3, -0.9, 0.1),
            Vector3::new(-1.0, -1.0, -1.0),
        ] {
            let n = UnitVector3::new_normalize(n);
            let (b, opposite) = (bin_of(&n), bin_of(&-n));
            assert!(b < 6 * GRID * GRID && opposite < 6 * GRID * GRID);
            assert_ne!(b, opposite);
        }
    }

    #[test]
    fn the_lower_bound_never_exceeds_a_members_distance() {
        let surflets: Vec<_> = (0..500)
            .map(|i| {
                let t = i as f64;
                Surflet::new(
                    Point3::new((t * 0.37).sin(), (t * 0.11).cos(), (t * 0.07).sin()) * 0.1,
                    UnitVector3::new_normalize(Vector3::new(
                        (t * 1.3).sin(),
                        (t * 2.9).cos(),
                        (t * 0.5).sin(),
                    )),
                )
            })
            .collect();
        let query = Surflet::new(Point3::new(0.05, 0.0, 0.02), Vector3::y_axis());
        for bin in build(&surflets) {
            let (bound, _) = bin.lower_bound(&query);
            for &i in &bin.members {
                assert!(bound <= query.distance(&surflets[i as usize]) + 1e-12);
            }
        }
    }
}
