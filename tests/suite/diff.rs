//! `warpgrasp diff` as a nightly job runs it, on three small databases with ground truth (two
//! bottle grasps onto two bottles, both methods): a database against itself, against one
//! generated with another seed (the label flips it lists are those pandas finds in the files),
//! and against one without an object (its transfers only in OLD, nothing else changed).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;
use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};

use crate::common::{TestManifest, repo_str, table, warpgrasp};

/// The databases: `seed0` and `seed1` over both bottles, `missing` with seed 0 but without
/// `bottle_02`.
struct Databases {
    seed0: PathBuf,
    seed1: PathBuf,
    missing: PathBuf,
}

/// Generated once for every test of this module.
fn databases() -> &'static Databases {
    static DATABASES: OnceLock<Databases> = OnceLock::new();
    DATABASES.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap().keep();
        let build = |name: &str, seed: u64, targets: &[&str]| -> PathBuf {
            let folder = dir.join(name);
            std::fs::create_dir_all(&folder).unwrap();
            let manifest = TestManifest {
                seed: Some(seed),
                parameters: "variants = 2\npose_samples = 4\nrealignments = 2",
                category: "bottle",
                source: ("bottle_00", repo_str("datasets/default/bottle_00.ply")),
                grasps: vec![
                    ("body", repo_str("datasets/grasps/bottle_00_body.toml")),
                    ("neck", repo_str("datasets/grasps/bottle_00_neck.toml")),
                ],
                targets: targets
                    .iter()
                    .map(|t| repo_str(&format!("datasets/default/{t}.ply")))
                    .collect(),
            }
            .write(&folder);
            let db = folder.join("db");
            let options = GenerateOptions {
                out: db.clone(),
                shard: Shard::ALL,
                resume: false,
                threads: Some(2),
            };
            let summary = generate(&load_manifest(manifest).unwrap(), &options, &|_| {}).unwrap();
            assert_eq!(summary.failed, 0);
            db
        };
        Databases {
            seed0: build("seed0", 0, &["bottle_01", "bottle_02"]),
            seed1: build("seed1", 1, &["bottle_01", "bottle_02"]),
            missing: build("missing", 0, &["bottle_01"]),
        }
    })
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// `diff OLD NEW --json` with `extra` arguments: the exit status and the report.
fn diff_json(old: &Path, new: &Path, extra: &[&str]) -> (Option<i32>, Value) {
    let mut args = vec!["diff", text(old), text(new), "--json"];
    args.extend(extra);
    let output = warpgrasp(&args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let report = serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}\n{stderr}", String::from_utf8_lossy(&output.stdout)));
    (output.status.code(), report)
}

/// The group of `report` for `category` and `method` (`null` for all).
fn group(report: &Value, category: Value, method: Value) -> &Value {
    report["groups"]
        .as_array()
        .unwrap()
        .iter()
        .find(|g| g["category"] == category && g["method"] == method)
        .unwrap_or_else(|| panic!("no group {category} {method} in {report}"))
}

/// Every flip of the report, as (category, source object, source grasp, target, method, label,
/// old, new), sorted.
fn flips(report: &Value) -> Vec<Value> {
    let mut found: Vec<Value> = report["groups"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|g| !g["category"].is_null() && !g["method"].is_null())
        .flat_map(|g| g["labels"].as_array().unwrap().iter())
        .flat_map(|l| l["flips"].as_array().unwrap().iter())
        .map(|f| {
            let k = &f["key"];
            serde_json::json!([
                k["category"],
                k["source_object"],
                k["source_grasp"],
                k["target_object"],
                k["method"],
                f["label"],
                f["old"],
                f["new"]
            ])
        })
        .collect();
    found.sort_by_key(|v| v.to_string());
    found
}

/// pandas' reading of the two databases: per transfer both hold, its selected row's labels in
/// each (None where null or nothing selected) and those that differ; per (category, method),
/// candidate rows, valid rows and transfers with a selected grasp.
const PANDAS: &str = r#"
import json, sys
import pandas as pd

IDS = ["category", "source_object", "source_grasp", "target_object", "method"]
LABELS = ["fc", "sim_pass", "functional", "keys_ok"]

def load(path):
    frame = pd.read_parquet(path)
    for c in IDS + ["status"]:
        frame[c] = frame[c].astype(str)
    return frame

def selected(frame):
    keys = frame[IDS].drop_duplicates()
    chosen = frame[frame["selected"]].drop_duplicates(subset=IDS)[IDS + LABELS]
    return keys.merge(chosen, on=IDS, how="left").set_index(IDS)

def value(v):
    return None if pd.isna(v) else bool(v)

old, new = load(sys.argv[1]), load(sys.argv[2])
a, b = selected(old), selected(new)
common = a.index.intersection(b.index)
flips = []
for key in common:
    for label in LABELS:
        x, y = value(a.loc[key, label]), value(b.loc[key, label])
        if x != y:
            flips.append(list(key) + [label, x, y])
flips.sort(key=lambda f: json.dumps(f))
counts = {}
for name, frame in (("old", old), ("new", new)):
    rows = frame[~frame["status"].isin(["skipped", "failed"])]
    for (category, method), g in rows.groupby(["category", "method"]):
        counts.setdefault(f"{category} {method}", {})[name] = [
            len(g), int((g["status"] == "ok").sum()),
            int(frame[(frame["category"] == category) & (frame["method"] == method)]
                .groupby(IDS)["selected"].any().sum())]
print(json.dumps({"flips": flips, "counts": counts}))
"#;

#[test]
fn a_database_against_itself_has_no_change() {
    let dbs = databases();
    let (status, report) = diff_json(
        &dbs.seed0,
        &dbs.seed0,
        &["--fail-on", "functional-drop=0", "--fail-on", "slowdown=1"],
    );
    assert_eq!(status, Some(0), "{report}");
    assert!(flips(&report).is_empty(), "{report}");
    let all = group(&report, Value::Null, Value::Null);
    assert_eq!(all["changed"], 0);
    assert_eq!(all["time_ratio"], 1.0);
    assert_eq!(all["transfers"]["old"], 8, "2 grasps x 2 targets x 2 methods");
    assert_eq!(report["rows"]["matched"], report["rows"]["old"]);
    assert_eq!(report["failed"], false);
    for side in ["old", "new"] {
        let only = &report["only"][side];
        assert!(only["objects"].as_array().unwrap().is_empty(), "{report}");
        assert!(only["transfers"].as_array().unwrap().is_empty(), "{report}");
    }
    // The human table says so, and --exact finds every column equal.
    let human = warpgrasp(&["diff", text(&dbs.seed0), text(&dbs.seed0)]);
    let table = String::from_utf8_lossy(&human.stdout);
    assert!(human.status.success() && table.contains("no change"), "{table}");
    let exact = warpgrasp(&["diff", "--exact", text(&dbs.seed0), text(&dbs.seed0)]);
    let said = String::from_utf8_lossy(&exact.stdout);
    assert!(exact.status.success(), "{said}");
    assert!(said.contains(&format!("{} rows", table_rows(&dbs.seed0))) && said.contains("equal"));
}

fn table_rows(db: &Path) -> usize {
    table(db).len()
}

#[test]
fn another_seed_flips_the_labels_pandas_finds() {
    let dbs = databases();
    let python = crate::common::python().expect(
        "no Python with pandas: run the tests through scripts/test.sh, which installs it into \
         target/pyenv, or set WARPGRASP_PYTHON",
    );
    let (status, report) = diff_json(&dbs.seed0, &dbs.seed1, &[]);
    assert_eq!(status, Some(0), "no threshold, no failure");
    let run = Command::new(python)
        .args(["-c", PANDAS, text(&dbs.seed0), text(&dbs.seed1)])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let truth: Value = serde_json::from_slice(&run.stdout).unwrap();
    let mut expected: Vec<Value> = truth["flips"].as_array().unwrap().clone();
    expected.sort_by_key(|v| v.to_string());
    assert!(!expected.is_empty(), "another seed should flip some label: {truth}");
    assert_eq!(flips(&report), expected);
    // The counts per category and method, side by side, are pandas' too.
    for (name, sides) in truth["counts"].as_object().unwrap() {
        let (category, method) = name.split_once(' ').unwrap();
        let g = group(&report, category.into(), method.into());
        for side in ["old", "new"] {
            let [candidates, valid, selected] = [0, 1, 2].map(|k| sides[side][k].clone());
            assert_eq!(g["candidates"][side], candidates, "{name} {side}");
            assert_eq!(g["valid"][side], valid, "{name} {side}");
            assert_eq!(g["selected"][side], selected, "{name} {side}");
        }
    }
    // Thresholds: the net functional change decides `functional-drop`, both ways round.
    let all = group(&report, Value::Null, Value::Null);
    let functional =
        all["labels"].as_array().unwrap().iter().find(|l| l["label"] == "functional").unwrap();
    let drop = functional["lost"].as_i64().unwrap() - functional["gained"].as_i64().unwrap();
    assert_ne!(drop, 0, "the seeds should differ in functional transfers: {functional}");
    let (forward, backward) =
        if drop > 0 { (&dbs.seed0, &dbs.seed1) } else { (&dbs.seed1, &dbs.seed0) };
    let at = |limit: i64| format!("functional-drop={limit}");
    let (status, checked) = diff_json(forward, backward, &["--fail-on", &at(drop.abs() - 1)]);
    assert_eq!(status, Some(5), "{}", checked["fail_on"]);
    assert_eq!(checked["failed"], true);
    let (status, _) = diff_json(forward, backward, &["--fail-on", &at(drop.abs())]);
    assert_eq!(status, Some(0));
    let (status, _) = diff_json(backward, forward, &["--fail-on", "functional-drop=0"]);
    assert_eq!(status, Some(0), "a gain is no drop");
    // --exact: different, status 5, naming differing columns and the first rows.
    let exact = warpgrasp(&["diff", "--exact", text(&dbs.seed0), text(&dbs.seed1), "--limit", "3"]);
    let said = String::from_utf8_lossy(&exact.stdout);
    assert_eq!(exact.status.code(), Some(5), "{said}");
    assert!(said.contains("differing columns") && said.contains("hand_pose"), "{said}");
    assert_eq!(said.lines().filter(|l| l.starts_with("    bottle/")).count(), 3, "{said}");
}

#[test]
fn a_database_missing_an_object_lists_its_transfers_only_in_old() {
    let dbs = databases();
    let (status, report) = diff_json(&dbs.seed0, &dbs.missing, &["--fail-on", "missing=4"]);
    assert_eq!(status, Some(0), "{}", report["fail_on"]);
    let only = &report["only"]["old"];
    assert_eq!(only["objects"], serde_json::json!(["bottle/bottle_02"]));
    assert!(only["grasps"].as_array().unwrap().is_empty());
    let transfers = only["transfers"].as_array().unwrap();
    assert_eq!(transfers.len(), 4, "2 grasps x 2 methods: {only}");
    assert!(transfers.iter().all(|t| t["target_object"] == "bottle_02"), "{only}");
    let none = &report["only"]["new"];
    assert!(
        none["objects"].as_array().unwrap().is_empty()
            && none["transfers"].as_array().unwrap().is_empty()
    );
    // The seeds come from the ids, so the other object's transfers are as they were.
    assert!(flips(&report).is_empty(), "{report}");
    let all = group(&report, Value::Null, Value::Null);
    assert_eq!(all["changed"], 0);
    assert_eq!(all["common"], 4);
    assert_eq!(
        (all["transfers"]["old"].as_u64(), all["transfers"]["new"].as_u64()),
        (Some(8), Some(4))
    );
    let seed0 = table(&dbs.seed0);
    let of_bottle_02 = seed0.rows_where("target_object", "bottle_02").len();
    assert_eq!(report["rows"]["matched"], seed0.len() - of_bottle_02);
    let (status, _) = diff_json(&dbs.seed0, &dbs.missing, &["--fail-on", "missing=3"]);
    assert_eq!(status, Some(5));
    // --exact: the rows of bottle_02 only in OLD, every other row equal.
    let exact = warpgrasp(&["diff", "--exact", text(&dbs.seed0), text(&dbs.missing), "--json"]);
    assert_eq!(exact.status.code(), Some(5));
    let exact: Value = serde_json::from_slice(&exact.stdout).unwrap();
    assert_eq!(exact["only_rows"]["old"], of_bottle_02);
    assert_eq!(exact["only_rows"]["new"], 0);
    assert!(exact["differing"].as_array().unwrap().is_empty(), "{exact}");
    assert_eq!(exact["equal"], false);
}

#[test]
fn a_bad_threshold_is_a_command_line_error_naming_the_names() {
    let output = warpgrasp(&["diff", "a", "b", "--fail-on", "speed=2"]);
    assert_eq!(output.status.code(), Some(2));
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("functional-drop") && message.contains("slowdown"), "{message}");
    let output = warpgrasp(&["diff", "a", "b", "--fail-on", "slowdown=0"]);
    assert_eq!(output.status.code(), Some(2));
    let output = warpgrasp(&["diff", "no/such/db", "no/such/db"]);
    assert_eq!(output.status.code(), Some(1), "an unreadable database is an error, not a diff");
}
