//! Contacts into the canonical frame, through an instance's ground truth.

use super::verdict::CanonicalContact;
use crate::datasets::GroundTruth;
use crate::hand::Hand;
use crate::replan::CandidateContact;
use crate::warp::SourceContact;

/// A candidate's contacts in the canonical frame (weight 1 each).
pub fn canonical_contacts(
    hand: &Hand,
    truth: &GroundTruth,
    contacts: &[CandidateContact],
) -> Vec<CanonicalContact> {
    contacts
        .iter()
        .map(|c| {
            let (part, canonical) = truth.canonical_near(&c.point);
            CanonicalContact {
                link: hand.model.links[c.link].clone(),
                canonical,
                part,
                weight: 1.0,
            }
        })
        .collect()
}

/// A source grasp's weighted contacts in the canonical frame; contacts without a link are left
/// out (the judge matches by link).
pub fn canonical_source_contacts(
    truth: &GroundTruth,
    contacts: &[SourceContact],
) -> Vec<CanonicalContact> {
    contacts
        .iter()
        .filter_map(|c| {
            let link = c.link.clone()?;
            let (part, canonical) = truth.canonical_near(&c.point);
            Some(CanonicalContact { link, canonical, part, weight: c.weight })
        })
        .collect()
}
