//! Authoring source grasps from recipes (`warpgrasp author`): the recipe's canonical contacts
//! are mapped onto the source instance through its ground truth and become reach targets; the
//! replanner then finds a force-closure grasp reaching them on the source object itself.
//!
//! The replanner needs a starting hand pose near the answer, which a recipe does not give. The
//! author tries a fixed, well-spread set of hand orientations (a seeded uniform sample of SO(3)),
//! each placed so that the targeted reference points' centroid sits on the contacts' centroid,
//! runs the reach optimisation from each, and replans from the few with the lowest f_c. Of the
//! valid candidates, the lowest-f_g one that the judge accepts against the recipe wins, if its
//! grasp as read back from the file still closes to force closure and holds on the object in
//! the physics test (else the next one). Every pose is closed twice, as it is and after the open
//! hand approached to contact along its palm normal, so that a grasp may wrap the object with
//! the palm and the proximal links. A recipe's palm contact pulls the palm's reference point
//! ([`Hand::palm_point`]) to its target as the fingers' contacts pull theirs.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, UnitVector3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::recipe::{ContactLink, Recipe};
use crate::datasets::{GroundTruth, InstanceInfo};
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::hand::{
    ApproachConfig, ClosingConfig, Hand, HandShapes, Kinematics, ObjectCollider, RoleLink,
};
use crate::judge::{
    CanonicalContact, JudgeConfig, Judgement, KeyContact, canonical_contacts, judge,
};
use crate::quality::{Contact, QualityEvaluator, WrenchFrame};
use crate::replan::{
    Candidate, Pregrasp, ReachTarget, ReplanConfig, Scene, Selection, SourceGrasp, Status,
    optimise_reach, replan, sample_rotation_within,
};
use crate::validate::{SimObject, ValidateConfig, validate_grasp};
use crate::warp::SourceContact;

/// Settings of [`author_grasp`].
#[derive(Debug, Clone, PartialEq)]
pub struct AuthorConfig {
    /// Hand orientations tried as starts of the reach optimisation. Default 256.
    pub starts: usize,
    /// Of them, the lowest-f_c ones replanned in full. Default 6.
    pub replans: usize,
    /// The replanner's settings (its seed also seeds the starts). Default: the replanner's
    /// defaults, but with the open pre-grasp ([`Pregrasp::Open`]), so closing the open hand at
    /// the grasp's pose reproduces it, and eq. 9 ([`Selection::Reference`]), with which the
    /// committed source grasps were authored. Grasps authored from the optimised finger
    /// placement transfer much worse: in one trial (with a larger search as well) the default
    /// evaluation's successes fell from 23 to 9 of 32 warped and from 14 to 3 naive.
    pub replan: ReplanConfig,
    /// The judge the result must pass against the recipe.
    pub judge: JudgeConfig,
    /// The physics test the result must pass on its own source object, where set: a grasp
    /// that does not hold on its source cannot transfer into one that holds on a target.
    /// Default: the default protocol ([`ValidateConfig::default`]).
    pub physics: Option<ValidateConfig>,
    /// The most judge-accepted candidates simulated, best first, before authoring fails.
    /// Default 40.
    pub max_simulated: usize,
}

impl Default for AuthorConfig {
    fn default() -> Self {
        Self {
            starts: 256,
            replans: 6,
            replan: ReplanConfig {
                pregrasp: Pregrasp::Open,
                selection: Selection::Reference,
                approach: Some(ApproachConfig::default()),
                ..ReplanConfig::default()
            },
            judge: JudgeConfig::default(),
            physics: Some(ValidateConfig::default()),
            max_simulated: 40,
        }
    }
}

/// An authored source grasp and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Authored {
    /// The grasp: pose, closed joints, the recipe's weights and key contacts.
    pub grasp: SourceGrasp,
    /// The winning candidate of the replanner.
    pub candidate: Candidate,
    /// The judge's verdict against the recipe.
    pub judgement: Judgement,
    /// Valid (collision-free, FC) candidates seen, over all replans.
    pub valid: usize,
    /// Of them, accepted by the judge.
    pub functional: usize,
    /// The recipe's contacts the hand has no finger for, left out.
    pub dropped: Vec<String>,
}

/// The recipe's contacts on the source instance: reach targets for the replanner, and the
/// canonical reference contacts and keys for the judge.
pub struct RecipeTargets {
    /// One per recipe contact the hand has, in order.
    pub targets: Vec<ReachTarget>,
    /// The recipe's contacts the hand has no finger for, left out (see the recipe module).
    pub dropped: Vec<String>,
    /// The recipe's contacts in the canonical frame, at their located surface points, one per
    /// target, each with the hand link (URDF name) it is for.
    pub reference: Vec<CanonicalContact>,
    /// The key contacts.
    pub keys: Vec<KeyContact>,
}

/// Maps `recipe`'s contacts onto `mesh` (the recipe's object, with ground truth `truth` and
/// sidecar `info`), each on the link of `hand` that its role or name gives; a role whose finger
/// the hand lacks is left out. Errors name the recipe and the contact: an unknown link, segment
/// or part, a link without a reference point, a key contact the hand has no finger for.
pub fn recipe_targets(
    hand: &Hand,
    mesh: &Mesh,
    truth: &GroundTruth,
    info: &InstanceInfo,
    recipe: &Recipe,
) -> Result<RecipeTargets> {
    let bad =
        |detail: String| Error::InvalidFile { path: recipe.path.clone(), kind: "recipe", detail };
    let mut out = RecipeTargets {
        targets: Vec::new(),
        dropped: Vec::new(),
        reference: Vec::new(),
        keys: Vec::new(),
    };
    let hand_name = &hand.model.name;
    for (i, c) in recipe.contacts.iter().enumerate() {
        let link = match &c.link {
            ContactLink::Palm => hand.palm,
            ContactLink::Link(name) => hand.model.link(name).ok_or_else(|| {
                bad(format!(
                    "contact {} names link {name:?}, which hand {hand_name} does not have",
                    i + 1
                ))
            })?,
            ContactLink::Role(role) => match hand.role_link(role) {
                RoleLink::Link(link) => link,
                RoleLink::NoFinger if !c.key => {
                    out.dropped.push(role.to_string());
                    continue;
                }
                RoleLink::NoFinger => {
                    return Err(bad(format!(
                        "contact {} ({role}) is a key contact, but hand {hand_name} has no \
                         finger {:?}; its fingers are {:?}",
                        i + 1,
                        role.finger,
                        hand.fingers.iter().map(|f| f.name.as_str()).collect::<Vec<_>>()
                    )));
                }
                RoleLink::NoSegment => {
                    return Err(bad(format!(
                        "contact {} ({role}): finger {:?} of hand {hand_name} has no {} \
                         segment; name its link in the hand description's `segments`",
                        i + 1,
                        role.finger,
                        role.segment
                    )));
                }
            },
        };
        let link_name = hand.model.links[link].clone();
        if out.reference.iter().any(|r| r.link == link_name) {
            return Err(bad(format!(
                "contact {} ({}) is link {link_name:?}, which an earlier contact names too; \
                 give each link one contact",
                i + 1,
                c.link
            )));
        }
        let reference_point =
            hand.reference_points.iter().position(|r| r.link == link).ok_or_else(|| {
                bad(format!(
                    "contact {} ({}): link {link_name:?} has no reference point, so nothing \
                     can reach for it{}",
                    i + 1,
                    c.link,
                    if link == hand.palm {
                        "; author on `Hand::with_palm_reference`, which gives the palm one"
                    } else {
                        ""
                    }
                ))
            })?;
        let part = info.parts.iter().position(|p| p == &c.part).ok_or_else(|| {
            bad(format!(
                "contact {}: {:?} has no part {:?}; its parts are {:?}",
                i + 1,
                info.category,
                c.part,
                info.parts
            ))
        })?;
        let located = truth.locate_nearest(part, &c.at).ok_or_else(|| {
            bad(format!("contact {}: the object has no surface on part {:?}", i + 1, c.part))
        })?;
        let normal = UnitVector3::try_new(mesh.scaled_normal(located.face as usize), 1e-18)
            .unwrap_or(Vector3::z_axis());
        let (_, canonical) = truth.canonical_at(located.face, located.barycentric);
        out.targets.push(ReachTarget {
            point: located.point,
            normal,
            reference_point,
            weight: c.weight,
        });
        if c.key {
            out.keys.push(KeyContact { link: link_name.clone(), part });
        }
        out.reference.push(CanonicalContact { link: link_name, canonical, part, weight: c.weight });
    }
    if out.targets.is_empty() {
        return Err(bad(format!("hand {hand_name} has none of the recipe's contacts")));
    }
    Ok(out)
}

/// Authors a source grasp from `recipe` on `mesh` (see the module docs). Fails, with the best
/// judge share seen, when no valid candidate passes the judge.
pub fn author_grasp(
    hand: &Hand,
    shapes: &HandShapes,
    mesh: &Mesh,
    recipe: &Recipe,
    info: &InstanceInfo,
    config: &AuthorConfig,
) -> Result<Authored> {
    let search = Search::new(hand, shapes, mesh, recipe, info)?;
    let found = search.run(config);
    let functional = found.accepted.len();
    let mut tester = search.tester(config)?;
    // Lowest f_g first (the earliest of equals); the grasp must stay force closure when its
    // file's hand is closed again, as every user of the file does: a candidate on the edge of
    // force closure may lose a contact there; and, where the config asks, hold on the object (at
    // most `max_simulated` simulated).
    let mut simulated = 0;
    let chosen = found.accepted.into_iter().find_map(|(candidate, judgement)| {
        let grasp = search.grasp_of(&candidate);
        let test = tester.test(&grasp.as_read_back(), simulated < config.max_simulated)?;
        simulated += usize::from(test.holds.is_some());
        test.holds.unwrap_or(config.physics.is_none()).then_some((grasp, candidate, judgement))
    });
    let Some((grasp, candidate, judgement)) = chosen else {
        return Err(Error::InvalidParameter {
            name: "recipe",
            detail: format!(
                "{}: no grasp found: {} valid candidates, {functional} functional, none \
                 of those still force closure when the hand is closed again from the written \
                 grasp{} (best share of the recipe's weight matched: {:.2}, needed {:.2} with \
                 every key contact on its part); move the contacts to where the hand can reach \
                 them together",
                recipe.path.display(),
                found.valid,
                match config.physics {
                    Some(_) => {
                        format!(
                            " and holding on the object in the physics test ({simulated} simulated)"
                        )
                    }
                    None => String::new(),
                },
                found.best_share,
                config.judge.min_share
            ),
        });
    };
    Ok(Authored {
        grasp,
        candidate,
        judgement,
        valid: found.valid,
        functional,
        dropped: search.mapped.dropped,
    })
}

/// The authoring search on one object: the hand (with the palm's reference point), the object's
/// ground truth, collider and wrench frame, and the recipe's targets on it.
pub(super) struct Search<'a> {
    pub(super) hand: Hand,
    pub(super) shapes: &'a HandShapes,
    pub(super) mesh: &'a Mesh,
    pub(super) info: &'a InstanceInfo,
    pub(super) truth: GroundTruth,
    pub(super) collider: ObjectCollider,
    pub(super) frame: WrenchFrame,
    pub(super) mapped: RecipeTargets,
}

/// What a search found: the valid candidates the judge accepts, lowest f_g first (the earliest
/// of equals), with the number of valid candidates and the best share of the recipe's weight.
pub(super) struct Found {
    pub(super) accepted: Vec<(Candidate, Judgement)>,
    pub(super) valid: usize,
    pub(super) best_share: f64,
}

/// A grasp as every user of its file sees it: closed again from the file once, its contacts
/// there, whether those are force closure and, if it was simulated, whether it holds.
pub(super) struct ReadBack {
    pub(super) contacts: Vec<SourceContact>,
    pub(super) holds: Option<bool>,
}

impl<'a> Search<'a> {
    pub(super) fn new(
        hand: &Hand,
        shapes: &'a HandShapes,
        mesh: &'a Mesh,
        recipe: &Recipe,
        info: &'a InstanceInfo,
    ) -> Result<Self> {
        // The palm among the reference points, so that a power grasp's palm contact is a target.
        let hand = hand.with_palm_reference();
        let truth = GroundTruth::new(mesh)?;
        let collider = ObjectCollider::new(mesh)?;
        let mapped = recipe_targets(&hand, mesh, &truth, info, recipe)?;
        let frame = WrenchFrame::of(&mesh.mass_properties());
        Ok(Self { hand, shapes, mesh, info, truth, collider, frame, mapped })
    }

    fn scene(&self) -> Scene<'_> {
        Scene { hand: &self.hand, shapes: self.shapes, object: &self.collider, frame: self.frame }
    }

    /// The recipe's weights kappa by link (URDF name), as a grasp file records them.
    pub(super) fn weights(&self) -> BTreeMap<String, f64> {
        self.mapped.reference.iter().map(|r| (r.link.clone(), r.weight)).collect()
    }

    /// The recipe's key contacts: link (URDF name) to part, as a grasp file records them.
    pub(super) fn keys(&self) -> BTreeMap<String, String> {
        self.mapped.keys.iter().map(|k| (k.link.clone(), self.info.parts[k.part].clone())).collect()
    }

    /// Replans from the best reach starts and judges every valid candidate with `config.judge`.
    pub(super) fn run(&self, config: &AuthorConfig) -> Found {
        let (hand, scene) = (&self.hand, self.scene());
        let mut starts = reach_starts(hand, &self.mapped.targets, config);
        starts.truncate(config.replans);
        let mut found = Found { accepted: Vec::new(), valid: 0, best_share: 0.0 };
        for (k, start) in starts.iter().enumerate() {
            let replan_config = ReplanConfig {
                seed: config.replan.seed.wrapping_add(k as u64),
                ..config.replan.clone()
            };
            for candidate in replan(&scene, &self.mapped.targets, start, &replan_config).candidates
            {
                if candidate.status != Status::Ok {
                    continue;
                }
                found.valid += 1;
                let contacts = canonical_contacts(hand, &self.truth, &candidate.contacts);
                let verdict =
                    judge(&self.mapped.reference, &self.mapped.keys, &contacts, &config.judge);
                tracing::debug!(
                    start = k,
                    stage = candidate.stage.name(),
                    f_g = candidate.f_g,
                    share = verdict.share,
                    errors = ?verdict.errors,
                    moved = candidate.removal_translation,
                    links = ?contacts.iter().map(|c| (c.link.as_str(), c.part)).collect::<Vec<_>>(),
                    "valid candidate"
                );
                found.best_share = found.best_share.max(verdict.share);
                if verdict.functional {
                    found.accepted.push((candidate, verdict));
                }
            }
        }
        found.accepted.sort_by(|a, b| a.0.f_g.total_cmp(&b.0.f_g));
        found
    }

    /// The grasp file's content for `candidate`: its pose and joints, the recipe's weights and
    /// key contacts.
    pub(super) fn grasp_of(&self, candidate: &Candidate) -> SourceGrasp {
        let hand = &self.hand;
        SourceGrasp {
            hand: None,
            pose: candidate.pose,
            joints: hand
                .model
                .dofs
                .iter()
                .zip(&candidate.q)
                .map(|(&j, &q)| (hand.model.joints[j].name.clone(), q))
                .collect(),
            weights: self.weights(),
            key: self.keys(),
        }
    }

    /// What tests read-back grasps: force closure, and the physics test where `config` sets one.
    pub(super) fn tester(&self, config: &AuthorConfig) -> Result<Tester<'_>> {
        Ok(Tester {
            search: self,
            evaluator: QualityEvaluator::new(self.frame, config.replan.quality),
            body: config.physics.as_ref().map(|p| SimObject::new(self.mesh, p)).transpose()?,
            physics: config.physics,
            closing: config.replan.closing,
        })
    }
}

/// Tests read-back grasps on a search's object (see [`Search::tester`]).
pub(super) struct Tester<'s> {
    search: &'s Search<'s>,
    evaluator: QualityEvaluator,
    body: Option<SimObject>,
    physics: Option<ValidateConfig>,
    closing: ClosingConfig,
}

impl Tester<'_> {
    /// `grasp` closed again as its file's users close it: `None` when it does not close or is
    /// not force closure there; else its contacts and, where the physics test is set and
    /// `simulate` allows, whether it holds on the object.
    pub(super) fn test(&mut self, grasp: &SourceGrasp, simulate: bool) -> Option<ReadBack> {
        let s = self.search;
        let (q, contacts) = grasp.contacts(&s.hand, s.shapes, &s.collider, &self.closing).ok()?;
        let points: Vec<Contact> =
            contacts.iter().map(|c| Contact::new(c.point, c.normal)).collect();
        if !self.evaluator.evaluate(&points).fc {
            return None;
        }
        let holds = match (&self.physics, &self.body) {
            (Some(physics), Some(body)) if simulate => {
                let v =
                    validate_grasp(&s.hand, s.shapes, body, &s.collider, &grasp.pose, &q, physics);
                let links: Vec<&str> =
                    contacts.iter().map(|c| c.link.as_deref().unwrap_or("?")).collect();
                tracing::debug!(
                    pass = v.pass,
                    squeeze_m = v.squeeze_displacement,
                    squeeze_rad = v.squeeze_rotation,
                    directions = ?v.directions,
                    contacts = ?links,
                    "simulated"
                );
                Some(v.pass)
            }
            _ => None,
        };
        Some(ReadBack { contacts, holds })
    }
}

/// Reach-optimised starting poses, lowest f_c first: one per sampled orientation, each placed
/// so that the targeted reference points' centroid (open hand) meets the targets' centroid.
fn reach_starts(
    hand: &Hand,
    targets: &[ReachTarget],
    config: &AuthorConfig,
) -> Vec<Isometry3<f64>> {
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
    let centroid = |points: &mut dyn Iterator<Item = Point3<f64>>| {
        let (sum, n) = points.fold((Vector3::zeros(), 0.0), |(s, n), p| (s + p.coords, n + 1.0));
        Point3::from(sum / n)
    };
    let reference = centroid(&mut targets.iter().map(|t| {
        let r = &hand.reference_points[t.reference_point];
        kinematics.point(r.link, &r.point)
    }));
    let goal = centroid(&mut targets.iter().map(|t| t.point));
    let mut rng = ChaCha8Rng::seed_from_u64(config.replan.seed ^ 0x0a07_0000);
    let mut reached: Vec<(f64, Isometry3<f64>)> = (0..config.starts)
        .map(|_| {
            let rotation: UnitQuaternion<f64> =
                sample_rotation_within(&mut rng, std::f64::consts::PI);
            let translation = goal.coords - rotation * reference.coords;
            let start = Isometry3::from_parts(Translation3::from(translation), rotation);
            let reach = optimise_reach(hand, targets, &start, &hand.open, &config.replan);
            (reach.cost, reach.pose)
        })
        .collect();
    reached.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Many starts end in the same optimum: keep one pose per 1 cm and 10 degrees.
    let mut distinct: Vec<(f64, Isometry3<f64>)> = Vec::new();
    for (cost, pose) in reached {
        let close = |other: &Isometry3<f64>| {
            (other.translation.vector - pose.translation.vector).norm() < 0.01
                && other.rotation.angle_to(&pose.rotation) < 10f64.to_radians()
        };
        if !distinct.iter().any(|(_, p)| close(p)) {
            distinct.push((cost, pose));
        }
    }
    let reached = distinct;
    tracing::info!(
        best = ?reached.iter().take(config.replans).map(|r| r.0).collect::<Vec<_>>(),
        "lowest f_c of the reach starts"
    );
    reached.into_iter().map(|(_, pose)| pose).collect()
}
