//! Whether a configuration of the hand penetrates itself: the check `warpgrasp hand` runs on the
//! open configuration (which must be free of self-collision for collision removal to start from
//! it), by the link pairs and exact queries the replanner uses.

use nalgebra::Isometry3;
use serde::Serialize;

use super::anatomy::Hand;
use super::collision::{HandShapes, self_penetrations};
use super::kinematics::Kinematics;
use crate::error::Result;

/// Two links of the hand that overlap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SelfCollision {
    /// The penetrating link's name.
    pub link: String,
    /// The other link's name.
    pub other: String,
    /// How deep (m).
    pub depth: f64,
}

/// The self-collisions of `hand` at joints `q` deeper than `tolerance` (m), between the link
/// pairs its collision pairs check (the hand pose does not matter).
pub fn self_collisions(hand: &Hand, q: &[f64], tolerance: f64) -> Result<Vec<SelfCollision>> {
    let shapes = HandShapes::new(hand)?;
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), q);
    let mut found = Vec::new();
    self_penetrations(&shapes, &kinematics, tolerance, &mut found);
    let name = |link: usize| hand.model.links[link].clone();
    Ok(found
        .iter()
        .map(|p| SelfCollision {
            link: name(p.link),
            other: name(p.other.map_or(0, |o| o.0)),
            depth: p.depth,
        })
        .collect())
}
