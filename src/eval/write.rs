//! `report.md` and the CSV tables of an evaluation, with the paper's figures beside ours.

use std::path::{Path, PathBuf};

use super::report::{Evaluation, Outcome, Transfer};
use super::sheet::write_sheets;
use super::tables::{
    Table, key_contacts, selection, sensitivity, stages, table_one, table_three,
    table_three_unjudged, table_two, transfers, transfers_where,
};
use crate::error::{Error, Result};
use crate::io::write_atomically;
use crate::output::StoredRow;
use crate::pipeline::{
    Catalogue, FRICTION, PHYSICS, Parameters, Physics, VALIDATE, VALIDATE_LIMIT, ValidateMode,
    keys, metadata_value,
};
use crate::validate::Squeeze;

/// How the protocol's motors squeeze, as the report's physics paragraph says it.
fn squeezing(protocol: &crate::validate::ValidateConfig) -> String {
    match protocol.squeeze_rule {
        Squeeze::Uniform => {
            format!("the closing joints squeeze with {} of their effort", protocol.squeeze)
        }
        Squeeze::Contacts => format!(
            "each link touching the object aims {} mm past its contact along the normal \
             (`squeeze_rule = \"contacts\"`), the other joints holding",
            protocol.squeeze_depth * 1e3
        ),
        Squeeze::Balanced => format!(
            "the joints squeeze with the torques of internal contact forces in equilibrium, \
             within {} of their effort (`squeeze_rule = \"balanced\"`)",
            protocol.squeeze
        ),
    }
}

/// What "holds in simulation" means, for the report, with the protocol's settings from the
/// database's metadata; a database that does not store them (written by an older warpgrasp) is
/// said to, and described with the defaults.
fn physics_text(metadata: &[(String, String)]) -> String {
    let setting = |key: &str| metadata_value(metadata, key);
    let defaults = Parameters::default();
    let stored: Option<Physics> = setting(PHYSICS).and_then(|json| serde_json::from_str(json).ok());
    let mut physics = stored.unwrap_or_default();
    // Databases written before the simplified contact mesh simulated the exact one.
    if setting(PHYSICS).is_some_and(|json| !json.contains("\"mesh_tolerance\"")) {
        physics.mesh_tolerance = 0.0;
    }
    let mesh = match physics.mesh_tolerance {
        0.0 => "its exact mesh".to_string(),
        t => format!(
            "its mesh simplified within {} mm for the contacts (the start penetration is measured \
             against the exact one)",
            t * 1e3
        ),
    };
    let friction = setting(FRICTION).map_or_else(|| defaults.friction.to_string(), str::to_string);
    // The protocol as the simulation runs it: the stored settings and the fixed ones.
    let protocol = physics.config(defaults.friction);
    let hand = setting(keys::HAND_NAME).unwrap_or("the hand");
    let weight = match physics.load_mass {
        Some(mass) => format!("the weight of {mass} kg (whatever the object's mass)"),
        None => "the object's weight".to_string(),
    };
    let load = match physics.load_factor {
        0.0 => "no load follows (`load_factor = 0`)".to_string(),
        1.0 => format!("then {weight} pulls it"),
        f => format!("then {f} times {weight} pulls it"),
    };
    let mode = setting(VALIDATE).and_then(|mode| mode.parse::<ValidateMode>().ok());
    let selection = match mode {
        Some(ValidateMode::Fc) => {
            "Every valid candidate was simulated (`validate = \"fc\"`); the selected \
                       grasp is the best-scored one that holds, else the best-scored one."
                .to_string()
        }
        Some(ValidateMode::None) => {
            "No candidate was simulated (`validate = \"none\"`): the selection is \
                         by the score alone."
                .to_string()
        }
        _ => format!(
            "The selected grasp is the best-scored valid candidate that holds, simulating best \
             first (at most {} per transfer and method), else the best-scored one.",
            setting(VALIDATE_LIMIT)
                .map_or_else(|| defaults.validate_limit.to_string(), str::to_string)
        ),
    };
    let fixed = match mode {
        Some(ValidateMode::None) => String::new(),
        _ => format!(
            " Each selected grasp is also simulated under DexGraspBench's fixed load, the weight \
             of {} kg ({:.2} N) whatever the object weighs (Table III's rows \"holds under a \
             fixed 0.98 N\").",
            crate::validate::FIXED_LOAD_MASS,
            crate::validate::FIXED_LOAD_MASS * 9.81
        ),
    };
    let unstated = if stored.is_none() {
        "The database does not state its physics protocol (it was written by an older \
         warpgrasp); this is the default one. "
    } else {
        ""
    };
    format!(
        "{unstated}A grasp holds when, simulated in rapier with an actuated hand, the object \
         stays with it: the object is a free body with {mesh} ({density} kg/m^3, mu \
         {friction}); the hand ({hand}) is a multibody on the fixed palm whose joints are \
         position-controlled with torques bounded by their efforts (`warpgrasp hand` lists \
         them), mimic joints coupled. From the grasp {squeezing} (stiffness: effort / \
         {compliance} rad); {load} along each axis of the \
         hand frame in turn, for up to {load_time} s. It holds when neither the squeeze nor \
         any load moves it more than {displacement} cm or turns it more than {rotation} \
         degrees; a grasp that starts more than {penetration} mm inside the object fails. Like \
         DexGraspBench (BODex) the joints are position-controlled and squeeze past the grasp \
         and the load acts on the object along six axes (DexGraspBench: 1 N, the weight of a \
         fixed 0.1 kg whatever the object, 2 s each, 5 cm); DexGraspNet rotates gravity \
         instead and judges by remaining contact. {selection}{fixed}\n",
        density = protocol.density,
        squeezing = squeezing(&protocol),
        compliance = protocol.compliance,
        load_time = protocol.load_time,
        displacement = protocol.max_displacement * 100.0,
        rotation = protocol.max_rotation.to_degrees().round(),
        penetration = protocol.max_penetration * 1000.0,
    )
}

/// The judge radii of the sensitivity table (m).
pub const SENSITIVITY_RADII: [f64; 4] = [0.010, 0.015, 0.020, 0.025];

/// The paper's four categories, whose figures the report compares against.
const PAPER_CATEGORIES: [&str; 4] = ["spray_bottle", "joystick", "shovel_handle", "drill"];

const PAPER: &str = "\
The paper's figures (Sec. IV, DLR/HIT hand II, real scanned objects, functionality judged by \
visual inspection):

- 30 of 32 transfers stable (FC), 28 of 32 stable and functional with warps (87.5 %); 17 of 32 \
  with the naive method (53 %).
- Table I (functional grasps by producing phase): feasibility 3/28, sampling 18/28, \
  realignment 7/28.
- Table II (mean epsilon ratio, transferred over source): spray bottles 26.43, joysticks 4.38, \
  shovels 2.04, drills 6.88; average 7.38.
- Table III (with warps / naive): spray bottles 3/4 / 2/4, joysticks 4/4 / 2/4, shovels \
  11/12 / 6/12, drills 10/12 / 7/12.
- 12.63 min of replanning per contact variant.

What differs here: the objects are procedural instances of the default dataset (3 to 5 per \
category, 9 targets instead of the paper's 11) whose ground-truth correspondence lets an \
automatic judge replace visual inspection; the hand is our DLR/HIT II model from its published \
kinematics with capsule and box collision shapes; the source grasps come from recipes through \
`warpgrasp author` rather than from a human demonstrator.
";

/// The contact sheets a report draws (Fig. 5): the database's rows and the catalogue of the
/// objects and hand they name.
#[derive(Debug, Clone, Copy)]
pub struct Sheets<'a> {
    /// The objects and hand.
    pub catalogue: &'a Catalogue,
    /// The database's rows.
    pub rows: &'a [StoredRow],
    /// Tile size (pixels).
    pub tile: (usize, usize),
}

/// Writes `report.md` and one CSV per table into `dir` (created if missing), and with `sheets`
/// one contact sheet per category (`sheet-CATEGORY.png`) that the report shows; returns the
/// files. `metadata` is the database's key-value metadata (`output::read_metadata`), from which
/// the report names the replanning settings that generated it.
pub fn write_report(
    evaluation: &Evaluation,
    manifest: &Path,
    metadata: &[(String, String)],
    dir: &Path,
    sheets: Option<Sheets>,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io { path: dir.into(), source })?;
    let mut tables = vec![
        table_one(evaluation),
        table_two(evaluation),
        table_three(evaluation),
        selection(evaluation),
        sensitivity(evaluation, &SENSITIVITY_RADII),
        stages(evaluation),
        transfers(evaluation),
    ];
    tables.extend(key_contacts(evaluation));
    let mut written = Vec::new();
    for table in &tables {
        let path = dir.join(format!("{}.csv", table.name));
        write_atomically(&path, table.csv().as_bytes())?;
        written.push(path);
    }
    let mut text = markdown(evaluation, manifest, metadata, &tables);
    if let Some(Sheets { catalogue, rows, tile }) = sheets {
        let pictures = write_sheets(catalogue, rows, dir, tile)?;
        text += "\n## Pictures\n\nEach source grasp left of the dashed line, its transfers \
                 (selected grasps, warped) to the right; orange frame: no valid grasp, red \
                 frame: not functional.\n\n";
        for sheet in &pictures {
            let name = sheet.file_name().unwrap_or_default().to_string_lossy();
            text += &format!("![{name}]({name})\n\n");
        }
        written.extend(pictures);
    }
    let path = dir.join("report.md");
    write_atomically(&path, text.as_bytes())?;
    written.push(path);
    Ok(written)
}

/// Success counts (warped, naive, transfers) over the transfers of `categories` (all if empty).
pub fn success(evaluation: &Evaluation, categories: &[&str]) -> (usize, usize, usize) {
    (
        count(evaluation, categories, |t| t.warped.as_ref().is_some_and(|o| o.functional)),
        count(evaluation, categories, |t| t.naive.as_ref().is_some_and(|o| o.functional)),
        count(evaluation, categories, |_| true),
    )
}

/// The transfers of `categories` (all if empty) for which `pick` holds.
fn count(evaluation: &Evaluation, categories: &[&str], pick: fn(&Transfer) -> bool) -> usize {
    evaluation
        .transfers
        .iter()
        .filter(|t| categories.is_empty() || categories.contains(&t.pair.category.as_str()))
        .filter(|t| pick(t))
        .count()
}

/// The transfers of `categories` (all if empty) in which some valid candidate is functional,
/// with warps and naive: the most any selection rule could have reached.
pub fn generated(evaluation: &Evaluation, categories: &[&str]) -> (usize, usize) {
    fn some(outcome: &Option<Outcome>) -> bool {
        outcome.as_ref().is_some_and(|o| o.candidates.functional > 0)
    }
    (
        count(evaluation, categories, |t| some(&t.warped)),
        count(evaluation, categories, |t| some(&t.naive)),
    )
}

fn percent(k: usize, n: usize) -> String {
    if n == 0 { "-".into() } else { format!("{:.1} %", 100.0 * k as f64 / n as f64) }
}

fn markdown(
    evaluation: &Evaluation,
    manifest: &Path,
    metadata: &[(String, String)],
    tables: &[Table],
) -> String {
    let (w, n, total) = success(evaluation, &[]);
    let (pw, pn, ptotal) = success(evaluation, &PAPER_CATEGORIES);
    let (g, pg) = (generated(evaluation, &[]).0, generated(evaluation, &PAPER_CATEGORIES).0);
    let judge = &evaluation.judge;
    let setting = |key: &str| metadata_value(metadata, key);
    let replanning = match (setting(keys::SELECTION), setting(keys::PREGRASP)) {
        (Some(selection), Some(pregrasp)) => format!(
            "Replanning (from the database's metadata): selection `{selection}`, pre-grasp \
             `{pregrasp}`."
        ),
        _ => "The database's metadata does not name its selection and pre-grasp (written by an \
              older warpgrasp)."
            .to_string(),
    };
    // A database written before `sample_share` closed every pose sample.
    let share = setting(keys::PARAMETERS)
        .and_then(|json| serde_json::from_str::<serde_json::Value>(json).ok())
        .and_then(|p| p.get("sample_share")?.as_f64())
        .unwrap_or(1.0);
    let replanning = if share < 1.0 {
        format!(
            "{replanning} Only the share {share} of each warped variant's pose samples nearest \
             the warped contacts by f_c (eq. 7) was closed (`sample_share`); the others are \
             `skipped` rows."
        )
    } else {
        replanning
    };
    let mut out = format!(
        "# warpgrasp evaluation\n\n\
         Manifest `{}`, {} candidate rows{}, {} transfers; warpgrasp {}. {replanning}\n\n\
         Judge: a transferred grasp is functional when its contacts on the same hand links lie \
         within {:.0} mm (canonical frame) of the source grasp's contacts for at least {:.0} % \
         of the source contact weight, and every key contact (e.g. index fingertip on the \
         trigger) lies on its part. Success = the selected grasp is collision-free, force \
         closure and functional.\n\n\
         ## Summary\n\n",
        manifest.display(),
        evaluation.rows,
        match evaluation.skipped {
            0 => String::new(),
            n => format!(" ({n} of them `skipped`, not computed)"),
        },
        total,
        env!("CARGO_PKG_VERSION"),
        judge.radius * 1e3,
        judge.min_share * 100.0,
    );
    let unjudged = !evaluation.judged();
    if unjudged {
        // Without ground truth every functional count is 0 by construction: say what was
        // measured instead, and leave the functional tables out.
        fn stable(o: &Option<Outcome>) -> bool {
            o.as_ref().is_some_and(|o| o.valid)
        }
        fn holds(o: &Option<Outcome>) -> bool {
            o.as_ref().is_some_and(|o| o.valid && o.sim_pass == Some(true))
        }
        let sw = count(evaluation, &[], |t| stable(&t.warped));
        let sn = count(evaluation, &[], |t| stable(&t.naive));
        let hw = count(evaluation, &[], |t| holds(&t.warped));
        let hn = count(evaluation, &[], |t| holds(&t.naive));
        out += &format!(
            "- No target has ground truth, so no transfer is judged functional; the tables of \
               functional counts are left out (their CSV files are still written).\n\
             - Stable (collision-free force closure) selected grasps: {sw}/{total} with warps, \
               {sn}/{total} naive; holding in the physics test: {hw}/{total} and {hn}/{total}.\n\
             - Where the targets have part labels, the key-contact table says whether the key \
               contacts lie on their parts.\n\n"
        );
    } else {
        out += &format!(
            "- All categories: **{w}/{total} ({}) with warps**, {n}/{total} ({}) naive.\n\
             - The paper's four categories: **{pw}/{ptotal} ({}) with warps**, {pn}/{ptotal} \
               ({}) naive; the paper: 28/32 (87.5 %) and 17/32 (53 %).\n\
             - With warps, some valid candidate is functional in {g}/{total} transfers \
               ({pg}/{ptotal} on the paper's four categories): the selection (the best-scored \
               that holds in simulation, else the best-scored) picks one in {w} ({pw}).\n\n",
            percent(w, total),
            percent(n, total),
            percent(pw, ptotal),
            percent(pn, ptotal),
        );
    }
    // Without ground truth only these say something: stability and holding (III's rows of
    // them), the key contacts on their parts.
    let measured = |name: &str| !unjudged || matches!(name, "table3" | "keys");
    for table in tables {
        if table.name == "transfers" || !measured(table.name) {
            continue;
        }
        let table = match table.name {
            "table3" if unjudged => table_three_unjudged(evaluation),
            _ => table.clone(),
        };
        out += &table.markdown();
        out += "\n";
    }
    out += "## Failures\n\n";
    let mut failed = transfers_where(evaluation, |o| !o.functional);
    failed.title = "Transfers that did not succeed, and why".into();
    out += &failed.markdown();
    out += "\nEvery transfer is in `transfers.csv`.\n\n## The physics test\n\n";
    out += &physics_text(metadata);
    out += "\n## The paper\n\n";
    out += PAPER;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_physics_paragraph_states_the_database_s_protocol() {
        let physics = Physics {
            density: 800.0,
            mesh_tolerance: 0.0005,
            squeeze: 0.75,
            compliance: 0.2,
            load_factor: 0.0,
            load_mass: None,
            ..Physics::default()
        };
        let metadata = vec![
            (PHYSICS.to_string(), serde_json::to_string(&physics).unwrap()),
            (FRICTION.to_string(), "0.6".to_string()),
            (VALIDATE.to_string(), "selected".to_string()),
            (VALIDATE_LIMIT.to_string(), "24".to_string()),
            ("hand_name".to_string(), "leap_hand".to_string()),
        ];
        let text = physics_text(&metadata);
        for expected in [
            "800 kg/m^3, mu 0.6",
            "(leap_hand)",
            "0.75 of their effort",
            "effort / 0.2 rad",
            "no load follows",
            "at most 24 per transfer",
            "simplified within 0.5 mm",
        ] {
            assert!(text.contains(expected), "{expected:?} missing from: {text}");
        }
        assert!(!text.contains("does not state"), "{text}");
        // A database that stores no protocol says so, and is described with the defaults.
        let text = physics_text(&[]);
        for expected in [
            "does not state its physics protocol",
            "500 kg/m^3, mu 0.5",
            "0.5 of their effort",
            "effort / 0.5 rad",
            "the object's weight pulls it",
            "with its exact mesh",
        ] {
            assert!(text.contains(expected), "{expected:?} missing from: {text}");
        }
        let fixed = Physics { load_mass: Some(0.1), ..Physics::default() };
        let metadata = vec![
            (PHYSICS.to_string(), serde_json::to_string(&fixed).unwrap()),
            (VALIDATE.to_string(), "fc".to_string()),
        ];
        let text = physics_text(&metadata);
        assert!(text.contains("then the weight of 0.1 kg (whatever"), "{text}");
        assert!(text.contains("Every valid candidate was simulated"), "{text}");
        assert!(text.contains("fixed load, the weight of 0.1 kg (0.98 N)"), "{text}");
        // A protocol stored before the contact mesh was simplified simulated the exact mesh.
        let old = r#"{"density":500.0,"squeeze":0.5,"squeeze_rule":"uniform","squeeze_depth":0.01,"compliance":0.5,"load_factor":1.0,"load_mass":null}"#;
        let text = physics_text(&[(PHYSICS.to_string(), old.to_string())]);
        assert!(text.contains("with its exact mesh"), "{text}");
        let exact = Physics { mesh_tolerance: 0.0, ..Physics::default() };
        let text = physics_text(&[(PHYSICS.to_string(), serde_json::to_string(&exact).unwrap())]);
        assert!(text.contains("with its exact mesh"), "{text}");
        let metadata = vec![(VALIDATE.to_string(), "none".to_string())];
        let text = physics_text(&metadata);
        assert!(text.contains("No candidate was simulated") && !text.contains("fixed load"));
    }
}
