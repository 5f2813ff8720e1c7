//! What a hand is once described: its kinematic model, palm (and the palm's reference point,
//! for recipes that name the palm), fingers (joint chains with closing directions and segments),
//! open configuration and reference points. Read by the description's loader
//! (`description.rs`), which builds it, and by the roles (`roles.rs`), which name its links.

use nalgebra::{Point3, UnitVector3};
use serde::Serialize;

use super::model::HandModel;

/// A finger: its joints from the palm outwards and the direction each closes in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finger {
    /// The finger's name.
    pub name: String,
    /// Indices into `HandModel::joints`, palm to tip.
    pub joints: Vec<usize>,
    /// For each joint, +1 or -1 if increasing it closes the finger, 0 if it does not take part.
    pub closing: Vec<f64>,
    /// The link of each segment ([`Segment::ALL`](super::Segment::ALL) order: proximal, medial, distal), if the
    /// finger has it (see [`Hand::role_link`](Hand::role_link)).
    pub segments: [Option<usize>; 3],
}

/// A point on a link's palmar surface with its inward (towards the grasped object) normal and
/// its weight kappa, in the link frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReferencePoint {
    /// Index of the link.
    pub link: usize,
    /// The point in the link frame (m).
    pub point: Point3<f64>,
    /// The unit normal in the link frame, pointing away from the hand towards the object.
    pub normal: UnitVector3<f64>,
    /// The weight kappa of eqs. 7 and 9.
    pub weight: f64,
}

/// A hand: its kinematic model and its description.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hand {
    /// The kinematic tree.
    pub model: HandModel,
    /// Index of the palm link.
    pub palm: usize,
    /// The fingers.
    pub fingers: Vec<Finger>,
    /// The open (pre-grasp) configuration, in q order.
    pub open: Vec<f64>,
    /// The reference points.
    pub reference_points: Vec<ReferencePoint>,
    /// Link pairs never checked for self-collision (besides neighbours), from the description's
    /// `self_collision_ignore = [["link_a", "link_b"], ...]`.
    pub self_collision_ignore: Vec<(usize, usize)>,
    /// The direction the open hand approaches an object in (hand frame, unit): the palm's
    /// normal, out of the palm towards where the fingers close. The description's `approach`
    /// key, or derived from the proximal links' reference points (see the description loader).
    pub approach: UnitVector3<f64>,
    /// The palm's reference point: the middle of the palm's face that looks along `approach`,
    /// derived from the palm's collision shapes. Not among `reference_points`, which eqs. 7 and
    /// 9 read: as in the paper, the palm has no reference point there (unless a description
    /// lists one), so a warped palm contact is no reach target. Authoring reaches for it where a
    /// recipe names the palm, through [`Hand::with_palm_reference`].
    pub palm_point: ReferencePoint,
}

impl Hand {
    /// This hand with its palm's reference point ([`Hand::palm_point`]) among its reference
    /// points, so that a reach target can name the palm (a power grasp's recipe does); a hand
    /// whose description lists a reference point on the palm keeps that one instead.
    pub fn with_palm_reference(&self) -> Hand {
        let mut hand = self.clone();
        if !hand.reference_points.iter().any(|r| r.link == hand.palm) {
            hand.reference_points.push(hand.palm_point);
        }
        hand
    }
}
