//! `scripts/analyze.py` on a small generated database, with pandas and pyarrow reading the
//! Parquet folder as a user would. The interpreter comes from `WARPGRASP_PYTHON` (set by
//! `scripts/setup.sh`, which installs pandas, pyarrow and matplotlib into target/pyenv).

use std::path::{Path, PathBuf};
use std::process::Command;

use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};

fn python() -> PathBuf {
    crate::common::python().expect(
        "no Python with pandas: run the tests through scripts/test.sh, which installs it into \
         target/pyenv, or set WARPGRASP_PYTHON",
    )
}

#[test]
fn analyze_reads_the_database_folder_and_writes_its_table_and_plots() {
    let python = python();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let repo = |p: &str| root.join(p).display().to_string();
    let manifest = dir.path().join("manifest.toml");
    std::fs::write(
        &manifest,
        format!(
            "hand = {:?}\n[parameters]\nvariants = 1\npose_samples = 3\nrealignments = 2\n\
             [[source]]\nname = \"demo_bottle\"\ncategory = \"bottle\"\nmesh = {:?}\n\
             grasps = [{{ name = \"wrap\", file = {:?} }}]\n[[target]]\ncategory = \"bottle\"\nmeshes = [{:?}]\n",
            repo("datasets/hands/dlr_hit2/dlr_hit2.toml"),
            repo("datasets/demo/bottle.obj"),
            repo("datasets/demo/bottle_grasp.toml"),
            repo("datasets/default/bottle_00.ply"),
        ),
    )
    .unwrap();
    let manifest = load_manifest(&manifest).unwrap();
    let db = dir.path().join("db");
    let options =
        GenerateOptions { out: db.clone(), shard: Shard::ALL, resume: false, threads: Some(2) };
    let summary = generate(&manifest, &options, &|_| {}).unwrap();
    let plots = dir.path().join("plots");
    let output = Command::new(python)
        .arg(root.join("scripts/analyze.py"))
        .arg(&db)
        .arg("--plots")
        .arg(&plots)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{text}\n{}", String::from_utf8_lossy(&output.stderr));
    // pandas read every row of the part file (and none of the checkpoints).
    assert!(text.contains(&format!("{} candidates in", summary.candidates)), "{text}");
    assert!(text.contains("warped") && text.contains("naive") && text.contains("bottle"), "{text}");
    for plot in ["success_by_stage.png", "epsilon.png"] {
        let bytes = std::fs::read(plots.join(plot)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{plot} is a PNG");
    }
}
