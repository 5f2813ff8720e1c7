//! `generate --profile`: the counts it reports agree with the database it wrote.

use std::process::Command;

use warpgrasp::output::read_rows;
use warpgrasp::replan::Status;

use crate::common::{TestManifest, repo_str};

#[test]
fn the_profile_counts_what_the_database_holds() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = TestManifest {
        seed: Some(3),
        parameters: "variants = 1\npose_samples = 4\nrealignments = 1\nvalidate = \"fc\"",
        category: "bottle",
        source: ("bottle_00", repo_str("datasets/default/bottle_00.ply")),
        grasps: vec![("body", repo_str("datasets/grasps/bottle_00_body.toml"))],
        targets: vec![repo_str("datasets/default/bottle_01.ply")],
    }
    .write(dir.path());
    let out = dir.path().join("db");
    let output = Command::new(env!("CARGO_BIN_EXE_warpgrasp"))
        .args(["generate", manifest.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(["--json", "-q", "--profile", "--threads", "2"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let calls = |name: &str| {
        summary["profile"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["operation"] == name)
            .map_or(0, |m| m["calls"].as_u64().unwrap())
    };
    let rows = read_rows(&out).unwrap();
    let tried = rows.iter().filter(|r| !matches!(r.status, Status::Failed | Status::Skipped));
    let removed = tried.clone().count() as u64;
    let closed = tried.filter(|r| r.status != Status::CollisionUnresolved).count() as u64;
    let simulated = rows.iter().filter(|r| r.sim_pass.is_some()).count() as u64;
    assert!(removed > 0 && simulated > 0, "{summary}");
    assert_eq!(calls("candidate"), removed, "{summary}");
    assert_eq!(calls("removal"), removed, "{summary}");
    assert_eq!(calls("closing"), closed, "{summary}");
    assert_eq!(calls("validation"), simulated, "{summary}");
    // The selected grasp once more, under the fixed load.
    let fixed = rows.iter().filter(|r| r.sim_pass_fixed.is_some()).count() as u64;
    assert_eq!((calls("fixed_load_validation"), fixed), (1, 1), "{summary}");
    // One alignment for the one source-target pair, one warp for the warped unit.
    assert_eq!((calls("alignment"), calls("warp")), (1, 1), "{summary}");
    assert!(calls("point_projection") > removed, "{summary}");
}
