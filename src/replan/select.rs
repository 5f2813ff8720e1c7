//! The selection score (f_g of eq. 9, or the capped distances to the actual contacts) and the
//! choice of the best candidate.

use nalgebra::{Point3, UnitVector3};
use serde::{Deserialize, Serialize};

use super::candidate::{Candidate, Status};
use super::target::ReachTarget;
use crate::geometry::{Surflet, surflet_distance};
use crate::hand::{Hand, HandContact, Kinematics};

/// How candidates are scored against the warped contacts: the paper's f_g (eq. 9), or the
/// distances from the warped contacts to the links' actual contacts, capped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Selection {
    /// Eq. 9 as printed: per target, the surflet distance from the warped contact to the
    /// link's reference point r_i (the centre of the link), with the normal at the link's
    /// contact nearest to it.
    Reference,
    /// Per target, the distance (m) from the warped contact to the nearest contact of the same
    /// link, capped at [`CONTACT_RADIUS`] (also the cost of a link that touches nothing), times
    /// kappa. A contact within the cap counts by how near it is; one beyond it, or a finger
    /// that misses, costs the same whatever it does elsewhere, so one stray contact cannot
    /// outweigh the others as it can in eq. 9's sum. The default: chosen on the development set
    /// (`scripts/selection-dev.sh`), where it selects 47 functional grasps of 60 against eq. 9's
    /// 34 (both with [`Pregrasp::Preshaped`](super::Pregrasp::Preshaped)).
    #[default]
    Contacts,
}

/// The cap of [`Selection::Contacts`] (m): chosen on the development set
/// (`scripts/selection-dev.sh`) among 10, 15 and 20 mm.
pub const CONTACT_RADIUS: f64 = 0.02;

impl Selection {
    /// Every selection rule.
    pub const ALL: [Self; 2] = [Self::Reference, Self::Contacts];

    /// The name the manifest, the command line and the database's metadata use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Reference => "reference",
            Self::Contacts => "contacts",
        }
    }
}

impl std::str::FromStr for Selection {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// The score of a closed configuration (as of the last `kinematics.update`) that the selection
/// minimises, as `selection` says. With [`Selection::Reference`], f_g (eq. 9): for each
/// target, kappa times the surflet distance (eq. 2) between the warped surflet `(p_i, n_p_i)`
/// and the virtual surflet `(r_i, n_q_i)`: the reference point's position and the outward
/// normal at the contact its link made. A link without a contact gets the direction its reference point faces, reversed
/// (the normal a surface touching it there would have).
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
            let nearest_to = |to: &Point3<f64>| {
                contacts
                    .iter()
                    .filter(|c| c.link == r.link)
                    .min_by(|a, b| (a.point - to).norm().total_cmp(&(b.point - to).norm()))
            };
            let cost = match selection {
                Selection::Reference => {
                    let position = kinematics.point(r.link, &r.point);
                    let normal = nearest_to(&position).map(|c| c.normal).unwrap_or_else(|| {
                        UnitVector3::new_normalize(
                            -(kinematics.link_pose(r.link).rotation * r.normal.into_inner()),
                        )
                    });
                    surflet_distance(
                        &Surflet::new(t.point, t.normal),
                        &Surflet::new(position, normal),
                    )
                }
                Selection::Contacts => nearest_to(&t.point)
                    .map_or(CONTACT_RADIUS, |c| (c.point - t.point).norm().min(CONTACT_RADIUS)),
            };
            t.weight * cost
        })
        .sum()
}

/// The selection's order of two candidates at indices `i` and `j`: lower f_g first, ties to the
/// earlier one.
fn by_selection((i, a): (usize, &Candidate), (j, b): (usize, &Candidate)) -> std::cmp::Ordering {
    a.f_g.total_cmp(&b.f_g).then(i.cmp(&j))
}

/// The index of the valid (status ok) candidate with the lowest f_g; ties go to the earlier one.
pub fn best_candidate<'a>(candidates: impl IntoIterator<Item = &'a Candidate>) -> Option<usize> {
    candidates
        .into_iter()
        .enumerate()
        .filter(|(_, c)| c.status == Status::Ok)
        .min_by(|&a, &b| by_selection(a, b))
        .map(|(i, _)| i)
}

/// The indices of the valid (status ok) candidates in the selection's order, best first (the
/// first is [`best_candidate`]).
pub fn selection_order<'a>(candidates: impl IntoIterator<Item = &'a Candidate>) -> Vec<usize> {
    let mut valid: Vec<(usize, &Candidate)> =
        candidates.into_iter().enumerate().filter(|(_, c)| c.status == Status::Ok).collect();
    valid.sort_by(|&a, &b| by_selection(a, b));
    valid.into_iter().map(|(i, _)| i).collect()
}
