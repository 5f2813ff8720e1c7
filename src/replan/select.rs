//! The functional criterion f_g (eq. 9) and the choice of the best candidate.

use nalgebra::UnitVector3;

use super::candidate::{Candidate, Status};
use super::target::ReachTarget;
use crate::geometry::{Surflet, surflet_distance};
use crate::hand::{Hand, HandContact, Kinematics};

/// f_g (eq. 9) of a closed configuration (as of the last `kinematics.update`): for each target,
/// kappa times the surflet distance (eq. 2) between the warped surflet `(p_i, n_p_i)` and the
/// virtual surflet `(r_i, n_q_i)`: the reference point's position and the outward normal at the
/// contact its link made. A link without a contact gets the direction its reference point faces,
/// reversed (the normal a surface touching it there would have).
pub fn functional_distance(
    hand: &Hand,
    kinematics: &Kinematics,
    targets: &[ReachTarget],
    contacts: &[HandContact],
) -> f64 {
    targets
        .iter()
        .map(|t| {
            let r = &hand.reference_points[t.reference_point];
            let position = kinematics.point(r.link, &r.point);
            let normal = contacts
                .iter()
                .filter(|c| c.link == r.link)
                .min_by(|a, b| (a.point - position).norm().total_cmp(&(b.point - position).norm()))
                .map(|c| c.normal)
                .unwrap_or_else(|| {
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
