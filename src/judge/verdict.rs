//! The automatic functional judge: does a grasp touch the object where a reference grasp does?
//!
//! Both grasps' contacts are mapped into the category's canonical frame through the ground truth
//! each dataset instance carries (`datasets::GroundTruth`). For each weighted reference contact,
//! the judge looks for a contact of the judged grasp on the same hand link and measures the
//! canonical distance between them. The grasp is functional when the contacts matched within
//! `radius` carry at least `min_share` of the reference weight, and every key contact (a link
//! that must touch a given part, such as the index fingertip on a drill's trigger) touches that
//! part. For a category with a rotational symmetry (a bottle, a shovel handle's half turn) the
//! judged grasp is compared under each turn of the symmetry and the best verdict stands: grasps
//! that differ by such a turn are the same grasp.

use nalgebra::{Point3, Rotation3};
use serde::Serialize;

/// The judge's thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JudgeConfig {
    /// A contact matches its reference when they are this close in the canonical frame (m).
    /// Default 0.015.
    pub radius: f64,
    /// The share of the reference weight that must match. Default 0.5.
    pub min_share: f64,
}

impl Default for JudgeConfig {
    fn default() -> Self {
        Self { radius: 0.015, min_share: 0.5 }
    }
}

/// A contact mapped into the canonical frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CanonicalContact {
    /// The hand link that touches.
    pub link: String,
    /// The contact's canonical position (m).
    pub canonical: Point3<f64>,
    /// The part it lies on (an index into the category's parts).
    pub part: usize,
    /// Its weight kappa (used for reference contacts only).
    pub weight: f64,
}

/// A link that must touch a given part.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct KeyContact {
    /// The hand link.
    pub link: String,
    /// The part, an index into the category's parts.
    pub part: usize,
}

/// The judge's verdict on one grasp.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judgement {
    /// Per reference contact: the canonical distance (m) to the nearest contact of the judged
    /// grasp on the same link, or `None` if that link touches nothing.
    pub errors: Vec<Option<f64>>,
    /// The share of the reference weight matched within the radius.
    pub share: f64,
    /// Whether every key link touches its part.
    pub keys_ok: bool,
    /// The verdict: `share >= min_share` and `keys_ok`.
    pub functional: bool,
    /// The turn about the canonical z axis (rad) of the symmetry under which the grasp was
    /// compared; 0 without symmetry.
    pub turn: f64,
}

/// The share of the reference `weights` whose contact's error (`errors`, same order) is at most
/// `radius` (m); 0 when there is no weight.
pub fn matched_share(weights: &[f64], errors: &[Option<f64>], radius: f64) -> f64 {
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return 0.0;
    }
    let matched: f64 = weights
        .iter()
        .zip(errors)
        .filter(|(_, e)| e.is_some_and(|e| e <= radius))
        .map(|(w, _)| w)
        .sum();
    // `+ 0.0` turns the -0.0 of an empty float sum into 0.
    matched / total + 0.0
}

/// Judges the contacts `judged` against the reference grasp's `reference` contacts and `keys`.
pub fn judge(
    reference: &[CanonicalContact],
    keys: &[KeyContact],
    judged: &[CanonicalContact],
    config: &JudgeConfig,
) -> Judgement {
    let errors: Vec<Option<f64>> = reference
        .iter()
        .map(|r| {
            judged
                .iter()
                .filter(|c| c.link == r.link)
                .map(|c| (c.canonical - r.canonical).norm())
                .min_by(f64::total_cmp)
        })
        .collect();
    let weights: Vec<f64> = reference.iter().map(|r| r.weight).collect();
    let share = matched_share(&weights, &errors, config.radius);
    let keys_ok = keys.iter().all(|k| judged.iter().any(|c| c.link == k.link && c.part == k.part));
    Judgement {
        errors,
        share,
        keys_ok,
        functional: keys_ok && share >= config.min_share,
        turn: 0.0,
    }
}

/// [`judge`] under each of `symmetries` (rotations of the canonical frame about z, as
/// `datasets::Symmetry::rotations` gives them, the identity alone when empty) applied to the
/// judged contacts; the best verdict (functional first, then the largest share, then the
/// smallest total error) wins.
pub fn judge_up_to(
    reference: &[CanonicalContact],
    keys: &[KeyContact],
    judged: &[CanonicalContact],
    config: &JudgeConfig,
    symmetries: &[Rotation3<f64>],
) -> Judgement {
    let total_error = |j: &Judgement| j.errors.iter().map(|e| e.unwrap_or(1.0)).sum::<f64>();
    let identity = [Rotation3::identity()];
    let turns = if symmetries.is_empty() { &identity[..] } else { symmetries };
    let verdicts = turns.iter().map(|rotation| {
        let turned: Vec<CanonicalContact> = judged
            .iter()
            .map(|c| CanonicalContact { canonical: rotation * c.canonical, ..c.clone() })
            .collect();
        Judgement { turn: rotation.angle(), ..judge(reference, keys, &turned, config) }
    });
    // The first of equally good verdicts stands (the identity where the group starts with it).
    verdicts
        .reduce(|best, verdict| {
            let better = (verdict.functional, verdict.share, -total_error(&verdict))
                > (best.functional, best.share, -total_error(&best));
            if better { verdict } else { best }
        })
        .expect("at least one turn")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(link: &str, x: f64, part: usize, weight: f64) -> CanonicalContact {
        CanonicalContact { link: link.into(), canonical: Point3::new(x, 0.0, 0.0), part, weight }
    }

    #[test]
    fn shares_follow_the_weights() {
        let reference = [contact("a", 0.0, 0, 3.0), contact("b", 0.1, 0, 1.0)];
        let judged = [contact("a", 0.01, 0, 1.0), contact("b", 0.2, 0, 1.0)];
        let j = judge(&reference, &[], &judged, &JudgeConfig::default());
        assert_eq!(j.errors.len(), 2);
        assert!((j.errors[0].unwrap() - 0.01).abs() < 1e-12);
        assert!((j.errors[1].unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(j.share, 0.75);
        assert!(j.functional);
        // With the radius below 1 cm nothing matches.
        let strict = JudgeConfig { radius: 0.005, ..Default::default() };
        assert!(!judge(&reference, &[], &judged, &strict).functional);
    }

    #[test]
    fn a_symmetric_turn_of_the_grasp_is_the_same_grasp() {
        let reference = [contact("a", 0.05, 0, 1.0), contact("b", 0.04, 0, 1.0)];
        // The same contacts turned half way round the z axis.
        let turned = [contact("a", -0.05, 0, 1.0), contact("b", -0.04, 0, 1.0)];
        let config = JudgeConfig::default();
        assert!(!judge(&reference, &[], &turned, &config).functional);
        let half =
            [Rotation3::identity(), Rotation3::from_euler_angles(0.0, 0.0, std::f64::consts::PI)];
        let j = judge_up_to(&reference, &[], &turned, &config, &half);
        assert!(j.functional && j.share == 1.0, "{j:?}");
        assert!((j.turn - std::f64::consts::PI).abs() < 1e-9);
        assert!(j.errors.iter().all(|e| e.unwrap() < 1e-12));
    }

    #[test]
    fn a_missing_link_or_key_part_fails() {
        let reference = [contact("a", 0.0, 0, 1.0)];
        let j = judge(&reference, &[], &[contact("b", 0.0, 0, 1.0)], &JudgeConfig::default());
        assert_eq!(j.errors, vec![None]);
        assert!(!j.functional);
        let keys = [KeyContact { link: "a".into(), part: 2 }];
        let j = judge(&reference, &keys, &[contact("a", 0.0, 1, 1.0)], &JudgeConfig::default());
        assert_eq!(j.share, 1.0);
        assert!(!j.keys_ok && !j.functional);
    }
}
