//! The approach to contact: the open hand, freed of collision, moves straight along its approach
//! direction ([`Hand::approach`], the palm's normal) until a link touches the object, so that a
//! power grasp's palm and proximal links meet the object before the fingers close round it.
//!
//! This is GraspIt!'s `Hand::approachToContact` as its strict auto-grasp energy uses it (up to
//! 30 mm, backing off when nothing is touched) and OpenRAVE grasper's `_MoveStraight`: the whole
//! hand translates, the joints keep their values, and the motion stops at the first touch of
//! any link (the palm, a proximal link, or a fingertip of an extended finger: nothing passes
//! through the object). Motion is by conservative advancement, as in closing: a translation
//! moves every point of the hand at the same speed, so each step is as long as the nearest
//! link's gap allows, and no link passes through the surface however thin it is.

use nalgebra::{Isometry3, Translation3};

use super::Hand;
use super::collision::{HandShapes, ObjectCollider, link_clearance, link_distance};
use super::kinematics::Kinematics;

/// Settings of [`approach_to_contact`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ApproachConfig {
    /// The farthest the hand moves (m). Default 0.03, GraspIt!'s strict auto-grasp energy's
    /// 30 mm.
    pub max_distance: f64,
    /// A link touches once it is closer than this (m). Default 0.5 mm, the closing's contact
    /// distance.
    pub contact_distance: f64,
    /// The most steps. Default 100.
    pub max_steps: usize,
}

impl Default for ApproachConfig {
    fn default() -> Self {
        Self { max_distance: 0.03, contact_distance: 5e-4, max_steps: 100 }
    }
}

/// The result of [`approach_to_contact`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// The hand pose where the approach stopped (the start where nothing was touched).
    pub pose: Isometry3<f64>,
    /// How far the hand moved (m); 0 where nothing was touched (the hand backs off).
    pub distance: f64,
    /// The link that touched first, if one did within `max_distance`.
    pub touched: Option<usize>,
}

/// Moves the hand at `pose` (hand frame to object frame) with joints `q` along its approach
/// direction until a link is within `config.contact_distance` of `object`, at most
/// `config.max_distance`. A hand already touching stays where it is (distance 0, its link
/// touched); one that touches nothing within the distance backs off to `pose` (`touched` is
/// `None`), as GraspIt! does.
pub fn approach_to_contact(
    hand: &Hand,
    shapes: &HandShapes,
    object: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
    config: &ApproachConfig,
    kinematics: &mut Kinematics,
) -> Approach {
    let direction = pose.rotation * hand.approach.into_inner();
    let links: Vec<usize> =
        (0..hand.model.links.len()).filter(|&l| !shapes.of_link(l).is_empty()).collect();
    let exact_below = 4.0 * config.contact_distance;
    let mut travelled = 0.0;
    for step in 0..config.max_steps {
        let at = Translation3::from(direction * travelled) * pose;
        kinematics.update(&hand.model, &at, q);
        // The nearest link and its gap: exact near the surface, a lower bound farther away.
        let (link, gap) = links
            .iter()
            .map(|&l| {
                let gap = if step == 0 {
                    link_distance(shapes, kinematics, object, l, exact_below)
                } else {
                    link_clearance(shapes, kinematics, object, l, exact_below)
                };
                (l, gap)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((hand.palm, f64::INFINITY));
        if gap < config.contact_distance {
            return Approach { pose: at, distance: travelled, touched: Some(link) };
        }
        let room = config.max_distance - travelled;
        if room <= 0.0 {
            break;
        }
        travelled += (gap - 0.25 * config.contact_distance).min(room);
    }
    Approach { pose: *pose, distance: 0.0, touched: None }
}
