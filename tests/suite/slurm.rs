//! A real single-node Slurm on localhost runs a 4-task array job over a small manifest; the union
//! of its parts must equal a single-process run, and so must the database of the nightly recipe
//! run as an array (`scripts/slurm/test-single-node.sh`, which
//! installs Slurm and munge where missing and stops every daemon it started). Needs a Python with
//! pandas (`WARPGRASP_PYTHON`, set by scripts/setup.sh) and root: the script installs Slurm and
//! munge with apt-get where they are missing, and slurmd must run as root to start each job step
//! as the user who submitted it (the Slurm it configures runs its daemons as `SlurmUser=root`).
//! Without root the test fails, saying so, unless `WARPGRASP_NO_SLURM` is set (CI runs as root);
//! without the Python it fails.

use std::path::Path;
use std::process::Command;

#[test]
fn a_four_task_slurm_array_gives_the_rows_of_one_process() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let is_root =
        Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.trim_ascii() == b"0");
    if !is_root {
        crate::common::unavailable(
            "WARPGRASP_NO_SLURM",
            "the single-node Slurm needs root (apt-get, and slurmd starting job steps)",
        );
        return;
    }
    let python = crate::common::python()
        .expect("needs WARPGRASP_PYTHON, a Python with pandas (run through scripts/test.sh)");
    let dir = tempfile::tempdir().unwrap();
    let repo = |p: &str| root.join(p).display().to_string();
    let manifest = dir.path().join("manifest.toml");
    std::fs::write(
        &manifest,
        format!(
            "hand = {:?}\nseed = 5\n[parameters]\nvariants = 2\npose_samples = 6\nrealignments = 3\n\
             [[source]]\nname = \"demo_bottle\"\ncategory = \"bottle\"\nmesh = {:?}\n\
             grasps = [{{ name = \"wrap\", file = {:?} }}]\n[[target]]\ncategory = \"bottle\"\nglob = {:?}\n",
            repo("datasets/hands/dlr_hit2/dlr_hit2.toml"),
            repo("datasets/demo/bottle.obj"),
            repo("datasets/demo/bottle_grasp.toml"),
            repo("datasets/default/bottle_*.ply"),
        ),
    )
    .unwrap();
    let output = Command::new("bash")
        .arg(root.join("scripts/slurm/test-single-node.sh"))
        .arg(&manifest)
        .arg(&python)
        .env("WARPGRASP", env!("CARGO_BIN_EXE_warpgrasp"))
        .current_dir(root)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{text}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(text.contains("4 array tasks gave the same"), "{text}");
    assert!(text.contains("the nightly recipe's 4-task array gave the same"), "{text}");
}
