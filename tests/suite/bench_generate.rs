//! `scripts/bench-generate.sh` on a reduced manifest: one machine-readable line per run whose
//! figures follow from generate's own counts (computed = rows - skipped, per core = computed
//! over wall time and threads), a history that grows by those lines, the ratio against the
//! previous line of the same run, and the exit status 6 when a run is slower than
//! `BENCH_MAX_SLOWDOWN` allows (a history of impossibly fast runs), 0 when it is not.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

use crate::common::{TestManifest, repo, repo_str};

fn bench(manifest: &Path, history: &Path, slowdown: Option<&str>) -> Output {
    let mut command = Command::new("bash");
    command
        .arg(repo("scripts/bench-generate.sh"))
        .arg(manifest)
        .env("WARPGRASP", env!("CARGO_BIN_EXE_warpgrasp"))
        .env("BENCH_HISTORY", history);
    if let Some(limit) = slowdown {
        command.env("BENCH_MAX_SLOWDOWN", limit);
    }
    command.output().unwrap()
}

/// The `bench-generate {JSON}` lines of a run.
fn lines(output: &Output) -> Vec<Value> {
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|l| l.strip_prefix("bench-generate "))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn the_throughput_lines_keep_a_history_and_flag_a_slowdown() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = TestManifest {
        seed: None,
        parameters: "variants = 2\npose_samples = 4\nrealignments = 2",
        category: "bottle",
        source: ("bottle_00", repo_str("datasets/default/bottle_00.ply")),
        grasps: vec![("body", repo_str("datasets/grasps/bottle_00_body.toml"))],
        targets: vec![repo_str("datasets/default/bottle_01.ply")],
    }
    .write(dir.path());
    let history = dir.path().join("history.jsonl");
    let said = |o: &Output| {
        format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
    };

    let first = bench(&manifest, &history, Some("1000"));
    assert!(first.status.success(), "{}", said(&first));
    let runs = lines(&first);
    let shape: Vec<(String, u64)> = runs
        .iter()
        .map(|r| (r["validation"].as_str().unwrap().to_string(), r["threads"].as_u64().unwrap()))
        .collect();
    let expected = [("none", 1), ("none", 2), ("manifest", 1), ("manifest", 2)];
    assert_eq!(shape, expected.map(|(v, t)| (v.to_string(), t)));
    for run in &runs {
        // Both methods of one (grasp, target): two units, every row computed (no early stop).
        assert_eq!(run["units"], 2, "{run}");
        assert_eq!(run["computed"], run["candidates"], "{run}");
        let (computed, wall) = (run["computed"].as_f64().unwrap(), run["wall_s"].as_f64().unwrap());
        let threads = run["threads"].as_f64().unwrap();
        let per_core = run["computed_per_core_s"].as_f64().unwrap();
        assert!((per_core - computed / wall / threads).abs() <= 0.05 + 1e-3 * per_core, "{run}");
        let per_transfer = run["core_s_per_transfer"].as_f64().unwrap();
        assert!((per_transfer - wall * threads / 2.0).abs() <= 2e-3 + 1e-3 * wall, "{run}");
        assert!(run["peak_rss_mib"].as_f64().unwrap() > 1.0, "{run}");
    }
    let kept = std::fs::read_to_string(&history).unwrap();
    assert_eq!(kept.lines().count(), 4, "{kept}");
    // No earlier line for any run: no ratio yet.
    assert!(!said(&first).contains("times its computed"), "{}", said(&first));

    // A history of runs a million times faster than any real one: every run is too slow.
    let fast: String = runs
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r["commit"] = "fast".into();
            r["computed_per_core_s"] = (r["computed_per_core_s"].as_f64().unwrap() * 1e6).into();
            format!("{r}\n")
        })
        .collect();
    std::fs::write(&history, &fast).unwrap();
    let slow = bench(&manifest, &history, Some("1.5"));
    assert_eq!(slow.status.code(), Some(6), "{}", said(&slow));
    let text = said(&slow);
    assert!(text.contains("vs fast: 0.00 times"), "{text}");
    assert_eq!(text.matches("times slower").count(), 4, "{text}");
    assert_eq!(std::fs::read_to_string(&history).unwrap().lines().count(), 8);
}
