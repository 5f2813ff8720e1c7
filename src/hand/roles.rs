//! Roles of hand links, so that one recipe can name a contact for every hand: a finger by its
//! name (thumb, index, middle, ring, little) and a segment of it (proximal, medial, distal).
//!
//! Each finger of a hand description maps its segments to links: by default one segment per
//! closing joint, palm to tip (see `derived_segments`), the last one distal, the one before it
//! medial and the one before that proximal (a finger with two closing joints has no medial
//! segment); a description may name them instead (`segments = { distal = "link_3.0_tip" }`).

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

use super::anatomy::{Finger, Hand};
use super::model::HandModel;

/// A segment of a finger (a phalanx), palm to tip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Segment {
    /// The phalanx nearest the palm.
    Proximal,
    /// The middle phalanx.
    Medial,
    /// The fingertip's phalanx.
    Distal,
}

impl Segment {
    /// Every segment, palm to tip.
    pub const ALL: [Self; 3] = [Self::Proximal, Self::Medial, Self::Distal];

    /// The name in recipes and hand descriptions.
    pub fn name(self) -> &'static str {
        match self {
            Self::Proximal => "proximal",
            Self::Medial => "medial",
            Self::Distal => "distal",
        }
    }
}

impl fmt::Display for Segment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A word that names no segment.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown segment {0:?}; the segments are proximal, medial and distal")]
pub struct UnknownSegment(pub String);

impl FromStr for Segment {
    type Err = UnknownSegment;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|segment| segment.name() == s)
            .ok_or_else(|| UnknownSegment(s.into()))
    }
}

/// A link of a hand named by its role: a finger and a segment of it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Role {
    /// The finger's name, as the hand description names its fingers.
    pub finger: String,
    /// The segment.
    pub segment: Segment,
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.finger, self.segment)
    }
}

/// The default segment links of a finger, as [`Segment::ALL`] (`None` where the finger has too
/// few closing joints): one segment per closing joint, palm to tip, each the child link of the
/// last joint before the next closing joint (so a sideways joint that follows a flexion joint,
/// as in the LEAP hand's knuckles, belongs to the flexion joint's segment).
pub(super) fn derived_segments(
    model: &HandModel,
    joints: &[usize],
    closing: &[f64],
) -> [Option<usize>; 3] {
    let closing_at: Vec<usize> = (0..joints.len()).filter(|&i| closing[i] != 0.0).collect();
    let links: Vec<usize> = (0..closing_at.len())
        .map(|k| {
            let end = closing_at.get(k + 1).copied().unwrap_or(joints.len());
            model.joints[joints[end - 1]].child
        })
        .collect();
    let from_tip = |k: usize| links.len().checked_sub(k + 1).map(|i| links[i]);
    match links.len() {
        0 => [None; 3],
        1 => [None, None, from_tip(0)],
        2 => [from_tip(1), None, from_tip(0)],
        _ => [from_tip(2), from_tip(1), from_tip(0)],
    }
}

impl Finger {
    /// The link of `segment` of this finger, if it has one.
    pub fn segment_link(&self, segment: Segment) -> Option<usize> {
        self.segments[segment as usize]
    }
}

/// Where a role leads on a hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoleLink {
    /// The link that plays the role.
    Link(usize),
    /// The hand has no finger of that name (a four-finger hand has no little finger).
    NoFinger,
    /// The finger exists but has no such segment.
    NoSegment,
}

impl Hand {
    /// The link that plays `role` on this hand.
    pub fn role_link(&self, role: &Role) -> RoleLink {
        match self.fingers.iter().find(|f| f.name == role.finger) {
            None => RoleLink::NoFinger,
            Some(finger) => {
                finger.segment_link(role.segment).map_or(RoleLink::NoSegment, RoleLink::Link)
            }
        }
    }
}
