//! Counts the rows of a grasp database whose final configuration has the hand penetrating
//! itself: for every `ok` row, the hand at its stored pose and joints, the deepest penetration
//! between the link pairs that self-collision checks, by the library's exact pair queries
//! (`hand::deepest_self_penetration`: capsules in closed form, other shapes by parry).
//!
//! `cargo run --release --example hand_penetration -- HAND.toml DB...` prints, per database,
//! the `ok` rows and how many penetrate deeper than 0.5 mm (the removal tolerance), 1 mm and
//! 5 mm, the deepest (mm) with its link pair, and the same for the rows of every status; then
//! the selected `ok` rows (one per grasp, target and method): how many, how many penetrate
//! deeper than 0.5 mm, and of those the judge's functional ones.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use warpgrasp::hand::{HandShapes, Kinematics, deepest_self_penetration, load_hand_description};
use warpgrasp::output::read_rows;
use warpgrasp::replan::Status;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let hand_path = args.next().ok_or("usage: hand_penetration HAND.toml DB...")?;
    let hand = load_hand_description(&hand_path)?;
    let shapes = HandShapes::new(&hand)?;
    let mut kinematics = Kinematics::new(&hand.model);
    for db in args {
        let rows = read_rows(&db)?;
        println!("{db}: {} rows", rows.len());
        let mut by_status: Vec<(Status, Vec<f64>, f64, String)> = Vec::new();
        // Selected ok rows: all, functional, deeper than 0.5 mm, both.
        let mut selected = [0usize; 4];
        for row in &rows {
            if row.joints.len() != hand.model.dof() {
                continue; // a failed unit's row: nothing closed
            }
            let [x, y, z, w, i, j, k] = row.hand_pose;
            let pose = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k)),
            );
            kinematics.update(&hand.model, &pose, &row.joints);
            let deepest = deepest_self_penetration(&shapes, &kinematics);
            let depth = deepest.map_or(0.0, |p| p.depth.max(0.0));
            let pair = deepest
                .map(|p| {
                    let other = p.other.map_or("?", |(b, _)| hand.model.links[b].as_str());
                    format!("{} / {other}", hand.model.links[p.link])
                })
                .unwrap_or_default();
            if row.selected && row.status == Status::Ok {
                let functional = row.functional == Some(true);
                let deep = depth > 5e-4;
                selected[0] += 1;
                selected[1] += usize::from(functional);
                selected[2] += usize::from(deep);
                selected[3] += usize::from(functional && deep);
            }
            let entry = match by_status.iter_mut().position(|e| e.0 == row.status) {
                Some(e) => &mut by_status[e],
                None => {
                    by_status.push((row.status, Vec::new(), 0.0, String::new()));
                    by_status.last_mut().expect("just pushed")
                }
            };
            entry.1.push(depth);
            if depth > entry.2 {
                entry.2 = depth;
                entry.3 = pair;
            }
        }
        by_status.sort_by_key(|e| e.0);
        for (status, depths, max, pair) in &by_status {
            let over = |t: f64| depths.iter().filter(|&&d| d > t).count();
            println!(
                "  {:<22} {:>6} rows: > 0.5 mm {:>5}, > 1 mm {:>5}, > 5 mm {:>5}, max {:.2} mm ({pair})",
                status.name(),
                depths.len(),
                over(5e-4),
                over(1e-3),
                over(5e-3),
                max * 1e3
            );
        }
        println!(
            "  selected ok rows {}: functional {}, > 0.5 mm {}, functional and > 0.5 mm {}",
            selected[0], selected[1], selected[2], selected[3]
        );
    }
    Ok(())
}
