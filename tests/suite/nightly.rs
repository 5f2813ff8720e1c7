//! `scripts/nightly.sh` end to end on a reduced manifest, twice (one bottle grasp onto one
//! bottle, both methods; the second night with another seed and two shards): each night's
//! database, evaluation, diff and summary, the second summary naming the first as the previous
//! night, the throughput history and the rates plot over both; and a night that an edit of the
//! running script does not disturb, and one whose previous night does not exist, refused first.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

use crate::common::{TestManifest, repo, repo_str};

fn night(manifest: &Path, out: &Path, name: &str, extra: &[(&str, &str)]) -> std::process::Output {
    let python = crate::common::python().expect(
        "no Python with pandas and matplotlib: run the tests through scripts/test.sh, which \
         installs it into target/pyenv, or set WARPGRASP_PYTHON",
    );
    let mut command = Command::new("bash");
    command
        .arg(repo("scripts/nightly.sh"))
        .arg(manifest)
        .arg(out)
        .env("WARPGRASP", env!("CARGO_BIN_EXE_warpgrasp"))
        .env("WARPGRASP_PYTHON", python)
        .env("NIGHTLY_NAME", name)
        .env("NIGHTLY_THREADS", "2");
    for (key, value) in extra {
        command.env(key, value);
    }
    command.output().unwrap()
}

#[test]
fn two_nights_each_summarised_the_second_against_the_first() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = |seed: u64, folder: &str| {
        let folder = dir.path().join(folder);
        std::fs::create_dir_all(&folder).unwrap();
        TestManifest {
            seed: Some(seed),
            parameters: "variants = 2\npose_samples = 4\nrealignments = 2",
            category: "bottle",
            source: ("bottle_00", repo_str("datasets/default/bottle_00.ply")),
            grasps: vec![("body", repo_str("datasets/grasps/bottle_00_body.toml"))],
            targets: vec![repo_str("datasets/default/bottle_01.ply")],
        }
        .write(&folder)
    };
    let out = dir.path().join("nights");
    let first = night(&manifest(0, "m0"), &out, "night1", &[]);
    let said = |o: &std::process::Output| {
        format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
    };
    assert!(first.status.success(), "{}", said(&first));
    let summary = std::fs::read_to_string(out.join("night1/summary.md")).unwrap();
    assert!(summary.contains("Previous night: none"), "{summary}");
    let diff: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("night1/diff.json")).unwrap())
            .unwrap();
    assert_eq!(diff["groups"].as_array().unwrap().last().unwrap()["changed"], 0);
    assert!(out.join("night1/eval/report.md").is_file());

    let second = night(
        &manifest(1, "m1"),
        &out,
        "night2",
        &[("NIGHTLY_SHARDS", "2"), ("NIGHTLY_FAIL_ON", "missing=0 slowdown=1000")],
    );
    assert!(second.status.success(), "{}", said(&second));
    let summary = std::fs::read_to_string(out.join("night2/summary.md")).unwrap();
    assert!(summary.contains("Previous night: night1"), "{summary}");
    assert!(summary.contains("`missing=0`: 0.0, ok"), "{summary}");
    assert!(summary.contains("| bottle | warped |"), "{summary}");
    let diff: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("night2/diff.json")).unwrap())
            .unwrap();
    assert!(diff["old"].as_str().unwrap().ends_with("night1/db"), "{}", diff["old"]);
    // Two shards, one part file each, and the history of both nights.
    for part in ["part-0-of-2.parquet", "part-1-of-2.parquet"] {
        assert!(out.join("night2/db").join(part).is_file(), "{part}");
    }
    let history = std::fs::read_to_string(out.join("throughput.jsonl")).unwrap();
    let nights: Vec<Value> = history.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(nights.len(), 2, "{history}");
    assert_eq!(
        (nights[0]["night"].as_str(), nights[1]["night"].as_str()),
        (Some("night1"), Some("night2"))
    );
    assert_eq!(nights[0]["candidates"], nights[1]["candidates"], "the same design, another seed");
    // Per core: the night's computed candidates over its thread-seconds (two shards, each on
    // NIGHTLY_THREADS = 2 threads, one after the other).
    for night in &nights {
        let (computed, wall) =
            (night["computed"].as_f64().unwrap(), night["wall_s"].as_f64().unwrap());
        let per_core = night["computed_per_core_s"].as_f64().unwrap();
        assert!((per_core - computed / (2.0 * wall)).abs() < 1e-6 * per_core, "{night}");
        assert!(night["peak_rss_mib"].as_f64().unwrap() > 1.0, "{night}");
    }
    // The longest shard: what a job array with one node per shard waits for.
    for (night, shards) in nights.iter().zip([1, 2]) {
        let runs = std::fs::read_to_string(
            out.join(night["night"].as_str().unwrap()).join("generate.json"),
        )
        .unwrap();
        let walls: Vec<f64> = runs
            .lines()
            .map(|l| serde_json::from_str::<Value>(l).unwrap()["wall_s"].as_f64().unwrap())
            .collect();
        assert_eq!(walls.len(), shards);
        assert_eq!(night["shards"], shards, "{night}");
        let longest = walls.iter().copied().fold(0.0, f64::max);
        assert_eq!(night["longest_shard_s"].as_f64(), Some(longest), "{night}");
    }
    assert!(
        summary.contains("2 shards, ") && summary.contains(" in all, the longest "),
        "{summary}"
    );
    let plot = std::fs::read(out.join("rates.png")).unwrap();
    assert_eq!(&plot[..8], b"\x89PNG\r\n\x1a\n");
}

/// A night runs the script as it was when it began: a stand-in for `warpgrasp` rewrites the
/// running copy of `nightly.sh` in place (as an editor saving it does) and fails; the script
/// must still stop with its own message for a failed generation, not run the edited text.
#[test]
fn a_night_is_not_disturbed_by_an_edit_of_the_running_script() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("scripts/nightly.sh");
    std::fs::create_dir_all(script.parent().unwrap()).unwrap();
    std::fs::copy(repo("scripts/nightly.sh"), &script).unwrap();
    let fake = dir.path().join("warpgrasp");
    let edit = format!(
        "#!/usr/bin/env bash\ntext=\"$(sed 's/^fi$/fi fi else/' {0:?})\"\n\
         printf '%s\\n' \"$text\" > {0:?}\nexit 1\n",
        script
    );
    std::fs::write(&fake, edit).unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let output = Command::new("bash")
        .arg(&script)
        .arg("manifest.toml")
        .arg(dir.path().join("out"))
        .env("WARPGRASP", &fake)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(std::fs::read_to_string(&script).unwrap().contains("fi fi else"), "not edited");
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("nightly: generate failed with status 1"), "{stderr}");
}

/// A PREVIOUS that names no night is refused before the night's work, naming it, while a night's
/// bare name in OUT is accepted: a stand-in for `warpgrasp` that records its calls shows that the
/// refused run called nothing and the other went on to the generation.
#[test]
fn a_previous_night_that_does_not_exist_is_refused_before_the_work_and_a_bare_name_is_found() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("night1/db")).unwrap();
    let calls = dir.path().join("calls");
    let fake = dir.path().join("warpgrasp");
    std::fs::write(&fake, format!("#!/usr/bin/env bash\necho \"$*\" >> {calls:?}\nexit 1\n"))
        .unwrap();
    std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
    let run = |previous: &str| {
        Command::new("bash")
            .arg(repo("scripts/nightly.sh"))
            .arg("manifest.toml")
            .arg(&out)
            .arg(previous)
            .env("WARPGRASP", &fake)
            .env("NIGHTLY_NAME", "night2")
            .output()
            .unwrap()
    };
    let refused = run("night0");
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("PREVIOUS night0 is not a night folder"), "{stderr}");
    assert!(!calls.exists(), "warpgrasp was called: {:?}", std::fs::read_to_string(&calls));
    assert!(!out.join("night2").exists(), "the refused night left a folder");

    let found = run("night1");
    let stderr = String::from_utf8_lossy(&found.stderr);
    assert!(stderr.contains("nightly: generate failed with status 1"), "{stderr}");
    assert!(std::fs::read_to_string(&calls).unwrap().contains("generate"));
}
