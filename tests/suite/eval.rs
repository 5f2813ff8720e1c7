//! The functional judge on constructed cases over real dataset instances, and `warpgrasp eval`
//! on a reduced manifest with consistent tables.

use std::path::Path;
use std::process::Command;

use nalgebra::{UnitVector3, Vector3};
use warpgrasp::datasets::GroundTruth;
use warpgrasp::hand::{ClosingConfig, Hand, HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::load_mesh;
use warpgrasp::judge::{CanonicalContact, JudgeConfig, KeyContact, canonical_contacts, judge};
use warpgrasp::replan::{CandidateContact, load_source_grasp};

use crate::common::repo;

/// The committed drill trigger grasp's contacts on drill_00, as candidate contacts.
fn drill_contacts(hand: &Hand) -> (warpgrasp::geometry::Mesh, Vec<CandidateContact>) {
    let shapes = HandShapes::new(hand).unwrap();
    let mesh = load_mesh(repo("datasets/default/drill_00.ply"), &Default::default()).unwrap();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let grasp = load_source_grasp(repo("datasets/grasps/drill_00_trigger.toml")).unwrap();
    let (_, contacts) =
        grasp.contacts(hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
    let contacts = contacts
        .iter()
        .map(|c| CandidateContact {
            link: hand.model.link(c.link.as_deref().unwrap()).unwrap(),
            point: c.point,
            normal: UnitVector3::new_normalize(c.normal),
        })
        .collect();
    (mesh, contacts)
}

fn weighted(contacts: Vec<CanonicalContact>) -> Vec<CanonicalContact> {
    contacts.into_iter().map(|c| CanonicalContact { weight: 1.0, ..c }).collect()
}

#[test]
fn the_judge_accepts_a_grasp_itself_and_its_true_correspondent_and_rejects_moved_contacts() {
    let hand = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let (mesh, contacts) = drill_contacts(&hand);
    let truth = GroundTruth::new(&mesh).unwrap();
    let collider = ObjectCollider::new(&mesh).unwrap();
    let reference = weighted(canonical_contacts(&hand, &truth, &contacts));
    let trigger = 2; // drill parts: body, grip, trigger, battery, chuck
    let keys = [KeyContact { link: "index_distal".into(), part: trigger }];
    let config = JudgeConfig::default();
    assert!(reference.len() >= 3);

    // Itself: every error zero.
    let same = judge(&reference, &keys, &reference, &config);
    assert!(same.functional && same.keys_ok && same.share == 1.0, "{same:?}");
    assert!(same.errors.iter().all(|e| e.unwrap() < 1e-9));

    // Its ground-truth correspondent on another drill: the same grasp, so functional.
    let other = load_mesh(repo("datasets/default/drill_03.ply"), &Default::default()).unwrap();
    let other_truth = GroundTruth::new(&other).unwrap();
    let moved: Vec<CandidateContact> = contacts
        .iter()
        .map(|c| {
            let (part, canonical) = truth.canonical_near(&c.point);
            let there = other_truth.locate(part, &canonical).unwrap();
            CandidateContact { point: there.point, ..*c }
        })
        .collect();
    let across =
        judge(&reference, &keys, &canonical_contacts(&hand, &other_truth, &moved), &config);
    assert!(across.functional, "{across:?}");
    assert!(across.errors.iter().all(|e| e.unwrap() < 0.003), "{across:?}");

    // Every contact slid 30 mm over the surface (moved, then projected back): not functional.
    let slid: Vec<CandidateContact> = contacts
        .iter()
        .map(|c| {
            let tangent = c.normal.cross(&Vector3::z()).normalize();
            let away = c.point + 0.03 * tangent;
            CandidateContact { point: collider.nearest(&away).point, ..*c }
        })
        .collect();
    let judged = canonical_contacts(&hand, &truth, &slid);
    let far = judge(&reference, &keys, &judged, &config);
    assert!(!far.functional, "{far:?}");
    assert!(far.share < config.min_share, "{far:?}");

    // The index fingertip off the trigger, on the grip: the key contact fails.
    let mut wrong = reference.clone();
    let index = wrong.iter().position(|c| c.link == "index_distal").unwrap();
    wrong[index].part = 1;
    let off = judge(&reference, &keys, &wrong, &config);
    assert!(!off.keys_ok && !off.functional, "{off:?}");
}

/// The cells of a CSV file, with RFC 4180 quotes (cells holding commas or quotes).
fn read_csv(path: &Path) -> Vec<Vec<String>> {
    let cells = |line: &str| {
        let (mut cells, mut cell, mut quoted) = (Vec::new(), String::new(), false);
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', true) if chars.peek() == Some(&'"') => {
                    cell.push('"');
                    chars.next();
                }
                ('"', _) => quoted = !quoted,
                (',', false) => cells.push(std::mem::take(&mut cell)),
                (c, _) => cell.push(c),
            }
        }
        cells.push(cell);
        cells
    };
    std::fs::read_to_string(path).unwrap().lines().map(cells).collect()
}

fn fraction(cell: &str) -> (usize, usize) {
    let (k, n) = cell.split_once('/').unwrap();
    (k.parse().unwrap(), n.parse().unwrap())
}

#[test]
fn eval_on_a_reduced_manifest_writes_consistent_tables() {
    let dir = tempfile::tempdir().unwrap();
    let path = |p: &str| repo(p).display().to_string();
    let manifest = dir.path().join("eval.toml");
    std::fs::write(
        &manifest,
        format!(
            r#"hand = "{hand}"
[parameters]
variants = 2
pose_samples = 8
realignments = 3
[[source]]
name = "drill_00"
category = "drill"
mesh = "{drill}"
grasps = [{{ name = "trigger", file = "{grasp}" }}]
[[source]]
name = "mug_00"
category = "mug"
mesh = "{mug}"
grasps = [{{ name = "handle", file = "{mug_grasp}" }}]
[[target]]
category = "drill"
meshes = ["{target}"]
[[target]]
category = "mug"
meshes = ["{mug_target}"]
"#,
            hand = path("datasets/hands/dlr_hit2/dlr_hit2.toml"),
            drill = path("datasets/default/drill_00.ply"),
            grasp = path("datasets/grasps/drill_00_trigger.toml"),
            target = path("datasets/default/drill_03.ply"),
            mug = path("datasets/default/mug_00.ply"),
            mug_grasp = path("datasets/grasps/mug_00_handle.toml"),
            mug_target = path("datasets/default/mug_01.ply"),
        ),
    )
    .unwrap();
    let out = dir.path().join("report");
    let run = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(["eval", manifest.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"])
        .args(["--pregrasp", "open"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(summary["transfers"], 2);

    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for heading in [
        "Table I",
        "Table II",
        "Table III",
        "generated and selected",
        "sensitivity",
        "Failures",
        "87.5 %",
    ] {
        assert!(report.contains(heading), "report.md lacks {heading:?}");
    }
    // The settings that generated the database, from its metadata: the flag's and the default.
    assert!(report.contains("selection `contacts`, pre-grasp `open`"), "{report}");
    // Table III: both methods judged on the same 2 transfers per total.
    let table3 = read_csv(&out.join("table3.csv"));
    let total = table3[0].iter().position(|h| h == "total").unwrap();
    let (warped, n) = fraction(&table3[1][total]);
    let (naive, m) = fraction(&table3[2][total]);
    assert_eq!((n, m), (2, 2));
    assert_eq!(summary["warped_functional"], warped);
    assert_eq!(summary["naive_functional"], naive);
    // Table I: the phases of the functional warped transfers add up to the functional total.
    let table1 = read_csv(&out.join("table1.csv"));
    let phases: usize = table1[1..].iter().map(|r| fraction(&r[total]).0).sum();
    assert_eq!(phases, warped);
    assert!(table1[1..].iter().all(|r| fraction(&r[total]).1 == warped));
    // transfers.csv: each transfer once per method, every row as wide as the header; a
    // successful transfer had a functional valid candidate to select, and there are no more of
    // them than valid ones.
    let transfers = read_csv(&out.join("transfers.csv"));
    assert_eq!(transfers.len(), 1 + 4);
    assert!(transfers.iter().all(|r| r.len() == transfers[0].len()), "{transfers:?}");
    assert_eq!(transfers.iter().filter(|r| r[3] == "naive").count(), 2);
    let column = |name: &str| transfers[0].iter().position(|h| h == name).unwrap();
    let (success, candidates) = (column("success"), column("functional candidates"));
    for r in &transfers[1..] {
        let (functional, valid) = fraction(&r[candidates]);
        assert!(functional <= valid, "{r:?}");
        assert!(r[success] == "no" || functional >= 1, "{r:?}");
        // The selected grasp is functional exactly when the best-scored functional candidate
        // ranks first: the evaluation orders candidates as the selection did.
        let rank = &r[column("functional rank")];
        assert_eq!(r[success] == "yes", rank == "1", "{r:?}");
        assert_eq!(functional == 0, rank == "-", "{r:?}");
    }
    // The selection table: generated bounds selected in every cell, and the selected rows are
    // Table III's successes.
    let selection = read_csv(&out.join("selection.csv"));
    assert_eq!(selection[0], table3[0]);
    for (generated, selected) in [(1, 2), (3, 4)] {
        for (g, s) in selection[generated][1..].iter().zip(&selection[selected][1..]) {
            let ((g, n), (s, m)) = (fraction(g), fraction(s));
            assert!(s <= g && n == m, "{:?}", selection);
        }
    }
    assert_eq!(fraction(&selection[2][total]).0, warped);
    assert_eq!(fraction(&selection[4][total]).0, naive);
    assert_eq!(summary["warped_generated"], fraction(&selection[1][total]).0);
    assert_eq!(summary["naive_generated"], fraction(&selection[3][total]).0);
}

#[test]
fn the_development_manifest_has_the_evaluations_sources_and_parameters() {
    // datasets/eval-dev.toml is datasets/eval.toml with other targets: everything from the hand
    // on, less the [[target]] tables and comments, must be the same text.
    let body = |name: &str| {
        let text = std::fs::read_to_string(repo(name)).unwrap();
        let mut lines = Vec::new();
        let mut in_target = false;
        for line in text.lines().skip_while(|l| !l.starts_with("hand = ")) {
            if line.starts_with("[[") || line.starts_with('[') {
                in_target = line == "[[target]]";
            }
            let line = line.split('#').next().unwrap().trim_end();
            if !in_target && !line.is_empty() {
                lines.push(line.to_string());
            }
        }
        lines
    };
    let (eval, dev) = (body("datasets/eval.toml"), body("datasets/eval-dev.toml"));
    assert!(eval.iter().filter(|l| *l == "[[source]]").count() >= 10, "{eval:?}");
    assert_eq!(eval, dev);
    // Every development target is a glob into datasets/dev/, never a default instance.
    let dev_text = std::fs::read_to_string(repo("datasets/eval-dev.toml")).unwrap();
    assert!(!dev_text.contains("meshes = "));
    assert_eq!(dev_text.matches("glob = \"dev/dev_").count(), 7);
}
