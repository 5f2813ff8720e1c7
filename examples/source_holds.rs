//! Whether each source grasp of a folder holds on its own source object in the physics test:
//! every `OBJECT_GRASP.toml` of the folder closed again from its file on
//! `datasets/default/OBJECT.ply` and validated under the default protocol (the object's own
//! weight) and under DexGraspBench's fixed 0.98 N.
//!
//! `cargo run --release --example source_holds -- HAND.toml FOLDER`, from the repository root
//! (the objects are read from `datasets/default/` there).

use std::path::PathBuf;

use warpgrasp::hand::{ClosingConfig, HandShapes, ObjectCollider, load_hand_description};
use warpgrasp::io::load_mesh;
use warpgrasp::replan::load_source_grasp;
use warpgrasp::validate::{SimObject, ValidateConfig, validate_grasp};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [hand, folder] = args.as_slice() else {
        return Err("usage: source_holds HAND.toml FOLDER".into());
    };
    let hand = load_hand_description(hand)?;
    let shapes = HandShapes::new(&hand)?;
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(folder)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    let physics = ValidateConfig::default();
    let (mut own, mut fixed) = (0, 0);
    for file in &files {
        let stem = file.file_stem().unwrap_or_default().to_string_lossy().to_string();
        let Some((object, _)) = stem.rsplit_once('_') else { continue };
        let mesh = load_mesh(format!("datasets/default/{object}.ply"), &Default::default())?;
        let collider = ObjectCollider::new(&mesh)?;
        let body = SimObject::new(&mesh, &physics)?;
        let grasp = load_source_grasp(file)?;
        let (q, contacts) = grasp.contacts(&hand, &shapes, &collider, &ClosingConfig::default())?;
        let under = |config: &ValidateConfig| {
            validate_grasp(&hand, &shapes, &body, &collider, &grasp.pose, &q, config)
        };
        let (a, b) = (under(&physics), under(&physics.fixed_load()));
        own += a.pass as usize;
        fixed += b.pass as usize;
        let links: Vec<&str> = contacts.iter().filter_map(|c| c.link.as_deref()).collect();
        println!(
            "{stem:32} {:.2} kg  own weight {:5} ({:.3} m, {:.2} rad)  0.98 N {:5}  {}",
            body.mass(),
            a.pass,
            a.max_displacement,
            a.max_rotation,
            b.pass,
            links.join(" ")
        );
    }
    println!("hold under their own weight: {own} of {}; under 0.98 N: {fixed}", files.len());
    Ok(())
}
