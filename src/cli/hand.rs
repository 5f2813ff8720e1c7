//! `warpgrasp hand HAND`: what a hand model holds (links, DOF, limits and efforts, fingers,
//! reference points).

use std::path::PathBuf;
use std::process::ExitCode;

use nalgebra::Isometry3;
use warpgrasp::hand::{
    Hand, HandShapes, Kinematics, Segment, load_hand, load_hand_description, self_penetrations,
};

use super::Output;

/// Arguments of `warpgrasp hand`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand: its description (.toml) or its URDF (the description next to it, same name with
    /// .toml, is used where it exists).
    hand: PathBuf,
}

/// Prints the hand's summary.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let description = if args.hand.extension().is_some_and(|e| e == "toml") {
        Some(args.hand.clone())
    } else {
        let sidecar = args.hand.with_extension("toml");
        sidecar.exists().then_some(sidecar)
    };
    let hand: Option<Hand> = description.map(load_hand_description).transpose()?;
    let model = match &hand {
        Some(hand) => hand.model.clone(),
        None => load_hand(&args.hand)?,
    };
    // The open configuration must not self-collide (all zeros without a description).
    let self_collisions: Vec<(String, String, f64)> = match &hand {
        Some(hand) => {
            let shapes = HandShapes::new(hand)?;
            let mut kinematics = Kinematics::new(&hand.model);
            kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
            let mut found = Vec::new();
            self_penetrations(&shapes, &kinematics, 0.0, &mut found);
            found
                .iter()
                .map(|p| {
                    let other = p.other.map_or(0, |o| o.0);
                    (model.links[p.link].clone(), model.links[other].clone(), p.depth)
                })
                .collect()
        }
        None => Vec::new(),
    };
    if output.json {
        let checked = hand.is_some();
        outln!(
            "{}",
            serde_json::json!({
                "model": model,
                "hand": hand,
                "open_self_collision": checked.then_some(&self_collisions),
            })
        );
        return Ok(if self_collisions.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE });
    }
    outln!(
        "{} ({}): {} links, {} joints, {} DOF",
        args.hand.display(),
        model.name,
        model.links.len(),
        model.joints.len(),
        model.dof()
    );
    for &j in &model.dofs {
        let joint = &model.joints[j];
        let effort = joint.effort.map_or("no effort".into(), |e| format!("effort {e} N m"));
        outln!(
            "  {:20} {:?} [{:.3}, {:.3}] {effort}, moves {}",
            joint.name,
            joint.kind,
            joint.limits.0,
            joint.limits.1,
            model.links[joint.child]
        );
    }
    for joint in model.joints.iter().filter(|j| j.mimic.is_some()) {
        let (leader, multiplier, offset) = joint.mimic.expect("filtered");
        outln!(
            "  {:20} = {multiplier} x {} + {offset}",
            joint.name,
            model.joints[model.dofs[leader]].name
        );
    }
    match &hand {
        Some(hand) => {
            outln!("  palm: {}", model.links[hand.palm]);
            for f in &hand.fingers {
                let joints: Vec<&str> =
                    f.joints.iter().map(|&j| model.joints[j].name.as_str()).collect();
                outln!("  finger {}: {} (closing {:?})", f.name, joints.join(", "), f.closing);
                let segments: Vec<String> = Segment::ALL
                    .iter()
                    .filter_map(|&s| f.segment_link(s).map(|l| format!("{s} {}", model.links[l])))
                    .collect();
                outln!("    segments: {}", segments.join(", "));
            }
            outln!("  reference points: {}", hand.reference_points.len());
            for r in &hand.reference_points {
                outln!(
                    "    {:18} at ({:.4}, {:.4}, {:.4}) normal ({:.2}, {:.2}, {:.2}) weight {}",
                    model.links[r.link],
                    r.point.x,
                    r.point.y,
                    r.point.z,
                    r.normal.x,
                    r.normal.y,
                    r.normal.z,
                    r.weight
                );
            }
        }
        None => outln!(
            "  no hand description (.toml) next to the URDF: palm, fingers and reference points unknown"
        ),
    }
    if hand.is_some() {
        if self_collisions.is_empty() {
            outln!("  open configuration: free of self-collision");
        } else {
            outln!("  open configuration SELF-COLLIDES (fix [open] or self_collision_ignore):");
            for (a, b, depth) in &self_collisions {
                outln!("    {a} and {b}, {:.1} mm deep", depth * 1000.0);
            }
            return Ok(ExitCode::FAILURE);
        }
    }
    Ok(ExitCode::SUCCESS)
}
