//! Surveying the grasps that hold near a recipe (`warpgrasp author --survey N`), so that a power
//! grasp's recipe can be read off grasps that hold rather than guessed: the authoring search
//! (see the author module) with its judge reduced to the recipe's key contacts; of the
//! candidates it accepts (lowest f_g first), the first `N` that are still force closure when
//! closed again from their files simulated, whether or not an earlier one held; and each one's
//! contacts on the object, in the category's canonical frame, ready to be written back as a
//! recipe ([`recipe_toml`]).
//!
//! A recipe written for the survey names the fingertips and the key contacts as usual and, for a
//! power grasp, the palm where the object should meet it (`palm = true`): the palm's target
//! pulls the hand in, and the grasps that hold then mostly touch with the palm and the proximal
//! links, which the surveyed recipe names in turn.

use std::collections::BTreeMap;
use std::fmt::Write;

use serde::Serialize;

use super::author::{AuthorConfig, Search};
use super::recipe::Recipe;
use crate::datasets::InstanceInfo;
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::hand::{Hand, HandShapes, Segment};
use crate::judge::{CanonicalContact, JudgeConfig, canonical_source_contacts, judge};
use crate::replan::toml_string;

/// One simulated candidate of a survey.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Surveyed {
    /// The contacts of the grasp closed again from its file: link, canonical point, part.
    pub contacts: Vec<CanonicalContact>,
    /// The share of the recipe's weight they match within the judge's radius.
    pub share: f64,
    /// Whether they still put every key contact on its part (the search's candidate did; the
    /// grasp closed again from its file may not).
    pub keys_ok: bool,
    /// Whether it holds on the object in the physics test.
    pub holds: bool,
    /// Its selection score f_g.
    pub f_g: f64,
}

impl Surveyed {
    /// Whether the palm (`hand.palm`) touches.
    pub fn palm(&self, hand: &Hand) -> bool {
        let palm = &hand.model.links[hand.palm];
        self.contacts.iter().any(|c| &c.link == palm)
    }

    /// The number of contacts on proximal segments.
    pub fn proximal(&self, hand: &Hand) -> usize {
        let links: Vec<&String> = hand
            .fingers
            .iter()
            .filter_map(|f| f.segment_link(Segment::Proximal))
            .map(|l| &hand.model.links[l])
            .collect();
        self.contacts.iter().filter(|c| links.contains(&&c.link)).count()
    }
}

/// What a survey found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Survey {
    /// The simulated candidates, lowest f_g first.
    pub candidates: Vec<Surveyed>,
    /// Valid (collision-free, FC) candidates seen.
    pub valid: usize,
    /// Of them, with every key contact on its part.
    pub accepted: usize,
    /// The recipe's weights by link (URDF name), for the recipe written back.
    pub weights: BTreeMap<String, f64>,
    /// The recipe's key contacts: link to part.
    pub keys: BTreeMap<String, String>,
}

impl Survey {
    /// The holding candidate, its key contacts on their parts and the palm touching, that makes
    /// the best power recipe: at least two proximal contacts (a wrap), then the largest share of
    /// the recipe (to a tenth), then the most proximal contacts, then the most contacts; the
    /// lowest f_g of equals.
    pub fn best(&self, hand: &Hand) -> Option<&Surveyed> {
        let rank = |s: &Surveyed| {
            let proximal = s.proximal(hand);
            (proximal >= 2, (s.share * 10.0).round() as i64, proximal, s.contacts.len())
        };
        self.candidates
            .iter()
            .filter(|s| s.holds && s.keys_ok && s.palm(hand))
            .rev()
            .max_by_key(|s| rank(s))
    }
}

/// Surveys `recipe` on `mesh` (see the module docs): at most `count` candidates simulated with
/// `config.physics`. Errors as [`author_grasp`](super::author_grasp)'s setup does (the recipe's
/// contacts on the object), and where `config` has no physics test; a survey in which nothing
/// holds is not an error.
pub fn survey_recipe(
    hand: &Hand,
    shapes: &HandShapes,
    mesh: &Mesh,
    recipe: &Recipe,
    info: &InstanceInfo,
    config: &AuthorConfig,
    count: usize,
) -> Result<Survey> {
    if config.physics.is_none() {
        return Err(Error::InvalidParameter {
            name: "survey",
            detail: "a survey simulates its candidates; give the author config a physics test"
                .into(),
        });
    }
    let search = Search::new(hand, shapes, mesh, recipe, info)?;
    let keys_only =
        AuthorConfig { judge: JudgeConfig { min_share: 0.0, ..config.judge }, ..config.clone() };
    let found = search.run(&keys_only);
    let mut tester = search.tester(config)?;
    let mut candidates = Vec::new();
    for (candidate, _) in &found.accepted {
        if candidates.len() >= count {
            break;
        }
        let grasp = search.grasp_of(candidate);
        let Some(test) = tester.test(&grasp.as_read_back(), true) else { continue };
        let contacts = canonical_source_contacts(&search.truth, &test.contacts);
        let verdict =
            judge(&search.mapped.reference, &search.mapped.keys, &contacts, &config.judge);
        candidates.push(Surveyed {
            contacts,
            share: verdict.share,
            keys_ok: verdict.keys_ok,
            holds: test.holds.unwrap_or(false),
            f_g: candidate.f_g,
        });
    }
    Ok(Survey {
        candidates,
        valid: found.valid,
        accepted: found.accepted.len(),
        weights: search.weights(),
        keys: search.keys(),
    })
}

/// A recipe (TOML, after the `#` lines of `comment`) whose contacts are `contacts` (one per
/// link, in order; links of `hand` without a reference point, which nothing could reach for,
/// and links `hand` does not have are left out, the palm kept), each named by its role on `hand`
/// (the palm as `palm = true`, a link without a role by its name), on its part of `info`'s
/// category, at its canonical point rounded to the millimetre, with the weight and key flag
/// `weights` and `keys` give its link (default 1, not key). `hand_path` is written as the
/// recipe's `hand`.
pub fn recipe_toml(
    hand: &Hand,
    info: &InstanceInfo,
    contacts: &[CanonicalContact],
    weights: &BTreeMap<String, f64>,
    keys: &BTreeMap<String, String>,
    hand_path: &str,
    comment: &str,
) -> String {
    let mut out = String::new();
    for line in comment.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "hand = {}", toml_string(hand_path));
    let mut seen: Vec<&str> = Vec::new();
    for c in contacts {
        if seen.contains(&c.link.as_str()) {
            continue;
        }
        seen.push(&c.link);
        let Some(link) = hand.model.link(&c.link) else { continue };
        if link != hand.palm && !hand.reference_points.iter().any(|r| r.link == link) {
            continue;
        }
        let _ = writeln!(out, "\n[[contact]]");
        let role = hand.fingers.iter().find_map(|f| {
            Segment::ALL.into_iter().find(|&s| f.segment_link(s) == Some(link)).map(|s| (f, s))
        });
        match role {
            _ if link == hand.palm => {
                let _ = writeln!(out, "palm = true");
            }
            Some((finger, segment)) => {
                let name = toml_string(&finger.name);
                let _ = writeln!(out, "finger = {name}\nsegment = \"{segment}\"");
            }
            None => {
                let _ = writeln!(out, "link = {}", toml_string(&c.link));
            }
        }
        // Rounded to the millimetre, without a negative zero.
        let mm = |v: f64| (v * 1000.0).round() / 1000.0 + 0.0;
        let p = &c.canonical;
        let _ = writeln!(out, "part = {}", toml_string(&info.parts[c.part]));
        let _ = writeln!(out, "at = [{:.3}, {:.3}, {:.3}]", mm(p.x), mm(p.y), mm(p.z));
        match weights.get(&c.link) {
            Some(&w) if w != 1.0 => {
                let _ = writeln!(out, "weight = {w:?}");
            }
            _ => {}
        }
        if keys.get(&c.link).is_some_and(|part| *part == info.parts[c.part]) {
            let _ = writeln!(out, "key = true");
        }
    }
    out
}
