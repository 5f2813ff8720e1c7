//! The functional judge on constructed cases over real dataset instances, against the
//! ground truth the instances share (the same triangles: the same face and barycentric point on
//! two instances are corresponding points), and `warpgrasp eval` on a reduced manifest: the
//! database's `functional` column against a brute-force judge, the tables against counts of the
//! database's rows.

use std::path::Path;
use std::process::Command;

use nalgebra::{Point3, UnitVector3, Vector3};
use warpgrasp::datasets::GroundTruth;
use warpgrasp::geometry::Mesh;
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

/// The barycentric weights of the point of triangle `abc` nearest to `p` (Ericson, Real-Time
/// Collision Detection, 5.1.5).
fn nearest_on_triangle(p: &Point3<f64>, [a, b, c]: [&Point3<f64>; 3]) -> [f64; 3] {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return [1.0 - v, v, 0.0];
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - w, w];
    }
    let (v, w) = (vb / (va + vb + vc), vc / (va + vb + vc));
    [1.0 - v - w, v, w]
}

/// The point of face `face` of `mesh` at barycentric weights `w`.
fn point_at(mesh: &Mesh, face: usize, w: [f64; 3]) -> Point3<f64> {
    let t = mesh.triangles()[face];
    let v = |k: usize| mesh.vertices()[t[k] as usize].coords * w[k];
    Point3::from(v(0) + v(1) + v(2))
}

/// The face of `mesh` nearest to `point` and the barycentric weights of its nearest point, by
/// trying every face.
fn nearest_face(mesh: &Mesh, point: &Point3<f64>) -> (usize, [f64; 3]) {
    let vertices = mesh.vertices();
    (0..mesh.triangles().len())
        .map(|f| {
            let t = mesh.triangles()[f].map(|i| &vertices[i as usize]);
            let w = nearest_on_triangle(point, t);
            (f, w, (point_at(mesh, f, w) - point).norm_squared())
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(f, w, _)| (f, w))
        .unwrap()
}

/// The part and canonical position of the surface point at (`face`, `w`) of a dataset
/// instance, from its per-vertex attributes (`part` of the corner with the largest weight, as
/// the dataset's convention says; `cx`, `cy`, `cz` interpolated).
fn canonical_at(mesh: &Mesh, face: usize, w: [f64; 3]) -> (usize, Point3<f64>) {
    let t = mesh.triangles()[face];
    let attribute = |name: &str| mesh.attribute(name).unwrap();
    let (cx, cy, cz, part) = (attribute("cx"), attribute("cy"), attribute("cz"), attribute("part"));
    let mut canonical = Point3::origin();
    for k in 0..3 {
        let i = t[k] as usize;
        canonical += Vector3::new(cx[i], cy[i], cz[i]) * w[k];
    }
    let corner = (0..3).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap();
    (part[t[corner] as usize] as usize, canonical)
}

/// The part and canonical position of the surface point of `mesh` nearest to `point`, by brute
/// force.
fn canonical_brute(mesh: &Mesh, point: &Point3<f64>) -> (usize, Point3<f64>) {
    let (face, w) = nearest_face(mesh, point);
    canonical_at(mesh, face, w)
}

/// The judge's rule, written out again: per weighted reference contact (link, canonical
/// position, weight) the canonical distance to the nearest judged contact (link, canonical
/// position, part) on its link; functional when those within `radius` carry at least
/// `min_share` of the weight and every key (link, part) is touched. The errors and the verdict.
fn brute_judge(
    reference: &[(String, Point3<f64>, f64)],
    keys: &[(String, usize)],
    judged: &[(String, Point3<f64>, usize)],
    radius: f64,
    min_share: f64,
) -> (Vec<Option<f64>>, bool) {
    let errors: Vec<Option<f64>> = reference
        .iter()
        .map(|(link, at, _)| {
            judged
                .iter()
                .filter(|(l, _, _)| l == link)
                .map(|(_, c, _)| (c - at).norm())
                .min_by(f64::total_cmp)
        })
        .collect();
    let total: f64 = reference.iter().map(|r| r.2).sum();
    let matched: f64 = reference
        .iter()
        .zip(&errors)
        .filter(|(_, e)| e.is_some_and(|e| e <= radius))
        .map(|(r, _)| r.2)
        .sum();
    let keys_ok =
        keys.iter().all(|(link, part)| judged.iter().any(|(l, _, p)| l == link && p == part));
    (errors, keys_ok && total > 0.0 && matched / total >= min_share)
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

    // The ground truth's canonical positions of the contacts are those of their nearest
    // surface points, found by trying every face.
    for c in &contacts {
        let (part, canonical) = truth.canonical_near(&c.point);
        let (brute_part, brute) = canonical_brute(&mesh, &c.point);
        assert_eq!(part, brute_part);
        assert!((canonical - brute).norm() < 1e-9, "{canonical} against {brute}");
    }

    // Its true correspondent on another drill: the instances share the template's triangles
    // (checked), so each contact's nearest face and barycentric point, found by trying every
    // face, is the same surface point on the other drill. The same grasp there: functional, with
    // no error.
    let other = load_mesh(repo("datasets/default/drill_03.ply"), &Default::default()).unwrap();
    assert_eq!(mesh.triangles(), other.triangles(), "the instances share their triangles");
    for name in ["cx", "cy", "cz", "part"] {
        assert_eq!(mesh.attribute(name), other.attribute(name), "{name}");
    }
    assert!(mesh.vertices() != other.vertices(), "the instances differ in shape");
    let other_truth = GroundTruth::new(&other).unwrap();
    let moved: Vec<CandidateContact> = contacts
        .iter()
        .map(|c| {
            let (face, w) = nearest_face(&mesh, &c.point);
            CandidateContact { point: point_at(&other, face, w), ..*c }
        })
        .collect();
    let shift = contacts.iter().zip(&moved).map(|(c, m)| (c.point - m.point).norm());
    assert!(shift.fold(0.0, f64::max) > 0.005, "the other drill's points are elsewhere");
    let across =
        judge(&reference, &keys, &canonical_contacts(&hand, &other_truth, &moved), &config);
    assert!(across.functional && across.keys_ok && across.share == 1.0, "{across:?}");
    assert!(across.errors.iter().all(|e| e.unwrap() < 1e-6), "{across:?}");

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
    for heading in
        ["Table I", "Table II", "Table III", "generated and selected", "sensitivity", "Failures"]
    {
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

    let rows = warpgrasp::output::read_rows(out.join("db")).unwrap();
    functional_column_is_the_brute_force_judge_s(&rows);
    tables_count_the_database_s_rows(&rows, &table1, &table3, &selection, &transfers);
}

/// The eval test's transfers: grasp name, source and target instance, category.
const EVAL_TRANSFERS: [(&str, &str, &str, &str); 2] =
    [("trigger", "drill_00", "drill_03", "drill"), ("handle", "mug_00", "mug_01", "mug")];

/// Every judged row's `functional` and `judge_errors` are what the judge's rule gives when
/// every contact, of the source grasp and of the candidate, is mapped to the canonical frame
/// through its nearest face found by trying every face; both verdicts occur.
fn functional_column_is_the_brute_force_judge_s(rows: &[warpgrasp::output::StoredRow]) {
    let hand = load_hand_description(repo("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
    let shapes = HandShapes::new(&hand).unwrap();
    let config = JudgeConfig::default();
    let instance = |name: &str| {
        load_mesh(repo(&format!("datasets/default/{name}.ply")), &Default::default()).unwrap()
    };
    let (mut functional, mut not) = (0, 0);
    for (grasp_name, source, target, category) in EVAL_TRANSFERS {
        let (source_mesh, target_mesh) = (instance(source), instance(target));
        let grasp = load_source_grasp(repo(&format!("datasets/grasps/{source}_{grasp_name}.toml")))
            .unwrap();
        let collider = ObjectCollider::new(&source_mesh).unwrap();
        let (_, contacts) =
            grasp.contacts(&hand, &shapes, &collider, &ClosingConfig::default()).unwrap();
        let reference: Vec<(String, Point3<f64>, f64)> = contacts
            .iter()
            .filter_map(|c| {
                Some((c.link.clone()?, canonical_brute(&source_mesh, &c.point).1, c.weight))
            })
            .collect();
        let parts = warpgrasp::datasets::category(category).unwrap();
        let keys: Vec<(String, usize)> = grasp
            .key
            .iter()
            .map(|(link, part)| (link.clone(), parts.part(part).unwrap()))
            .collect();
        assert!(!keys.is_empty(), "{category}: the grasp names its keys");
        let judged_rows: Vec<_> = rows
            .iter()
            .filter(|r| r.key.pair.target_object == target && r.functional.is_some())
            .collect();
        assert!(judged_rows.len() > 10, "{target}: {} judged rows", judged_rows.len());
        for r in judged_rows {
            let weights: Vec<f64> = reference.iter().map(|c| c.2).collect();
            assert_eq!(r.judge_weights, weights, "{target}: the reference contacts' weights");
            let judged: Vec<(String, Point3<f64>, usize)> = r
                .contact_links
                .iter()
                .zip(&r.contact_points)
                .map(|(link, p)| {
                    let (part, canonical) = canonical_brute(&target_mesh, &Point3::from(*p));
                    (link.clone(), canonical, part)
                })
                .collect();
            let (errors, verdict) =
                brute_judge(&reference, &keys, &judged, config.radius, config.min_share);
            let what = format!(
                "{target} {:?} variant {} {:?} {}",
                r.key.method, r.variant, r.stage, r.sample
            );
            assert_eq!(r.functional, Some(verdict), "{what}: {errors:?}");
            assert_eq!(r.judge_errors.len(), errors.len(), "{what}");
            for (stored, brute) in r.judge_errors.iter().zip(&errors) {
                match (stored, brute) {
                    (Some(s), Some(b)) => assert!((s - b).abs() < 1e-9, "{what}: {s} against {b}"),
                    (None, None) => {}
                    _ => panic!("{what}: {:?} against {errors:?}", r.judge_errors),
                }
            }
            if verdict {
                functional += 1;
            } else {
                not += 1;
            }
        }
    }
    assert!(functional > 0 && not > 0, "{functional} functional rows, {not} not: both must occur");
}

/// The report's tables against counts of the database's rows: per transfer (grasp, target,
/// method) its selected row, valid when `ok`, a success when also functional; a functional
/// candidate generated when any `ok` row is functional, and a functional one that holds when
/// any `ok` row is functional and held in the simulation.
fn tables_count_the_database_s_rows(
    rows: &[warpgrasp::output::StoredRow],
    table1: &[Vec<String>],
    table3: &[Vec<String>],
    selection: &[Vec<String>],
    transfers: &[Vec<String>],
) {
    use warpgrasp::replan::{Method, Status};
    let cell = |table: &[Vec<String>], label: &str| -> (usize, usize) {
        let total = table[0].iter().position(|h| h == "total").unwrap();
        let row = table.iter().find(|r| r[0] == label).unwrap_or_else(|| panic!("no {label:?}"));
        fraction(&row[total])
    };
    // Per method name: the transfers counted under each heading.
    let mut counted = std::collections::BTreeMap::<(&str, &str), usize>::new();
    let mut stages = std::collections::BTreeMap::<&str, usize>::new();
    for method in [Method::Warped, Method::Naive] {
        let m = method.name();
        for (_, _, target, _) in EVAL_TRANSFERS {
            let of: Vec<_> = rows
                .iter()
                .filter(|r| r.key.pair.target_object == target && r.key.method == method)
                .collect();
            let selected: Vec<_> = of.iter().filter(|r| r.selected).collect();
            assert!(selected.len() <= 1, "{target} {m}: {} selected", selected.len());
            let chosen = selected.first().filter(|r| r.status == Status::Ok);
            let success = chosen.is_some_and(|r| r.functional == Some(true));
            let valid_rows = of.iter().filter(|r| r.status == Status::Ok);
            let valid = valid_rows.clone().count();
            let functional = valid_rows.clone().filter(|r| r.functional == Some(true)).count();
            let holding = valid_rows
                .filter(|r| r.functional == Some(true) && r.sim_pass == Some(true))
                .count();
            for (what, yes) in [
                ("success", success),
                ("stable", chosen.is_some()),
                ("generated", functional > 0),
                ("holding", holding > 0),
            ] {
                *counted.entry((m, what)).or_default() += usize::from(yes);
            }
            if success && method == Method::Warped {
                *stages.entry(chosen.unwrap().stage.name()).or_default() += 1;
            }
            // Its line in transfers.csv.
            let line = transfers
                .iter()
                .find(|r| r[2] == target && r[3] == m)
                .unwrap_or_else(|| panic!("transfers.csv has no {target} {m}"));
            assert_eq!(line[4], if success { "yes" } else { "no" }, "{line:?}");
            assert_eq!(fraction(&line[8]), (functional, valid), "{line:?}");
        }
    }
    let n = EVAL_TRANSFERS.len();
    let count = |m: &str, what: &str| counted.get(&(m, what)).copied().unwrap_or(0);
    for (m, label) in [("warped", "with warps"), ("naive", "naive")] {
        assert_eq!(cell(table3, label), (count(m, "success"), n));
        assert_eq!(cell(table3, &format!("{label}, stable")), (count(m, "stable"), n));
        for (row, what) in [
            ("a functional candidate generated", "generated"),
            ("selected functional", "success"),
            ("a simulated candidate functional and holding", "holding"),
        ] {
            assert_eq!(cell(selection, &format!("{label}, {row}")), (count(m, what), n), "{row}");
        }
    }
    for stage in ["feasibility", "sampling", "realignment"] {
        let k = stages.get(stage).copied().unwrap_or(0);
        assert_eq!(cell(table1, stage), (k, count("warped", "success")), "{stage}");
    }
}

/// A generation manifest from its `hand = ` line on, less comments, blank lines and the tables
/// named in `skip`: what two manifests with the same sources and parameters share.
fn manifest_body(name: &str, skip: &[&str]) -> Vec<String> {
    let text = std::fs::read_to_string(repo(name)).unwrap();
    let mut lines = Vec::new();
    let mut skipping = false;
    for line in text.lines().skip_while(|l| !l.starts_with("hand = ")) {
        if line.starts_with('[') {
            skipping = skip.contains(&line);
        }
        let line = line.split('#').next().unwrap().trim_end();
        if !skipping && !line.is_empty() {
            lines.push(line.to_string());
        }
    }
    lines
}

#[test]
fn the_development_manifest_has_the_evaluations_sources_and_parameters() {
    // datasets/eval-dev.toml is datasets/eval.toml with other targets.
    let eval = manifest_body("datasets/eval.toml", &["[[target]]"]);
    let dev = manifest_body("datasets/eval-dev.toml", &["[[target]]"]);
    assert!(eval.iter().filter(|l| *l == "[[source]]").count() >= 10, "{eval:?}");
    assert_eq!(eval, dev);
    // Every development target is a glob into datasets/dev/, never a default instance.
    let dev_text = std::fs::read_to_string(repo("datasets/eval-dev.toml")).unwrap();
    assert!(!dev_text.contains("meshes = "));
    assert_eq!(dev_text.matches("glob = \"dev/dev_").count(), 7);
}

#[test]
fn the_nightly_manifest_is_the_evaluation_onto_thirty_fresh_instances_per_category() {
    // datasets/nightly.toml is datasets/eval.toml with other targets, the simplified simulation
    // mesh and only the nearest 75 % of the pose samples closed; its targets are
    // datasets/wide.toml's sets, 30 per category, from a seed neither the default set nor the
    // development set uses.
    let skip = ["[[target]]", "[parameters.physics]"];
    let eval = manifest_body("datasets/eval.toml", &skip);
    let mut nightly_body = manifest_body("datasets/nightly.toml", &skip);
    let share = nightly_body.iter().position(|l| l == "sample_share = 0.75");
    nightly_body.remove(share.expect("the nightly closes the 75 % nearest pose samples"));
    assert_eq!(eval, nightly_body);
    let nightly = std::fs::read_to_string(repo("datasets/nightly.toml")).unwrap();
    assert!(nightly.contains("[parameters.physics]\nmesh_tolerance = 0.0005"), "{nightly}");
    let globs: Vec<&str> = nightly
        .lines()
        .filter_map(|l| l.strip_prefix("glob = \"wide/wide_")?.strip_suffix("_*.ply\""))
        .collect();
    assert!(!nightly.contains("meshes = "));
    let sets = |name: &str| warpgrasp::datasets::DatasetManifest::load(repo(name)).unwrap().set;
    let wide = sets("datasets/wide.toml");
    let categories: Vec<&str> = wide.iter().map(|s| s.category.as_str()).collect();
    assert_eq!(globs, categories);
    let used: Vec<u64> = sets("datasets/default.toml")
        .iter()
        .chain(&sets("datasets/dev.toml"))
        .map(|s| s.seed)
        .collect();
    for set in &wide {
        assert_eq!((set.count, set.prefix.as_str()), (30, "wide_"), "{set:?}");
        assert!(!used.contains(&set.seed), "{set:?}");
    }
}
