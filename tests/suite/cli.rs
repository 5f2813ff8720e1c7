//! The `warpgrasp` binary as a user runs it.

use std::path::Path;
use std::process::Output;

use crate::common::warpgrasp;

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn help_and_version() {
    let help = warpgrasp(&["--help"]);
    assert!(help.status.success());
    assert!(stdout(&help).contains("inspect"));
    let version = warpgrasp(&["--version"]);
    assert_eq!(stdout(&version).trim(), format!("warpgrasp {}", env!("CARGO_PKG_VERSION")));
}

#[test]
fn inspect_json_reports_the_unit_cube() {
    let output = warpgrasp(&["inspect", "tests/fixtures/cube.obj", "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(report["triangles"], 12);
    assert_eq!(report["watertight"], true);
    let close = |v: &serde_json::Value, x: f64| (v.as_f64().unwrap() - x).abs() < 1e-12;
    assert!(close(&report["mass"]["area"], 6.0));
    assert!(close(&report["mass"]["volume"], 1.0));
    for k in 0..3 {
        assert!(close(&report["mass"]["centre_of_mass"][k], 0.5));
    }
    // round(6 m^2 * 188,349 m^-2)
    assert_eq!(report["surflets"], 1_130_094);
}

#[test]
fn inspect_human_summary_in_millimetres() {
    let output = warpgrasp(&["inspect", "tests/fixtures/cube.obj", "--units", "mm"]);
    assert!(output.status.success());
    let text = stdout(&output);
    assert!(text.contains("area              0.000006 m^2"), "{text}");
    assert!(text.contains("watertight        yes"), "{text}");
}

#[test]
fn a_bad_mesh_fails_with_one_clear_line_and_the_good_ones_still_report() {
    let output = warpgrasp(&[
        "inspect",
        "tests/fixtures/nan_vertex.obj",
        "tests/fixtures/cube.obj",
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let lines: Vec<serde_json::Value> =
        stdout(&output).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0]["error"].as_str().unwrap().contains("non-finite"));
    assert_eq!(lines[1]["triangles"], 12);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("error: tests/fixtures/nan_vertex.obj: vertex 2"), "{stderr}");
    assert!(stderr.contains("1 of 2 meshes"), "{stderr}");
}

#[test]
fn a_missing_file_names_the_file_and_the_cause() {
    let output = warpgrasp(&["inspect", "nowhere.stl"]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("error: cannot read nowhere.stl"), "{stderr}");
    assert!(stderr.contains("caused by: No such file"), "{stderr}");
}

#[test]
fn quality_of_a_caging_grasp_on_the_demo_bottle() {
    let args = ["quality", "--object", "datasets/demo/bottle.obj"];
    let output = warpgrasp(
        &[&args[..], &["--contacts", "tests/fixtures/bottle_grasp.json", "--json"]].concat(),
    );
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert_eq!(report["quality"]["fc"], true);
    assert_eq!(report["quality"]["contacts"], 5);
    let epsilon = report["quality"]["epsilon"].as_f64().unwrap();
    assert!(epsilon > 0.0);
    let fast = warpgrasp(
        &[
            &args[..],
            &["--contacts", "tests/fixtures/bottle_grasp.json", "--epsilon-only", "--json"],
        ]
        .concat(),
    );
    let fast: serde_json::Value = serde_json::from_str(&stdout(&fast)).unwrap();
    assert!((fast["quality"]["epsilon"].as_f64().unwrap() / epsilon - 1.0).abs() < 1e-9);
    assert!(fast["quality"]["volume"].is_null());
    // Without friction, five point contacts cannot resist torque about the bottle's axis.
    let frictionless = warpgrasp(
        &[&args[..], &["--contacts", "tests/fixtures/bottle_grasp.json", "--mu", "0", "--json"]]
            .concat(),
    );
    let report: serde_json::Value = serde_json::from_str(&stdout(&frictionless)).unwrap();
    assert_eq!(report["quality"]["fc"], false);
    assert_eq!(report["quality"]["status"], "not_force_closure");
}

#[test]
fn quality_rejects_a_bad_contacts_file_and_bad_parameters() {
    let output = warpgrasp(&[
        "quality",
        "--object",
        "datasets/demo/bottle.obj",
        "--contacts",
        "tests/fixtures/cube.obj",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("tests/fixtures/cube.obj: invalid contacts file"), "{stderr}");
    let output = warpgrasp(&[
        "quality",
        "--object",
        "datasets/demo/bottle.obj",
        "--contacts",
        "tests/fixtures/bottle_grasp.json",
        "--edges",
        "2",
    ]);
    assert!(String::from_utf8_lossy(&output.stderr).contains("at least 3 edges"));
}

#[test]
fn dataset_generate_writes_instances_that_inspect_describes_and_sheet_renders() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let generated = warpgrasp(&[
        "dataset",
        "generate",
        "--category",
        "drill",
        "--count",
        "2",
        "--seed",
        "4",
        "--out",
        out,
    ]);
    assert!(generated.status.success(), "{}", String::from_utf8_lossy(&generated.stderr));
    let ply = dir.path().join("drill_01.ply");
    assert!(ply.exists() && dir.path().join("drill_01.json").exists());
    let report = warpgrasp(&["inspect", ply.to_str().unwrap(), "--json"]);
    let report: serde_json::Value = serde_json::from_str(&stdout(&report)).unwrap();
    assert_eq!(report["ground_truth"], true);
    let names: Vec<_> = report["parts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_owned())
        .collect();
    assert_eq!(names, ["body", "grip", "trigger", "battery", "chuck"]);
    let png = dir.path().join("sheet.png");
    let sheet =
        warpgrasp(&["dataset", "sheet", out, "--out", png.to_str().unwrap(), "--tile", "64"]);
    assert!(sheet.status.success(), "{}", String::from_utf8_lossy(&sheet.stderr));
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let unknown = warpgrasp(&["dataset", "generate", "--category", "teapot", "--out", out]);
    assert_eq!(unknown.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("known: spray_bottle"));
}

#[test]
fn align_prints_a_transform_and_the_overlap() {
    let args = ["align", "datasets/default/mug_00.ply", "datasets/default/mug_01.ply", "--json"];
    let output = warpgrasp(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let q: Vec<f64> =
        report["rotation_wxyz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-9);
    assert_eq!(report["matrix"][3][3], 1.0);
    assert!(report["overlap"].as_f64().unwrap() > 0.8);
    assert!(report["stats"]["pose_samples"].as_u64().unwrap() > 0);
    let text = stdout(&warpgrasp(&args[..3]));
    assert!(text.contains("overlap") && text.contains("mean shift"), "{text}");
}

#[test]
fn warp_moves_contacts_from_one_drill_to_another() {
    use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
    use warpgrasp::io::{LoadOptions, load_mesh};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mesh =
        load_mesh(root.join("datasets/default/drill_00.ply"), &LoadOptions::default()).unwrap();
    let samples =
        sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(3), seed: 2 }).unwrap();
    let contacts: Vec<_> = samples
        .surflets
        .iter()
        .map(|s| serde_json::json!({ "point": [s.point.x, s.point.y, s.point.z], "normal": [s.normal.x, s.normal.y, s.normal.z], "link": "thumb_distal" }))
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("contacts.json");
    std::fs::write(&file, serde_json::to_string(&contacts).unwrap()).unwrap();
    let output = warpgrasp(&[
        "warp",
        "--source",
        "datasets/default/drill_00.ply",
        "--target",
        "datasets/default/drill_01.ply",
        "--contacts",
        file.to_str().unwrap(),
        "--json",
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    let warped = report["warp"]["contacts"].as_array().unwrap();
    assert_eq!(warped.len(), 3);
    for c in warped {
        assert_eq!(c["link"], "thumb_distal");
        assert_eq!(c["weight"], 1.0);
        assert!(!c["alternatives"].as_array().unwrap().is_empty());
    }
    assert!(!report["warp"]["variants"].as_array().unwrap().is_empty());
}

#[test]
fn hand_describes_the_dlr_hit_hand() {
    let output = warpgrasp(&["hand", "datasets/hands/dlr_hit2/dlr_hit2.urdf"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = stdout(&output);
    assert!(text.contains("15 DOF"), "{text}");
    assert!(text.contains("index_j3") && text.contains("= 1 x index_j2"), "{text}");
    assert!(text.contains("reference points: 15"), "{text}");
    let json: serde_json::Value = serde_json::from_str(&stdout(&warpgrasp(&[
        "hand",
        "datasets/hands/dlr_hit2/dlr_hit2.toml",
        "--json",
    ])))
    .unwrap();
    assert_eq!(json["hand"]["fingers"].as_array().unwrap().len(), 5);
    assert_eq!(json["open_self_collision"], serde_json::json!([]));
    assert!(text.contains("open configuration: free of self-collision"), "{text}");
}

#[test]
fn hand_fails_when_the_open_configuration_self_collides() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/hands/dlr_hit2");
    let text = std::fs::read_to_string(root.join("dlr_hit2.toml")).unwrap();
    // The thumb curled fully into the palm.
    let text = text
        .replace("urdf = \"dlr_hit2.urdf\"", &format!("urdf = {:?}", root.join("dlr_hit2.urdf")))
        .replace("[open]", "[open]\nthumb_j1 = 1.48\nthumb_j2 = 1.13");
    let path = dir.path().join("curled.toml");
    std::fs::write(&path, text).unwrap();
    let output = warpgrasp(&["hand", path.to_str().unwrap()]);
    assert!(!output.status.success());
    let text = stdout(&output);
    assert!(text.contains("SELF-COLLIDES") && text.contains("palm and thumb_distal"), "{text}");
}

/// The demo bottle's grasp transferred onto the demo bottle itself.
const DEMO_TRANSFER: [&str; 7] = [
    "transfer",
    "--source",
    "datasets/demo/bottle.obj",
    "--target",
    "datasets/demo/bottle.obj",
    "--grasp",
    "datasets/demo/bottle_grasp.toml",
];

#[test]
fn transfer_replans_a_grasp_onto_a_target_and_reports_per_stage_counts() {
    let args = [&DEMO_TRANSFER[..], &["--variants", "1", "--pose-samples", "10"]].concat();
    let output = warpgrasp(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = stdout(&output);
    assert!(
        text.contains("variant 0") && text.contains("feasibility") && text.contains("best:"),
        "{text}"
    );
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let json: serde_json::Value = serde_json::from_str(&stdout(&warpgrasp(&json_args))).unwrap();
    let candidates = json["runs"][0]["replan"]["candidates"].as_array().unwrap();
    assert_eq!(candidates.len(), 1 + 10 + 9);
    let best = json["best"]["candidate"].as_u64().unwrap() as usize;
    assert_eq!(candidates[best]["status"], "ok");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("transfer.parquet");
    let written = warpgrasp(&[&args[..], &["--out", out.to_str().unwrap()]].concat());
    assert!(written.status.success(), "{}", String::from_utf8_lossy(&written.stderr));
    let reader =
        parquet::file::reader::SerializedFileReader::new(std::fs::File::open(&out).unwrap())
            .unwrap();
    use parquet::file::reader::FileReader as _;
    assert_eq!(reader.metadata().file_metadata().num_rows(), 20);
    let naive = warpgrasp(&[&args[..], &["--naive"]].concat());
    assert!(naive.status.success(), "{}", String::from_utf8_lossy(&naive.stderr));
    assert!(stdout(&naive).contains("naive"));
}

#[test]
fn transfer_names_a_grasp_file_that_names_no_hand() {
    let dir = tempfile::tempdir().unwrap();
    let grasp = dir.path().join("grasp.toml");
    std::fs::write(&grasp, "[pose]\ntranslation = [0.0, 0.0, 0.0]\n").unwrap();
    // The demo transfer up to `--grasp`, with this grasp.
    let output = warpgrasp(&[&DEMO_TRANSFER[..6], &[grasp.to_str().unwrap()]].concat());
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("grasp.toml") && message.contains("--hand"), "{message}");
}

/// `args` followed by `flag VALUE` is a command-line error (status 2) naming the flag and saying
/// `why`, for each of `values`.
fn refuses(args: &[&str], flag: &str, values: &[&str], why: &str) {
    for value in values {
        let output = warpgrasp(&[args, &[flag, value]].concat());
        assert_eq!(output.status.code(), Some(2), "{flag} {value}");
        let message = String::from_utf8_lossy(&output.stderr);
        assert!(message.contains(flag) && message.contains(why), "{message}");
    }
}

#[test]
fn transfer_refuses_a_sample_share_outside_zero_to_one() {
    refuses(&DEMO_TRANSFER, "--sample-share", &["0", "1.5", "nan"], "(0, 1]");
}

#[test]
fn author_refuses_a_load_mass_that_is_not_a_positive_mass() {
    let author = [
        "author",
        "datasets/recipes/bottle_body.toml",
        "--object",
        "datasets/default/bottle_00.ply",
        "--out",
        "/nonexistent/grasp.toml",
    ];
    refuses(&author, "--load-mass", &["0", "nan", "inf"], "positive mass");
}

#[test]
fn author_survey_writes_a_recipe_of_the_holding_grasp_it_marks_and_says_what_it_simulated() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("surveyed.toml");
    let args = [
        "author",
        "datasets/recipes/dlr_hit2/spray_bottle_support.toml",
        "--object",
        "datasets/default/spray_bottle_00.ply",
        "--survey",
        "4",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    let run = warpgrasp(&args);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let candidates = report["survey"]["candidates"].as_array().unwrap();
    assert_eq!(candidates.len(), 4);
    let best = report["best"].as_u64().unwrap() as usize;
    assert_eq!(candidates[best]["holds"], true);
    // The recipe names the candidate's contacts, the palm among them, and loads as a recipe.
    let recipe = warpgrasp::eval::load_recipe(&out).unwrap();
    assert_eq!(recipe.contacts.len(), candidates[best]["contacts"].as_array().unwrap().len());
    assert!(recipe.contacts.iter().any(|c| c.link == warpgrasp::eval::ContactLink::Palm));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("# Surveyed by `warpgrasp author "), "{text}");
}
