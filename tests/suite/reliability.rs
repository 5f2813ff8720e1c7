//! Reliability of `warpgrasp generate`: a run killed (SIGKILL) at several moments and resumed
//! gives the uninterrupted run's rows, and no file under a final `.parquet` name is ever partial;
//! no float in the database is NaN or infinite; an output path that cannot be a folder is a
//! clear error; a full disk stops the run with exit status 4, keeps finished units and resumes;
//! a mesh that vanishes mid-run fails its units only (exit status 3).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use warpgrasp::output::{StoredRow, read_rows};
use warpgrasp::replan::Status;

use crate::common::{TestManifest, assert_same_rows, file_floats, repo_str};

fn manifest(dir: &Path) -> PathBuf {
    manifest_onto(
        dir,
        &repo_str("datasets/default/bottle_01.ply"),
        &repo_str("datasets/default/bottle_02.ply"),
    )
}

/// The test manifest with the two given target meshes.
fn manifest_onto(dir: &Path, a: &str, b: &str) -> PathBuf {
    TestManifest {
        seed: Some(5),
        parameters: "variants = 2\npose_samples = 6\nrealignments = 2",
        category: "bottle",
        source: ("bottle_00", repo_str("datasets/default/bottle_00.ply")),
        grasps: vec![
            ("body", repo_str("datasets/grasps/bottle_00_body.toml")),
            ("neck", repo_str("datasets/grasps/bottle_00_neck.toml")),
        ],
        targets: vec![a.to_string(), b.to_string()],
    }
    .write(dir)
}

fn generate(manifest: &Path, out: &Path, resume: bool) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_warpgrasp"));
    command.args(["generate", manifest.to_str().unwrap(), "--out", out.to_str().unwrap(), "-q"]);
    command.args(["--threads", "2"]);
    if resume {
        command.arg("--resume");
    }
    command
}

/// Every `.parquet` file under `dir` (recursively), which must all be complete.
fn parquet_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else { return out };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            out.extend(parquet_files(&path));
        } else if path.extension().is_some_and(|e| e == "parquet") {
            out.push(path);
        }
    }
    out
}

#[test]
fn a_killed_run_resumes_to_the_uninterrupted_rows_and_never_shows_a_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = manifest(dir.path());
    let (full, killed) = (dir.path().join("full"), dir.path().join("killed"));
    assert!(generate(&manifest, &full, false).status().unwrap().success());

    let mut kills = 0;
    for delay_ms in [400, 900, 1400, 2200] {
        let mut child = generate(&manifest, &killed, true).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap(); // SIGKILL
            kills += 1;
        }
        child.wait().unwrap();
        for file in parquet_files(&killed) {
            let opened = ParquetRecordBatchReaderBuilder::try_new(File::open(&file).unwrap());
            assert!(
                opened.is_ok(),
                "{} is visible but not a complete Parquet file",
                file.display()
            );
        }
    }
    assert!(kills >= 2, "the run finished before it could be killed; make it longer");
    assert!(generate(&manifest, &killed, true).status().unwrap().success());
    assert!(assert_same_rows(&killed, &full) > 0);
}

#[test]
fn no_float_in_a_database_is_nan_or_infinite_and_a_bad_output_path_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = manifest(dir.path());
    let out = dir.path().join("db");
    assert!(generate(&manifest, &out, false).status().unwrap().success());
    let mut checked = 0;
    for file in parquet_files(&out).into_iter().filter(|f| !f.to_string_lossy().contains(".units"))
    {
        for (column, v) in file_floats(&file) {
            assert!(v.is_finite(), "{}: {v} in column {column}", file.display());
            checked += 1;
        }
    }
    assert!(checked > 10_000, "only {checked} floats checked");

    // The output "folder" is a file: refused with its path, nothing else touched.
    let blocker = dir.path().join("not-a-folder");
    std::fs::write(&blocker, "x").unwrap();
    let run = generate(&manifest, &blocker, false).output().unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("not-a-folder"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&blocker).unwrap(), "x");
}

/// The exit status of a finished command.
fn code(output: &std::process::Output) -> i32 {
    output.status.code().expect("exited, not killed")
}

#[test]
fn a_full_disk_stops_the_run_with_status_4_keeps_finished_units_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = manifest(dir.path());
    let (full, faulty) = (dir.path().join("full"), dir.path().join("faulty"));
    assert!(generate(&manifest, &full, false).status().unwrap().success());
    let checkpoints: Vec<PathBuf> = parquet_files(&full.join(".units"));
    assert!(checkpoints.len() >= 4, "{checkpoints:?}");

    // One unit's checkpoint goes to /dev/full: its writes fail with ENOSPC, as on a full disk.
    let folder = faulty.join(".units/0-of-1");
    std::fs::create_dir_all(&folder).unwrap();
    let name = checkpoints[1].file_name().unwrap().to_string_lossy().into_owned();
    let trap = warpgrasp::io::partial_path(&folder.join(&name));
    std::os::unix::fs::symlink("/dev/full", &trap).unwrap();
    let run = generate(&manifest, &faulty, true).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(code(&run), 4, "{stderr}");
    assert!(stderr.contains("No space left on device"), "{stderr}");
    assert!(stderr.contains(&name) && stderr.contains("--resume"), "{stderr}");
    // Nothing under the failed unit's name, no part file, and what is there is complete.
    assert!(!folder.join(&name).exists() && !trap.exists());
    assert!(!faulty.join("part-0-of-1.parquet").exists());
    for file in parquet_files(&faulty) {
        assert!(ParquetRecordBatchReaderBuilder::try_new(File::open(&file).unwrap()).is_ok());
    }

    // Space again: the rerun completes to the uninterrupted rows.
    let rerun = generate(&manifest, &faulty, true).output().unwrap();
    assert_eq!(code(&rerun), 0, "{}", String::from_utf8_lossy(&rerun.stderr));
    assert!(assert_same_rows(&faulty, &full) > 0);
}

#[test]
fn a_mesh_that_vanishes_mid_run_fails_only_its_units() {
    let dir = tempfile::tempdir().unwrap();
    let copy = |name: &str| {
        let path = dir.path().join(name);
        std::fs::copy(repo_str(&format!("datasets/default/{name}")), &path).unwrap();
        path.display().to_string()
    };
    let (a, b) = (copy("bottle_01.ply"), copy("bottle_02.ply"));
    let path = manifest_onto(dir.path(), &a, &b);
    // Checked when the manifest loads; gone by the time its units need it.
    let manifest = warpgrasp::pipeline::load_manifest(&path).unwrap();
    std::fs::remove_file(&b).unwrap();
    let options = warpgrasp::pipeline::GenerateOptions {
        out: dir.path().join("db"),
        shard: warpgrasp::pipeline::Shard::ALL,
        resume: false,
        threads: Some(2),
    };
    let summary = warpgrasp::pipeline::generate(&manifest, &options, &|_| {}).unwrap();
    let rows = read_rows(&summary.part).unwrap();
    let (gone, kept): (Vec<_>, Vec<_>) =
        rows.iter().partition(|r| b.contains(&r.key.pair.target_object));
    assert!(!gone.is_empty() && gone.iter().all(|r| r.status == Status::Failed), "{gone:?}");
    let named = |r: &&StoredRow| r.message.as_ref().is_some_and(|m| m.contains("bottle_02.ply"));
    assert!(gone.iter().all(named), "{:?}", gone[0].message);
    assert!(kept.iter().any(|r| r.status == Status::Ok));
    assert!(kept.iter().all(|r| r.status != Status::Failed));
    assert_eq!(summary.failed, summary.units / 2);
    // A resumed run reuses every checkpoint and reports the same counts, failures included
    // (so its exit status is the same too).
    let first = dir.path().join("first.parquet");
    std::fs::copy(&summary.part, &first).unwrap();
    let resumed_options = warpgrasp::pipeline::GenerateOptions { resume: true, ..options };
    let again = warpgrasp::pipeline::generate(&manifest, &resumed_options, &|_| {}).unwrap();
    assert_eq!(assert_same_rows(&again.part, &first), rows.len());
    assert_eq!(again.resumed, again.units);
    assert_eq!(
        (again.failed, again.valid, again.selected, again.functional),
        (summary.failed, summary.valid, summary.selected, summary.functional)
    );
    assert!(summary.selected.warped > 0);

    // On the command line a run with failed units (here the mesh is back, but garbage)
    // finishes with status 3.
    std::fs::write(&b, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n").unwrap();
    let run = generate(&path, &dir.path().join("cli"), false).output().unwrap();
    assert_eq!(code(&run), 3, "{}", String::from_utf8_lossy(&run.stderr));
    assert!(read_rows(dir.path().join("cli")).unwrap().iter().any(|r| r.status == Status::Failed));
}
