//! The judge for objects without a template: part labels on the target's vertices, and the
//! check that every key contact of the source grasp lies on its part (no correspondence, so no
//! canonical distances and no functional verdict).

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;

use super::KeyContact;
use crate::geometry::Mesh;

/// A mesh's per-vertex part labels, indexed for lookups by position (object frame).
pub struct PartMap {
    tree: ImmutableKdTree<f64, 3>,
    parts: Vec<usize>,
}

impl std::fmt::Debug for PartMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PartMap").field("vertices", &self.parts.len()).finish()
    }
}

impl PartMap {
    /// The labels of `mesh`'s `part` attribute (part indices), if it has one.
    pub fn new(mesh: &Mesh) -> Option<Self> {
        let parts: Vec<usize> = mesh.attribute("part")?.iter().map(|&p| p as usize).collect();
        let points: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| p.coords.into()).collect();
        let tree = ImmutableKdTree::new_from_slice(&points).ok()?;
        Some(Self { tree, parts })
    }

    /// The part at a surface point: that of the nearest vertex (on a 16k-face scan, within a
    /// few millimetres of the point).
    pub fn part_at(&self, point: &Point3<f64>) -> usize {
        let nearest =
            self.tree.query(&point.coords.into()).nearest_one::<SquaredEuclidean<f64>>().execute();
        self.parts[nearest.item as usize]
    }

    /// Whether every key contact has a contact of the judged grasp (`contacts`: link name and
    /// surface point) on its link and on its part.
    pub fn keys_on_parts<'a>(
        &self,
        keys: &[KeyContact],
        contacts: impl Iterator<Item = (&'a str, Point3<f64>)> + Clone,
    ) -> bool {
        keys.iter().all(|key| {
            contacts
                .clone()
                .any(|(link, point)| link == key.link && self.part_at(&point) == key.part)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RawMesh;

    /// A unit square in z = 0 split into two triangles, its left vertices part 0, right part 1.
    fn square() -> Mesh {
        let mut raw = RawMesh {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            faces: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        };
        raw.attributes.insert("part".into(), vec![0.0, 1.0, 1.0, 0.0]);
        raw.into_mesh().unwrap()
    }

    #[test]
    fn keys_hold_only_on_their_link_and_part() {
        let map = PartMap::new(&square()).unwrap();
        assert_eq!(map.part_at(&Point3::new(0.1, 0.2, 0.0)), 0);
        assert_eq!(map.part_at(&Point3::new(0.9, 0.8, 0.0)), 1);
        let keys = [KeyContact { link: "index".into(), part: 1 }];
        let on = [("index", Point3::new(0.95, 0.1, 0.0)), ("thumb", Point3::new(0.1, 0.1, 0.0))];
        assert!(map.keys_on_parts(&keys, on.iter().copied()));
        let wrong_part = [("index", Point3::new(0.05, 0.9, 0.0))];
        assert!(!map.keys_on_parts(&keys, wrong_part.iter().copied()));
        let wrong_link = [("thumb", Point3::new(0.95, 0.1, 0.0))];
        assert!(!map.keys_on_parts(&keys, wrong_link.iter().copied()));
    }
}
