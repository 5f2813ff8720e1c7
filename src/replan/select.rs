//! The functional criterion f_g (eq. 9) and the choice of the best candidate.

use nalgebra::{Point3, UnitVector3};
use serde::{Deserialize, Serialize};

use super::candidate::{Candidate, Status};
use super::target::ReachTarget;
use crate::geometry::{Surflet, surflet_distance};
use crate::hand::{Hand, HandContact, Kinematics};

/// Where f_g (eq. 9) measures a hand link's side of each target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Selection {
    /// Eq. 9 as printed: the link's reference point r_i (the centre of the link), with the
    /// normal at the link's contact nearest to it. The default.
    #[default]
    Reference,
    /// The link's contact nearest to the warped point, with its normal, where the link touches
    /// the object (the paper's text: f_g "compares the contact points for the candidate grasps
    /// with the points coming from the warping process"); the reference point as in eq. 9 where
    /// it does not.
    Contacts,
}

impl std::str::FromStr for Selection {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "reference" => Ok(Self::Reference),
            "contacts" => Ok(Self::Contacts),
            _ => Err(format!("{s:?}: expected reference or contacts")),
        }
    }
}

/// f_g (eq. 9) of a closed configuration (as of the last `kinematics.update`): for each target,
/// kappa times the surflet distance (eq. 2) between the warped surflet `(p_i, n_p_i)` and a
/// virtual surflet on the hand, placed as `selection` says: by default the reference point's
/// position `r_i` and the outward normal `n_q_i` at the contact its link made. A link without a
/// contact gets its reference point and the direction that point faces, reversed (the normal a
/// surface touching it there would have).
pub fn functional_distance(
    hand: &Hand,
    kinematics: &Kinematics,
    targets: &[ReachTarget],
    contacts: &[HandContact],
    selection: Selection,
) -> f64 {
    targets
        .iter()
        .map(|t| {
            let r = &hand.reference_points[t.reference_point];
            let reference = kinematics.point(r.link, &r.point);
            let nearest_to = |to: &Point3<f64>| {
                contacts
                    .iter()
                    .filter(|c| c.link == r.link)
                    .min_by(|a, b| (a.point - to).norm().total_cmp(&(b.point - to).norm()))
            };
            let (position, contact) = match selection {
                Selection::Reference => (reference, nearest_to(&reference)),
                Selection::Contacts => match nearest_to(&t.point) {
                    Some(c) => (c.point, Some(c)),
                    None => (reference, None),
                },
            };
            let normal = contact.map(|c| c.normal).unwrap_or_else(|| {
                UnitVector3::new_normalize(
                    -(kinematics.link_pose(r.link).rotation * r.normal.into_inner()),
                )
            });
            t.weight
                * surflet_distance(
                    &Surflet::new(t.point, t.normal),
                    &Surflet::new(position, normal),
                )
        })
        .sum()
}

/// The index of the valid (status ok) candidate with the lowest f_g; ties go to the earlier one.
pub fn best_candidate(candidates: &[Candidate]) -> Option<usize> {
    candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| c.status == Status::Ok)
        .min_by(|(i, a), (j, b)| a.f_g.total_cmp(&b.f_g).then(i.cmp(j)))
        .map(|(i, _)| i)
}
