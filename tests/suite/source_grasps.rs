//! The committed source grasps (datasets/grasps/, authored by scripts/author-grasps.sh): each
//! must, re-evaluated from its file alone, close to a force-closure grasp on its source object
//! and pass the functional judge against the recipe it was authored from.

use std::path::PathBuf;

use warpgrasp::datasets::{GroundTruth, InstanceInfo};
use warpgrasp::eval::{load_recipe, recipe_targets};
use warpgrasp::hand::{ClosingConfig, HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::load_mesh;
use warpgrasp::judge::{JudgeConfig, canonical_contacts, judge};
use warpgrasp::quality::{Contact, QualityConfig, QualityEvaluator, WrenchFrame};
use warpgrasp::replan::{CandidateContact, load_source_grasp};

use crate::common::repo;

#[test]
fn every_committed_source_grasp_is_fc_and_functional_against_its_recipe() {
    let hand = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo("datasets/grasps"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    // The paper's 14 source grasps plus 6 of mugs, bottles and hammers.
    assert_eq!(files.len(), 20, "{files:?}");
    for file in &files {
        let stem = file.file_stem().unwrap().to_string_lossy().to_string();
        // `drill_00_trigger`: object `drill_00`, recipe `drill_trigger`.
        let (object, grasp) = stem.rsplit_once('_').unwrap();
        let category = object.rsplit_once('_').unwrap().0;
        let recipe = load_recipe(repo(&format!("datasets/recipes/{category}_{grasp}.toml")))
            .unwrap_or_else(|e| panic!("{stem}: {e}"));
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
        assert!(quality.fc, "{stem}: not force closure");

        let mapped = recipe_targets(&hand, &mesh, &truth, &info, &recipe).unwrap();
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
        assert!(verdict.functional, "{stem}: not functional against its recipe: {verdict:?}");
        // The file records the recipe's key contacts for the judge of transfers.
        let keys: Vec<(String, String)> =
            source.key.iter().map(|(l, p)| (l.clone(), p.clone())).collect();
        let mut expected: Vec<(String, String)> = recipe
            .contacts
            .iter()
            .filter(|c| c.key)
            .map(|c| (c.link.clone(), c.part.clone()))
            .collect();
        expected.sort();
        assert_eq!(keys, expected, "{stem}");
    }
}
