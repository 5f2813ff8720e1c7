//! The generator: determinism across thread and shard counts, resumption, failures as rows,
//! manifest validation.

use std::path::{Path, PathBuf};

use warpgrasp::pipeline::{GenerateOptions, Shard, generate, load_manifest};

use crate::common::{TestManifest, assert_same_rows, repo_str, table};

/// A small manifest: the demo bottle's grasp onto two default bottles and one broken mesh.
fn manifest(dir: &Path, broken_target: bool) -> PathBuf {
    let broken = dir.join("broken.ply");
    std::fs::write(&broken, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n0 0\n").unwrap();
    let mut targets = vec![
        repo_str("datasets/default/bottle_00.ply"),
        repo_str("datasets/default/bottle_01.ply"),
    ];
    if broken_target {
        targets.push(broken.display().to_string());
    }
    TestManifest {
        seed: Some(3),
        parameters: "variants = 2\npose_samples = 4\nrealignments = 2",
        category: "bottle",
        source: ("demo_bottle", repo_str("datasets/demo/bottle.obj")),
        grasps: vec![("wrap", repo_str("datasets/demo/bottle_grasp.toml"))],
        targets,
    }
    .write(dir)
}

fn options(out: &Path, threads: usize, shard: Shard) -> GenerateOptions {
    GenerateOptions { out: out.into(), shard, resume: false, threads: Some(threads) }
}

#[test]
fn the_same_rows_come_out_whatever_the_thread_and_shard_counts() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = load_manifest(manifest(dir.path(), false)).unwrap();
    let (one, two, sharded) =
        (dir.path().join("one"), dir.path().join("two"), dir.path().join("sharded"));
    let summary = generate(&manifest, &options(&one, 1, Shard::ALL), &|_| {}).unwrap();
    assert_eq!(summary.units, 4, "2 targets x (warped, naive)");
    assert_eq!(summary.failed, 0);
    generate(&manifest, &options(&two, 2, Shard::ALL), &|_| {}).unwrap();
    let mut units = 0;
    for index in 0..4 {
        units += generate(&manifest, &options(&sharded, 2, Shard { index, count: 4 }), &|_| {})
            .unwrap()
            .units;
    }
    assert_eq!(units, 4, "the shards split the units without overlap");
    // Every column but the run times: poses, contacts, epsilon, the selection, the judge's and
    // the simulation's columns too (the selection and the best-first validation run on the
    // pool).
    assert_eq!(assert_same_rows(&two, &one), summary.candidates);
    assert_eq!(assert_same_rows(&sharded, &one), summary.candidates);
    let reference = table(&one);
    // Each variant of each warped unit holds 1 + h_p + h_r candidates; naive units one set.
    let method = reference.column("method");
    let warped = method.iter().filter(|m| **m == "\"warped\"").count();
    assert_eq!(warped % 7, 0);
    assert_eq!(method.iter().filter(|m| **m == "\"naive\"").count(), 2 * 7);
    // Something to compare: simulated and selected rows among them.
    assert!(reference.column("sim_pass").iter().any(|p| *p != "null"), "nothing simulated");
    assert!(reference.column("selected").contains(&"true"), "nothing selected");
}

#[test]
fn a_killed_run_resumes_from_its_finished_units() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = load_manifest(manifest(dir.path(), false)).unwrap();
    let out = dir.path().join("db");
    let first = generate(&manifest, &options(&out, 2, Shard::ALL), &|_| {}).unwrap();
    assert_eq!((first.resumed, first.computed), (0, first.candidates - first.skipped));
    let complete = dir.path().join("complete.parquet");
    std::fs::copy(out.join("part-0-of-1.parquet"), &complete).unwrap();
    // A kill before the end: no part file, and only some units checkpointed.
    std::fs::remove_file(out.join("part-0-of-1.parquet")).unwrap();
    let checkpoints = out.join(".units/0-of-1");
    let mut files: Vec<_> =
        std::fs::read_dir(&checkpoints).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    // The unit run again: its rows are what the resumed run computes (none skipped here).
    let rerun = table(&files[0]);
    assert!(!rerun.column("status").contains(&"\"skipped\""));
    std::fs::remove_file(&files[0]).unwrap();
    let resumed = GenerateOptions { resume: true, ..options(&out, 2, Shard::ALL) };
    let summary = generate(&manifest, &resumed, &|_| {}).unwrap();
    assert_eq!(summary.resumed, 3);
    assert!(assert_same_rows(&out, &complete) > 0);
    // Its throughput counts the unit it ran, not the three it took from checkpoints.
    assert_eq!(summary.candidates, first.candidates);
    assert_eq!(summary.computed, rerun.rows.len());
    let core_s = summary.wall_s * summary.threads as f64;
    assert!((summary.core_s_per_transfer - core_s).abs() < 1e-9 * core_s);
    assert!((summary.computed_per_core_s - rerun.rows.len() as f64 / core_s).abs() < 1e-9);
}

#[test]
fn a_target_that_does_not_load_is_a_failed_row_and_the_run_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = load_manifest(manifest(dir.path(), true)).unwrap();
    let out = dir.path().join("db");
    let summary = generate(&manifest, &options(&out, 2, Shard::ALL), &|_| {}).unwrap();
    assert_eq!(summary.units, 6);
    assert_eq!(summary.failed, 2, "warped and naive onto the broken mesh");
    let all = table(&out);
    let failed = all.rows_where("status", "failed");
    assert_eq!(failed.len(), 2);
    assert!(failed.column("target_object").iter().all(|t| *t == "\"broken\""));
    assert!(!all.rows_where("status", "ok").is_empty());
}

#[test]
fn a_bad_manifest_reports_every_problem_with_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        r#"hand = "nohand.toml"
[parameters]
friction = -1.0
cone_edges = 2
sample_share = 1.5
[parameters.physics]
density = nan
squeeze = -0.5
compliance = 0.0
load_factor = -1.0
load_mass = 0.0
[parameters.early_stop]
patience = 0
[[source]]
name = "a"
category = "mug"
mesh = "missing.obj"
grasps = [{ name = "g", file = "missing_grasp.toml" }]
[[target]]
category = "bottle"
glob = "nothing_*.ply"
"#,
    )
    .unwrap();
    let message = load_manifest(&path).unwrap_err().to_string();
    for expected in [
        "bad.toml",
        "hand:",
        "source[0] (a).mesh",
        "grasps[0] (g)",
        "glob",
        "no target of category \"mug\"",
        "friction",
        "cone_edges",
        "parameters.sample_share = 1.5 must be in (0, 1]",
        "parameters.physics.density = NaN must be positive",
        "parameters.physics.squeeze = -0.5 must be positive",
        "parameters.physics.compliance = 0 must be positive",
        "parameters.physics.load_factor = -1 must be at least 0",
        "parameters.physics.load_mass = 0 must be positive",
        "parameters.early_stop.patience must be at least 1",
    ] {
        assert!(message.contains(expected), "{expected:?} missing from: {message}");
    }
}

/// Early termination, checked against the exhaustive run of the same manifest: variants are
/// taken best first; within a variant every candidate up to the first valid one within the f_g
/// bound is the exhaustive run's own, the rest are `skipped`; once a variant got one, each
/// later variant is one `skipped` row. The naive baseline is untouched.
#[test]
fn early_termination_stops_where_the_exhaustive_run_first_meets_the_bound() {
    use warpgrasp::output::read_rows;
    use warpgrasp::pipeline::EarlyStop;
    use warpgrasp::replan::{Method, Status};
    let dir = tempfile::tempdir().unwrap();
    let mut manifest = load_manifest(manifest(dir.path(), false)).unwrap();
    manifest.parameters.variants = 3;
    let (full, fast) = (dir.path().join("full"), dir.path().join("fast"));
    generate(&manifest, &options(&full, 2, Shard::ALL), &|_| {}).unwrap();
    let bound = 0.5;
    manifest.parameters.early_stop =
        Some(EarlyStop { f_g: bound, f_c: None, after: 1, patience: None });
    generate(&manifest, &options(&fast, 2, Shard::ALL), &|_| {}).unwrap();
    let (full, fast) = (read_rows(&full).unwrap(), read_rows(&fast).unwrap());
    let of = |rows: &[warpgrasp::output::StoredRow], target: &str, method: Method, variant: u32| {
        rows.iter()
            .filter(|r| {
                r.key.pair.target_object == target && r.key.method == method && r.variant == variant
            })
            .map(|r| (r.stage, r.status, r.epsilon.map(f64::to_bits)))
            .collect::<Vec<_>>()
    };
    let mut stopped_somewhere = false;
    for target in ["bottle_00", "bottle_01"] {
        assert_eq!(of(&full, target, Method::Naive, 0), of(&fast, target, Method::Naive, 0));
        let mut reached = false;
        for variant in 0..3 {
            let (exhaustive, early) = (
                of(&full, target, Method::Warped, variant),
                of(&fast, target, Method::Warped, variant),
            );
            if exhaustive.is_empty() {
                continue;
            }
            if reached {
                assert_eq!(early.len(), 1, "{target} variant {variant}");
                assert_eq!(early[0].1, Status::Skipped);
                stopped_somewhere = true;
                continue;
            }
            let f_g: Vec<Option<f64>> = full
                .iter()
                .filter(|r| {
                    r.key.pair.target_object == target
                        && r.key.method == Method::Warped
                        && r.variant == variant
                })
                .map(|r| (r.status == Status::Ok).then_some(()).and(r.f_g))
                .collect();
            let first = f_g.iter().position(|f| f.is_some_and(|f| f <= bound));
            let kept = first.map_or(exhaustive.len(), |i| i + 1);
            assert_eq!(early.len(), exhaustive.len(), "{target} variant {variant}");
            assert_eq!(early[..kept], exhaustive[..kept], "{target} variant {variant}");
            assert!(
                early[kept..].iter().all(|r| r.1 == Status::Skipped),
                "{target} variant {variant}"
            );
            reached |= first.is_some();
        }
    }
    assert!(stopped_somewhere, "the bound stopped no unit early; raise it");
}

/// The sampling patience, checked against the exhaustive run of the same manifest: in each
/// warped variant the pose samples are the exhaustive run's own up to the first one that ends
/// `patience` closed samples in a row with no valid candidate scored below the variant's best
/// so far (feasibility included), the rest are `skipped`; feasibility, realignment and the
/// naive baseline are untouched.
#[test]
fn a_sampling_patience_stops_where_the_exhaustive_run_stopped_improving() {
    use warpgrasp::output::{StoredRow, read_rows};
    use warpgrasp::pipeline::EarlyStop;
    use warpgrasp::replan::{Method, Stage, Status};
    let dir = tempfile::tempdir().unwrap();
    let mut manifest = load_manifest(manifest(dir.path(), false)).unwrap();
    manifest.parameters.variants = 2;
    manifest.parameters.pose_samples = 30;
    let (full, early) = (dir.path().join("full"), dir.path().join("early"));
    generate(&manifest, &options(&full, 2, Shard::ALL), &|_| {}).unwrap();
    let patience = 4;
    // Only the patience: no score stops a variant, no variant stops the others.
    let only = EarlyStop { f_g: 0.0, f_c: None, after: 2, patience: Some(patience) };
    manifest.parameters.early_stop = Some(only);
    generate(&manifest, &options(&early, 2, Shard::ALL), &|_| {}).unwrap();
    let (full, early) = (read_rows(&full).unwrap(), read_rows(&early).unwrap());
    fn of<'a>(
        rows: &'a [StoredRow],
        target: &str,
        method: Method,
        variant: u32,
    ) -> Vec<&'a StoredRow> {
        let mut found: Vec<&StoredRow> = rows
            .iter()
            .filter(|r| {
                r.key.pair.target_object == target && r.key.method == method && r.variant == variant
            })
            .collect();
        found.sort_by_key(|r| (r.stage as u8, r.sample));
        found
    }
    let view = |r: &&StoredRow| (r.stage, r.sample, r.status, r.epsilon.map(f64::to_bits));
    let mut cut = 0;
    for target in ["bottle_00", "bottle_01"] {
        let naive = |rows| of(rows, target, Method::Naive, 0).iter().map(view).collect::<Vec<_>>();
        assert_eq!(naive(&full), naive(&early));
        for variant in 0..2 {
            let (exhaustive, stopped) = (
                of(&full, target, Method::Warped, variant),
                of(&early, target, Method::Warped, variant),
            );
            assert_eq!(exhaustive.len(), stopped.len(), "{target} variant {variant}");
            let valid = |r: &StoredRow| {
                if r.status == Status::Ok { r.f_g.unwrap_or(f64::INFINITY) } else { f64::INFINITY }
            };
            // Where the exhaustive run's scores stop falling for `patience` samples.
            let mut best = f64::INFINITY;
            let mut since = 0;
            let mut stop = None;
            for r in &exhaustive {
                match r.stage {
                    Stage::Feasibility => best = best.min(valid(r)),
                    Stage::Sampling if stop.is_none() => {
                        if since >= patience {
                            stop = Some(r.sample);
                            continue;
                        }
                        if valid(r) < best {
                            (best, since) = (valid(r), 0);
                        } else {
                            since += 1;
                        }
                    }
                    _ => {}
                }
            }
            for (a, b) in exhaustive.iter().zip(&stopped) {
                let skipped = a.stage == Stage::Sampling && stop.is_some_and(|s| a.sample >= s);
                if skipped {
                    assert_eq!((b.stage, b.sample, b.status), (a.stage, a.sample, Status::Skipped));
                    cut += 1;
                } else {
                    assert_eq!(view(a), view(b), "{target} variant {variant}");
                }
            }
        }
    }
    assert!(cut > 0, "the patience cut no sample; lower it");
}

/// Closing only the pose samples nearest the warped contacts (`sample_share`), checked against
/// the exhaustive run of the same manifest: in each warped variant exactly `ceil(share * h_p)`
/// samples are closed, each the exhaustive run's own candidate; the others are `skipped` rows
/// with the f_c the exhaustive run measured at the same sampled pose, none lower than a closed
/// one's. Feasibility, realignment and the naive baseline are untouched.
#[test]
fn a_sample_share_closes_the_samples_nearest_the_warped_contacts() {
    use std::collections::HashMap;
    let dir = tempfile::tempdir().unwrap();
    let mut manifest = load_manifest(manifest(dir.path(), false)).unwrap();
    manifest.parameters.pose_samples = 8;
    let (full, part) = (dir.path().join("full"), dir.path().join("part"));
    generate(&manifest, &options(&full, 2, Shard::ALL), &|_| {}).unwrap();
    manifest.parameters.sample_share = 0.3;
    generate(&manifest, &options(&part, 2, Shard::ALL), &|_| {}).unwrap();
    let (full, part) = (table(&full), table(&part));
    assert_eq!(full.len(), part.len(), "a skipped sample is still a row");
    let ids = ["target_object", "method", "variant", "stage", "sample", "approached"];
    // What replanning decided for a candidate (the selection and the simulation, which run
    // over the candidates a transfer holds, may differ).
    let outcome = ["status", "hand_pose", "joints", "f_c", "f_g", "epsilon", "contact_points"];
    let cells = |table: &crate::common::Table, row: &[String], names: &[&str]| -> Vec<String> {
        names.iter().map(|n| row[table.index(n)].clone()).collect()
    };
    let exhaustive: HashMap<Vec<String>, Vec<String>> =
        full.rows.iter().map(|r| (cells(&full, r, &ids), r.clone())).collect();
    // Per warped variant: the closed samples' f_c and the skipped ones'.
    let mut variants: HashMap<Vec<String>, (Vec<f64>, Vec<f64>)> = HashMap::new();
    for row in &part.rows {
        let id = cells(&part, row, &ids);
        let reference = &exhaustive[&id];
        let sampled = id[1] == "\"warped\"" && id[3] == "\"sampling\"";
        let skipped = row[part.index("status")] == "\"skipped\"";
        let f_c = |r: &[String]| r[part.index("f_c")].parse::<f64>().unwrap();
        if sampled && skipped {
            assert_eq!(row[part.index("f_c")], reference[full.index("f_c")], "{id:?}");
            variants.entry(id[..3].to_vec()).or_default().1.push(f_c(row));
        } else {
            assert!(!skipped, "{id:?} is skipped outside the warped sampling");
            assert_eq!(cells(&part, row, &outcome), cells(&full, reference, &outcome), "{id:?}");
            if sampled {
                variants.entry(id[..3].to_vec()).or_default().0.push(f_c(row));
            }
        }
    }
    assert!(!variants.is_empty());
    for (variant, (closed, skipped)) in &variants {
        assert_eq!((closed.len(), skipped.len()), (3, 5), "{variant:?}: ceil(0.3 * 8) closed");
        let highest = closed.iter().copied().fold(f64::MIN, f64::max);
        assert!(skipped.iter().all(|&f| f >= highest), "{variant:?}: {closed:?} {skipped:?}");
    }
}

/// Limits: a manifest over the candidate cap or with a mesh over the size cap is refused before
/// any work, with the numbers and the key to raise.
#[test]
fn limits_refuse_a_manifest_up_front_with_the_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let path = manifest(dir.path(), false);
    let text = std::fs::read_to_string(&path).unwrap();
    // 1 grasp x 2 targets x (2 variants + naive) x (1 + 4 + 2) = 42 candidates.
    let capped =
        text.replace("[parameters]", "[parameters]\nmax_candidates = 41\nmax_mesh_mb = 0.01");
    std::fs::write(&path, capped).unwrap();
    let error = load_manifest(&path).unwrap_err().to_string();
    assert!(error.contains("up to 42 candidates"), "{error}");
    assert!(error.contains("max_candidates = 41"), "{error}");
    assert!(error.contains("bottle_00.ply is") && error.contains("max_mesh_mb"), "{error}");
    let raised = text.replace("[parameters]", "[parameters]\nmax_candidates = 42");
    std::fs::write(&path, raised).unwrap();
    assert!(load_manifest(&path).is_ok());
}

/// Generates the demo bottle's wrap onto the default dataset's bottles named in `targets`, with
/// `parameters` (the `[parameters]` table's lines), seed 1, on two threads; returns the
/// temporary folder (the database lives as long as it) and the database in it.
fn bottle_database(parameters: &str, targets: &[&str]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let manifest = TestManifest {
        seed: Some(1),
        parameters,
        category: "bottle",
        source: ("demo_bottle", repo_str("datasets/demo/bottle.obj")),
        grasps: vec![("wrap", repo_str("datasets/demo/bottle_grasp.toml"))],
        targets: targets.iter().map(|t| repo_str(&format!("datasets/default/{t}.ply"))).collect(),
    }
    .write(dir.path());
    let out = dir.path().join("db");
    let options =
        GenerateOptions { out: out.clone(), shard: Shard::ALL, resume: false, threads: Some(2) };
    generate(&load_manifest(&manifest).unwrap(), &options, &|_| {}).unwrap();
    (dir, out)
}

/// Best-first validation, whatever runs on which worker: per unit, the simulated rows are the
/// valid candidates in the selection's order (lowest f_g first, ties to the earlier row) up to
/// and including the first that holds (at most `validate_limit`), and the selected row is that
/// one, else the best-scored; with `validate = "fc"` every valid row is simulated, with the
/// same verdicts, and the selected row is the first in that order that holds.
#[test]
fn validation_simulates_best_first_until_one_holds_and_selects_it() {
    use warpgrasp::output::read_rows;
    use warpgrasp::replan::Status;
    let run = |mode: &str| {
        let parameters = format!(
            "variants = 2\npose_samples = 12\nrealignments = 2\nnaive = false\n\
             validate = {mode:?}\nvalidate_limit = 6"
        );
        let (_dir, out) = bottle_database(&parameters, &["bottle_00", "bottle_01"]);
        read_rows(&out).unwrap()
    };
    let (selected_mode, fc_mode) = (run("selected"), run("fc"));
    let mut some_held = false;
    for target in ["bottle_00", "bottle_01"] {
        let unit = |rows: &[warpgrasp::output::StoredRow]| -> Vec<_> {
            rows.iter().filter(|r| r.key.pair.target_object == target).cloned().collect()
        };
        let (rows, all) = (unit(&selected_mode), unit(&fc_mode));
        let mut order: Vec<usize> =
            (0..rows.len()).filter(|&i| rows[i].status == Status::Ok).collect();
        order.sort_by(|&a, &b| {
            rows[a].f_g.unwrap().total_cmp(&rows[b].f_g.unwrap()).then(a.cmp(&b))
        });
        assert!(order.len() > 6, "{target}: {} valid rows, too few to test the limit", order.len());
        // Every valid row simulated in fc mode; the same rows otherwise.
        assert!(order.iter().all(|&i| all[i].sim_pass.is_some()), "{target}");
        let first_hold = order.iter().position(|&i| all[i].sim_pass == Some(true));
        let simulated = first_hold.map_or(6, |k| (k + 1).min(6));
        for (rank, &i) in order.iter().enumerate() {
            let expected = (rank < simulated).then(|| all[i].sim_pass.unwrap());
            assert_eq!(rows[i].sim_pass, expected, "{target}: rank {rank}");
        }
        let holding = first_hold.filter(|&k| k < 6).map(|k| order[k]);
        let selected: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].selected).collect();
        assert_eq!(selected, vec![holding.unwrap_or(order[0])], "{target}");
        let fc_selected: Vec<usize> = (0..all.len()).filter(|&i| all[i].selected).collect();
        assert_eq!(fc_selected, vec![first_hold.map_or(order[0], |k| order[k])], "{target}");
        some_held |= first_hold.is_some();
    }
    assert!(some_held, "no candidate held: the test would not see a selection by holding");
}

/// `[parameters.physics]` reaches the simulation and the database says what it was: with every
/// valid candidate simulated, a load of 30 times the weight (some 90 N on a bottle, against
/// fingers of about 1 N m), the weight of 10 kg or a 40 times denser object lets none hold
/// where the default protocol has some hold, a feeble squeeze or soft motors hold fewer, and
/// the squeeze alone (no load) holds at least every grasp that also survives the loads. Only
/// the selected row has a verdict under DexGraspBench's fixed load, and it is the one a whole
/// run under that load (`load_mass = 0.1`) gives the same candidate.
#[test]
fn the_manifest_s_physics_settings_are_the_ones_simulated_and_reported() {
    use warpgrasp::output::{part_files, read_metadata, read_rows};
    use warpgrasp::pipeline::{PHYSICS, metadata_value};
    let run_all = |physics: &str| {
        let parameters = format!(
            "variants = 2\npose_samples = 12\nrealignments = 2\nnaive = false\n\
             validate = \"fc\"\n[parameters.physics]\n{physics}"
        );
        let (_dir, out) = bottle_database(&parameters, &["bottle_00"]);
        let metadata = read_metadata(&part_files(&out).unwrap()[0]).unwrap();
        let physics = metadata_value(&metadata, PHYSICS).unwrap().to_string();
        let rows = read_rows(&out).unwrap();
        let verdicts: Vec<Option<bool>> = rows.iter().map(|r| r.sim_pass).collect();
        // Only the selected row is simulated under the fixed load as well.
        let fixed: Vec<(usize, bool)> =
            (0..rows.len()).filter_map(|i| rows[i].sim_pass_fixed.map(|pass| (i, pass))).collect();
        let selected: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].selected).collect();
        assert_eq!(fixed.iter().map(|f| f.0).collect::<Vec<_>>(), selected, "{physics}");
        (verdicts, physics, fixed)
    };
    let run = |physics: &str| {
        let (verdicts, physics, _) = run_all(physics);
        (verdicts, physics)
    };
    // The selected grasp's fixed-load verdict is what a whole run under that load finds for it.
    let (default, default_physics, fixed) = run_all("");
    let (by_fixed_run, _) = run("load_mass = 0.1");
    assert_eq!(fixed.len(), 1);
    assert_eq!(by_fixed_run[fixed[0].0], Some(fixed[0].1));
    let (heavy, heavy_physics) = run("load_factor = 30.0");
    let (unloaded, unloaded_physics) = run("load_factor = 0.0");
    let (fixed_heavy, fixed_physics) = run("load_mass = 10.0");
    // The density reaches the simulated body: 40 times heavier, nothing holds.
    let (dense, _) = run("density = 20000.0");
    // The motors' settings reach them: a squeeze of 5 % of the effort, or motors ten times
    // softer (their aim 2.5 rad past the grasp, fingers swinging through), hold fewer.
    let (weak, _) = run("squeeze = 0.05");
    let (soft, _) = run("compliance = 5.0");
    let holds = |v: &[Option<bool>]| v.iter().filter(|p| **p == Some(true)).count();
    assert!(default.iter().filter(|p| p.is_some()).count() > 5, "too few simulated: {default:?}");
    assert!(holds(&default) > 0, "none held with the default protocol");
    assert_eq!(holds(&heavy), 0, "{heavy:?}");
    assert_eq!(holds(&fixed_heavy), 0, "{fixed_heavy:?}");
    assert_eq!(holds(&dense), 0, "{dense:?}");
    assert!(holds(&weak) < holds(&default), "{weak:?} against {default:?}");
    assert!(holds(&soft) < holds(&default), "{soft:?} against {default:?}");
    assert_eq!(unloaded.len(), default.len());
    for (i, (d, u)) in default.iter().zip(&unloaded).enumerate() {
        if *d == Some(true) {
            assert_eq!(*u, Some(true), "row {i} holds under the loads but not without them");
        }
    }
    assert!(default_physics.contains("\"load_factor\":1.0"), "{default_physics}");
    assert!(heavy_physics.contains("\"load_factor\":30.0"), "{heavy_physics}");
    assert!(fixed_physics.contains("\"load_mass\":10.0"), "{fixed_physics}");
    assert!(unloaded_physics.contains("\"load_factor\":0.0"), "{unloaded_physics}");
}
