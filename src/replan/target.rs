//! Reach targets: the warped contacts that the optimiser pulls the hand's reference points to.

use nalgebra::{Point3, UnitVector3};
use serde::Serialize;

use crate::hand::Hand;
use crate::warp::{Variant, WarpResult};

/// A warped contact paired with the hand reference point that should reach it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReachTarget {
    /// The target point p_i (object frame, m).
    pub point: Point3<f64>,
    /// The object's outward normal n_p_i there.
    pub normal: UnitVector3<f64>,
    /// The reference point r_i (index into `Hand::reference_points`).
    pub reference_point: usize,
    /// The weight kappa_i.
    pub weight: f64,
}

/// The targets of one contact variant: each warped contact's chosen alternative, paired with the
/// first reference point of the link that touched it at the source. Contacts on links without
/// reference points (the palm, as in the paper) or without a known link are left out.
pub fn variant_targets(hand: &Hand, warp: &WarpResult, variant: &Variant) -> Vec<ReachTarget> {
    warp.contacts
        .iter()
        .zip(&variant.choices)
        .filter_map(|(contact, &choice)| {
            let link = hand.model.link(contact.link.as_deref()?)?;
            let reference_point = hand.reference_points.iter().position(|r| r.link == link)?;
            let alternative = contact.alternatives.get(choice)?;
            Some(ReachTarget {
                point: alternative.point,
                normal: alternative.normal,
                reference_point,
                weight: contact.weight,
            })
        })
        .collect()
}
