//! Target names in the database: objects whose files share a name (YCB's layout, one
//! `nontextured.ply` per folder) get names that tell them apart, their own rows, and the rows a
//! run of each alone gives; what cannot be told apart is refused before any work.

use std::path::{Path, PathBuf};

use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};

use crate::common::{Table, assert_same_tables, repo_str, table};

/// A bottle manifest onto `targets` (TOML entries of `meshes`, written as they are).
fn manifest(dir: &Path, file: &str, targets: &[String]) -> PathBuf {
    let path = dir.join(file);
    let text = format!(
        "hand = {:?}\nseed = 4\n[parameters]\nvariants = 1\npose_samples = 3\nrealignments = 1\n\
         [[source]]\nname = \"demo_bottle\"\ncategory = \"bottle\"\nmesh = {:?}\n\
         grasps = [{{ name = \"wrap\", file = {:?} }}]\n[[target]]\ncategory = \"bottle\"\n\
         meshes = [{}]\n",
        repo_str("datasets/hands/dlr_hit2/dlr_hit2.toml"),
        repo_str("datasets/demo/bottle.obj"),
        repo_str("datasets/demo/bottle_grasp.toml"),
        targets.join(", "),
    );
    std::fs::write(&path, text).unwrap();
    path
}

/// Two different default-set bottles copied to `DIR/mustard/nontextured.ply` and
/// `DIR/bleach/nontextured.ply`.
fn same_file_names(dir: &Path) -> [PathBuf; 2] {
    let copy = |from: &str, folder: &str| {
        let to = dir.join(folder).join("nontextured.ply");
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(repo_str(from), &to).unwrap();
        to
    };
    [
        copy("datasets/default/bottle_00.ply", "mustard"),
        copy("datasets/default/bottle_01.ply", "bleach"),
    ]
}

/// The rows of a one-process run of `manifest`, every column but the run times (which differ
/// run to run).
fn run(manifest: &Path, out: &Path) -> Table {
    let manifest = load_manifest(manifest).unwrap();
    let options =
        GenerateOptions { out: out.into(), shard: Shard::ALL, resume: false, threads: None };
    let summary = generate(&manifest, &options, &|_| {}).unwrap();
    assert_eq!(summary.failed, 0);
    table(out)
}

#[test]
fn meshes_with_one_file_name_get_their_folder_names_and_the_rows_of_separate_runs() {
    let dir = tempfile::tempdir().unwrap();
    let [mustard, bleach] = same_file_names(dir.path());
    let path = |p: &Path| format!("{:?}", p.display().to_string());
    let both = manifest(dir.path(), "both.toml", &[path(&mustard), path(&bleach)]);
    let names: Vec<String> =
        load_manifest(&both).unwrap().targets.into_iter().map(|t| t.name).collect();
    assert_eq!(names, ["mustard", "bleach"]);
    let together = run(&both, &dir.path().join("both"));
    let (m, b) = (
        together.rows_where("target_object", "mustard"),
        together.rows_where("target_object", "bleach"),
    );
    assert_eq!(m.len() + b.len(), together.len(), "every row names one of the two");
    assert!(!m.is_empty() && m.len() == b.len());
    // Different objects: the outcomes differ, not only the names.
    let outcome = |t: &Table| (t.column("hand_pose").join(" "), t.column("f_g").join(" "));
    assert_ne!(outcome(&m), outcome(&b));
    // Each alone, under the name it had beside the other, gives the same rows.
    for (name, mesh, rows) in [("mustard", &mustard, m), ("bleach", &bleach, b)] {
        let entry = format!("{{ name = {name:?}, mesh = {} }}", path(mesh));
        let alone = manifest(dir.path(), &format!("{name}.toml"), &[entry]);
        assert_same_tables(&run(&alone, &dir.path().join(name)), &rows, name);
    }
}

#[test]
fn targets_that_would_share_a_name_are_refused_naming_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let [mustard, bleach] = same_file_names(dir.path());
    let path = |p: &Path| format!("{:?}", p.display().to_string());
    // A given name equal to another target's derived one (the file stem: it is the only unnamed
    // `nontextured`).
    let clash = format!("{{ name = \"nontextured\", mesh = {} }}", path(&mustard));
    let named = manifest(dir.path(), "named.toml", &[clash, path(&bleach)]);
    let message = load_manifest(&named).unwrap_err().to_string();
    for expected in ["named.toml", "target[0].meshes[0]", "target[0].meshes[1]", "\"nontextured\""]
    {
        assert!(message.contains(expected), "{expected:?} missing from: {message}");
    }
    assert!(message.contains(&mustard.canonicalize().unwrap().display().to_string()), "{message}");
    assert!(message.contains(&bleach.canonicalize().unwrap().display().to_string()), "{message}");
    // One file listed twice, spelled two ways.
    let twice = dir.path().join("mustard/../mustard/nontextured.ply");
    let listed = manifest(dir.path(), "twice.toml", &[path(&mustard), path(&twice)]);
    let message = load_manifest(&listed).unwrap_err().to_string();
    assert!(message.contains("the same file, listed twice"), "{message}");
    // Distinct names load.
    assert!(
        load_manifest(manifest(dir.path(), "ok.toml", &[path(&mustard), path(&bleach)])).is_ok()
    );
}

/// A part-label sidecar that names a part its category lacks (or is no sidecar) is refused at
/// load, naming the entry and the file; one that fits is accepted.
#[test]
fn part_labels_naming_an_unknown_part_are_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let target = repo_str("datasets/default/bottle_01.ply");
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let good = write("good.json", r#"{"parts": ["body", "cap"], "vertex_parts": [0, 1]}"#);
    let lid = write("lid.json", r#"{"parts": ["body", "lid"], "vertex_parts": [0, 1]}"#);
    let broken = write("broken.json", r#"{"parts": ["body"]}"#);
    let entry = |parts: &Path| format!("{{ mesh = {target:?}, parts = {:?} }}", parts);
    let accepted = manifest(dir.path(), "good.toml", &[entry(&good)]);
    let loaded = load_manifest(&accepted).unwrap();
    assert_eq!(loaded.targets[0].parts.as_deref(), Some(good.canonicalize().unwrap().as_path()));
    for (file, parts, says) in [
        ("lid.toml", &lid, "[\"lid\"], not parts of bottle"),
        ("broken.toml", &broken, "vertex_parts"),
    ] {
        let refused = manifest(dir.path(), file, &[entry(parts)]);
        let message = load_manifest(&refused).unwrap_err().to_string();
        assert!(message.contains("target[0].meshes[0].parts"), "{message}");
        let name = parts.file_name().unwrap().to_str().unwrap();
        assert!(message.contains(name) && message.contains(says), "{message}");
    }
}
