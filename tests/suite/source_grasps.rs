//! The committed source grasps (datasets/grasps/ for the DLR/HIT hand II, datasets/grasps/allegro/
//! and datasets/grasps/leap/ for the Allegro and LEAP hands, authored by
//! scripts/author-grasps.sh from the shared recipes and the DLR/HIT hand's own power recipes):
//! each must, re-evaluated from its file alone, close to a force-closure grasp on its source
//! object and pass the functional judge against the recipe it was authored from (its header
//! names it), with the recipe's roles resolved on its own hand; and, for each hand, the grasps
//! that hold on their source object in the physics test are exactly those the README names (all
//! DLR/HIT grasps authored since `author` requires the hold, and a few older ones). `author`
//! refuses what it must, and its survey reads a recipe off a holding grasp.

use std::path::PathBuf;

use warpgrasp::datasets::{GroundTruth, InstanceInfo};
use warpgrasp::eval::{
    AuthorConfig, ContactLink, author_grasp, load_recipe, recipe_targets, recipe_toml,
    survey_recipe,
};
use warpgrasp::hand::{
    ClosingConfig, Hand, HandShapes, ObjectCollider, RoleLink, load_hand_description,
};
use warpgrasp::io::load_mesh;
use warpgrasp::judge::{JudgeConfig, canonical_contacts, judge};
use warpgrasp::quality::{Contact, QualityConfig, QualityEvaluator, WrenchFrame};
use warpgrasp::replan::{CandidateContact, load_source_grasp};
use warpgrasp::validate::{SimObject, ValidateConfig, validate_grasp};

use crate::common::repo;

#[test]
fn every_committed_source_grasp_is_fc_and_functional_against_its_recipe() {
    // The paper's 14 source grasps plus 6 of mugs, bottles and hammers.
    check_source_grasps("datasets/hands/dlr_hit2/dlr_hit2.toml", "datasets/grasps", 20);
}

#[test]
fn every_committed_allegro_source_grasp_is_fc_and_functional_against_its_recipe() {
    check_source_grasps(
        "datasets/hands/allegro/allegro_hand_right.toml",
        "datasets/grasps/allegro",
        ALLEGRO_GRASPS,
    );
}

/// The Allegro grasps the recipes gave (see the README's Results for those that failed).
const ALLEGRO_GRASPS: usize = 20;

#[test]
fn every_committed_leap_source_grasp_is_fc_and_functional_against_its_recipe() {
    check_source_grasps(
        "datasets/hands/leap/leap_hand_right.toml",
        "datasets/grasps/leap",
        LEAP_GRASPS,
    );
}

/// The LEAP grasps the recipes gave: joystick_00's button and the shovel's crossbar grasp find none
/// the judge accepts (seeds 0 to 2).
const LEAP_GRASPS: usize = 18;

/// The link a recipe contact resolves to on `hand`, if the hand has it.
fn contact_link(hand: &Hand, link: &ContactLink) -> Option<String> {
    match link {
        ContactLink::Link(name) => Some(name.clone()),
        ContactLink::Palm => Some(hand.model.links[hand.palm].clone()),
        ContactLink::Role(role) => match hand.role_link(role) {
            RoleLink::Link(l) => Some(hand.model.links[l].clone()),
            _ => None,
        },
    }
}

/// What authoring needs: a hand, its shapes, a recipe and a dataset instance with its sidecar.
struct Authoring {
    hand: Hand,
    shapes: HandShapes,
    recipe: warpgrasp::eval::Recipe,
    mesh: warpgrasp::geometry::Mesh,
    info: InstanceInfo,
}

/// The hand `datasets/hands/HAND`, the recipe `datasets/recipes/RECIPE` and the instance
/// `datasets/default/OBJECT.ply`.
fn authoring(hand: &str, recipe: &str, object: &str) -> Authoring {
    let hand = load_hand_description(repo(&format!("datasets/hands/{hand}"))).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let recipe = load_recipe(repo(&format!("datasets/recipes/{recipe}"))).unwrap();
    let mesh_path = repo(&format!("datasets/default/{object}.ply"));
    let mesh = load_mesh(&mesh_path, &Default::default()).unwrap();
    let info = InstanceInfo::load(mesh_path.with_extension("json")).unwrap();
    Authoring { hand, shapes, recipe, mesh, info }
}

/// The recipe a grasp file was authored from, as its first line records it (``# Authored by
/// `warpgrasp author RECIPE ...` ``): the shared recipes, or a hand's own power-grasp recipe
/// (`datasets/recipes/dlr_hit2/`).
fn authored_from(file: &std::path::Path) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let header = text.lines().next().unwrap_or_default();
    let recipe = header
        .strip_prefix("# Authored by `warpgrasp author ")
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("{}: no `author` header: {header:?}", file.display()));
    assert!(recipe.starts_with("datasets/recipes/"), "{}: {recipe}", file.display());
    recipe.to_string()
}

/// The grasp files (`OBJECT_GRASP.toml`) of a folder of the repository, sorted.
fn grasp_files(folder: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn check_source_grasps(hand: &str, folder: &str, count: usize) {
    let hand = load_hand_description(repo(hand)).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let files = grasp_files(folder);
    assert_eq!(files.len(), count, "{files:?}");
    // Every grasp is checked and every failure reported, not only the first.
    let mut failures = Vec::new();
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy().to_string();
        // `drill_00_trigger`: object `drill_00`.
        let object = stem.rsplit_once('_').unwrap().0;
        let recipe =
            load_recipe(repo(&authored_from(file))).unwrap_or_else(|e| panic!("{stem}: {e}"));
        let mesh_path = repo(&format!("datasets/default/{object}.ply"));
        let mesh = load_mesh(&mesh_path, &Default::default()).unwrap();
        let info = InstanceInfo::load(mesh_path.with_extension("json")).unwrap();
        let truth = GroundTruth::new(&mesh).unwrap();
        let collider = ObjectCollider::new(&mesh).unwrap();

        let source = load_source_grasp(file).unwrap();
        let (_, contacts) =
            source.contacts(&hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
        let points: Vec<Contact> =
            contacts.iter().map(|c| Contact::new(c.point, c.normal)).collect();
        let quality = QualityEvaluator::new(
            WrenchFrame::of(&mesh.mass_properties()),
            QualityConfig::default(),
        )
        .evaluate(&points);
        if !quality.fc {
            failures.push(format!("{stem}: not force closure"));
            continue;
        }

        let mapped =
            recipe_targets(&hand.with_palm_reference(), &mesh, &truth, &info, &recipe).unwrap();
        let as_candidate: Vec<CandidateContact> = contacts
            .iter()
            .map(|c| CandidateContact {
                link: hand.model.link(c.link.as_deref().unwrap()).unwrap(),
                point: c.point,
                normal: nalgebra::UnitVector3::new_normalize(c.normal),
            })
            .collect();
        let judged = canonical_contacts(&hand, &truth, &as_candidate);
        let verdict = judge(&mapped.reference, &mapped.keys, &judged, &JudgeConfig::default());
        if !verdict.functional {
            failures.push(format!("{stem}: not functional against its recipe: {verdict:?}"));
        }
        // The file records the recipe's key contacts for the judge of transfers.
        let keys: Vec<(String, String)> =
            source.key.iter().map(|(l, p)| (l.clone(), p.clone())).collect();
        let mut expected: Vec<(String, String)> = recipe
            .contacts
            .iter()
            .filter(|c| c.key)
            .map(|c| (contact_link(&hand, &c.link).expect("key contacts resolve"), c.part.clone()))
            .collect();
        expected.sort();
        if keys != expected {
            failures.push(format!("{stem}: keys {keys:?}, the recipe's {expected:?}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// With the Allegro hand and seed 0, the hammer handle recipe's only functional candidate
/// (epsilon 0.0001) loses force closure when the hand is closed again from its file (found by
/// the check above on the grasp written before `author` looked): `author` now refuses it
/// instead of writing it (and `scripts/author-grasps.sh` moves on to seed 1).
#[test]
fn author_refuses_a_grasp_that_is_not_force_closure_when_closed_again() {
    let Authoring { hand, shapes, recipe, mesh, info } =
        authoring("allegro/allegro_hand_right.toml", "hammer_handle.toml", "hammer_00");
    match author_grasp(&hand, &shapes, &mesh, &recipe, &info, &AuthorConfig::default()) {
        Err(warpgrasp::Error::InvalidParameter { detail, .. }) => {
            assert!(detail.contains("1 functional") && detail.contains("closed again"), "{detail}")
        }
        other => panic!("{:?}", other.map(|a| a.candidate.epsilon)),
    }
}

/// `author` writes only a grasp that holds on its source object: the drill's handle grasp
/// (seed 1, which finds one), read back from what it writes and closed again, passes the
/// physics test run here on its own; and where the physics test asks what no grasp can give
/// (a load of 50 times the object's weight), authoring fails and says so.
#[test]
fn author_writes_only_grasps_that_hold_on_their_source_object() {
    let Authoring { hand, shapes, recipe, mesh, info } =
        authoring("dlr_hit2/dlr_hit2.toml", "drill_handle.toml", "drill_00");
    let mut config = AuthorConfig::default();
    config.replan.seed = 1;
    let authored = author_grasp(&hand, &shapes, &mesh, &recipe, &info, &config).unwrap();
    let grasp = authored.grasp.as_read_back();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let physics = ValidateConfig::default();
    let body = SimObject::new(&mesh, &physics).unwrap();
    let (q, _) = grasp.contacts(&hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
    let v = validate_grasp(&hand, &shapes, &body, &collider, &grasp.pose, &q, &physics);
    assert!(v.pass, "moved {:.4} m, turned {:.3} rad", v.max_displacement, v.max_rotation);

    let impossible = AuthorConfig {
        physics: Some(ValidateConfig { load_factor: 50.0, ..physics }),
        max_simulated: 3,
        ..config
    };
    match author_grasp(&hand, &shapes, &mesh, &recipe, &info, &impossible) {
        Err(warpgrasp::Error::InvalidParameter { detail, .. }) => {
            assert!(detail.contains("holding on the object"), "{detail}")
        }
        other => panic!("a grasp held 50 times its object's weight: {:?}", other.is_ok()),
    }
}

/// The DLR/HIT source grasps that `author` wrote since it requires the hold (see the README's
/// Results): each holds on its own source object under its own weight, closed again from its
/// file. Three of them (drill_02's handle, the hammer's choked grasp, the shovel's upper grip)
/// come from the hand's own power-grasp recipes (`datasets/recipes/dlr_hit2/`), which name the
/// palm and the proximal links. The other 11 were authored before that requirement and do not
/// hold, as the README says: for 7 of them (the hammer's handle grasp, the joysticks' buttons,
/// the shovel's crossbar, lower and side grips, drill_01's trigger) `scripts/author-grasps.sh`
/// finds no grasp that holds; the holding grasps that the power recipes give for drill_01's
/// handle, the mug's handle and the spray bottle's support cost functional transfers on the
/// development set, so those files stay; the bottle's neck grasp, a fingertip pinch of the neck
/// by nature, stays the pinch, since the holding grasp authored for its recipe wraps the whole
/// bottle and transfers as another grasp. Both halves are checked, so that the README's list
/// stays true.
const DLR_HOLDING: [&str; 9] = [
    "bottle_00_body",
    "drill_00_handle",
    "drill_00_trigger",
    "drill_02_handle",
    "drill_02_trigger",
    "hammer_00_choked",
    "mug_00_body",
    "shovel_handle_00_upper",
    "spray_bottle_00_trigger",
];

/// The Allegro source grasps that hold on their own source object (the README's Results): the
/// six that `author` wrote since it requires the hold and that passed the acceptance rule. Of
/// the other 14, all authored before that requirement, none holds: for 7 (the joysticks'
/// buttons, the shovel's crossbar and side grips, drill_01's handle, drill_02's trigger, the
/// bottle's neck) `scripts/author-grasps.sh allegro` finds no grasp that holds, and the holding
/// grasps it finds for the other 7 cost functional transfers on the development set, so the
/// files that do not hold stay. Both halves are checked, so that the README's list stays true.
const ALLEGRO_HOLDING: [&str; 6] = [
    "drill_00_trigger",
    "drill_01_trigger",
    "hammer_00_handle",
    "mug_00_body",
    "mug_00_handle",
    "shovel_handle_00_upper",
];

/// The LEAP source grasps that hold on their own source object (the README's Results): four that
/// were authored before `author` required the hold and hold all the same (drill_02's trigger,
/// the mug's body, the shovel's lower and upper grips), and the four that `author` wrote since
/// and that passed the acceptance rule. Of the other 10, none holds: for 3 (the bottle's neck, the
/// hammer's handle grasp, joystick_01's button) `scripts/author-grasps.sh leap` finds no grasp
/// that holds, and the holding grasps it finds for the other 7 cost functional transfers on the
/// development set. Both halves are checked, so that the README's list stays true.
const LEAP_HOLDING: [&str; 8] = [
    "drill_00_handle",
    "drill_01_trigger",
    "drill_02_trigger",
    "hammer_00_choked",
    "mug_00_body",
    "shovel_handle_00_lower",
    "shovel_handle_00_upper",
    "spray_bottle_00_trigger",
];

#[test]
fn the_dlr_source_grasps_authored_to_hold_hold_on_their_source_object_and_the_rest_do_not() {
    check_holding("datasets/hands/dlr_hit2/dlr_hit2.toml", "datasets/grasps", 20, &DLR_HOLDING);
}

#[test]
fn the_allegro_source_grasps_that_hold_on_their_source_object_are_those_the_readme_names() {
    check_holding(
        "datasets/hands/allegro/allegro_hand_right.toml",
        "datasets/grasps/allegro",
        ALLEGRO_GRASPS,
        &ALLEGRO_HOLDING,
    );
}

#[test]
fn the_leap_source_grasps_that_hold_on_their_source_object_are_those_the_readme_names() {
    check_holding(
        "datasets/hands/leap/leap_hand_right.toml",
        "datasets/grasps/leap",
        LEAP_GRASPS,
        &LEAP_HOLDING,
    );
}

/// Each grasp file of `folder` (`count` of them), closed again from its file on its source
/// object, holds under the object's own weight exactly when its stem is in `holding`.
fn check_holding(hand: &str, folder: &str, count: usize, holding: &[&str]) {
    let hand = load_hand_description(repo(hand)).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let physics = ValidateConfig::default();
    let files = grasp_files(folder);
    assert_eq!(files.len(), count);
    let mut wrong = Vec::new();
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy().to_string();
        let object = stem.rsplit_once('_').unwrap().0;
        let mesh = load_mesh(repo(&format!("datasets/default/{object}.ply")), &Default::default())
            .unwrap();
        let collider = ObjectCollider::new(&mesh).unwrap();
        let body = SimObject::new(&mesh, &physics).unwrap();
        let grasp = load_source_grasp(file).unwrap();
        let (q, _) = grasp.contacts(&hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
        let v = validate_grasp(&hand, &shapes, &body, &collider, &grasp.pose, &q, &physics);
        if v.pass != holding.contains(&stem.as_str()) {
            wrong.push(format!(
                "{stem}: holds {} (moved {:.3} m, turned {:.2} rad)",
                v.pass, v.max_displacement, v.max_rotation
            ));
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// `author --survey`: of the candidates that put the recipe's key contacts on their parts, the
/// survey simulates the first few whatever their share of the recipe, and the one it picks holds
/// with the palm touching; written back as a recipe and read again, its contacts are the same
/// (roles, parts, points to the millimetre, the recipe's weights and keys), and `author` finds a
/// grasp that holds from it. Where nothing can hold (50 times the object's weight), the survey
/// picks none.
#[test]
fn a_surveyed_recipe_is_read_off_a_holding_grasp_and_authors_one() {
    let Authoring { hand, shapes, recipe, mesh, info } = authoring(
        "dlr_hit2/dlr_hit2.toml",
        "dlr_hit2/spray_bottle_support.toml",
        "spray_bottle_00",
    );
    let config = AuthorConfig::default();
    let survey = survey_recipe(&hand, &shapes, &mesh, &recipe, &info, &config, 4).unwrap();
    assert_eq!(survey.candidates.len(), 4);
    assert_eq!(survey.keys.len(), 1);
    for c in &survey.candidates {
        for (link, part) in &survey.keys {
            assert!(c.contacts.iter().any(|x| &x.link == link && info.parts[x.part] == *part));
        }
    }
    let best = survey.best(&hand).expect("a surveyed candidate holds");
    assert!(best.holds && best.palm(&hand) && best.proximal(&hand) >= 2, "{best:?}");

    let dir = tempfile::tempdir().unwrap();
    let text = recipe_toml(
        &hand,
        &info,
        &best.contacts,
        &survey.weights,
        &survey.keys,
        &repo("datasets/hands/dlr_hit2/dlr_hit2.toml").display().to_string(),
        "surveyed in a test",
    );
    let path = dir.path().join("surveyed.toml");
    std::fs::write(&path, &text).unwrap();
    let read = load_recipe(&path).unwrap();
    assert_eq!(read.contacts.len(), best.contacts.len(), "{text}");
    for (r, c) in read.contacts.iter().zip(&best.contacts) {
        assert_eq!(contact_link(&hand, &r.link).as_ref(), Some(&c.link), "{text}");
        assert_eq!(r.part, info.parts[c.part]);
        assert!((r.at - c.canonical).norm() < 1e-3, "{:?} against {:?}", r.at, c.canonical);
        assert_eq!(r.weight, survey.weights.get(&c.link).copied().unwrap_or(1.0));
        assert_eq!(r.key, survey.keys.contains_key(&c.link));
    }
    author_grasp(&hand, &shapes, &mesh, &read, &info, &config).expect("a grasp that holds");

    let impossible = AuthorConfig {
        physics: Some(ValidateConfig { load_factor: 50.0, ..ValidateConfig::default() }),
        ..config
    };
    let none = survey_recipe(&hand, &shapes, &mesh, &recipe, &info, &impossible, 2).unwrap();
    assert_eq!(none.candidates.len(), 2);
    assert!(none.candidates.iter().all(|c| !c.holds) && none.best(&hand).is_none());
}
