//! `warpgrasp hand HAND`: what a hand model holds (links, DOF, limits and efforts, fingers,
//! reference points, the palm's reference point).

use std::path::PathBuf;
use std::process::ExitCode;

use warpgrasp::hand::{
    Hand, Segment, SelfCollision, load_hand, load_hand_description, self_collisions,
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
    let self_collisions: Vec<SelfCollision> = match &hand {
        Some(hand) => self_collisions(hand, &hand.open, 0.0)?,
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
            let a = hand.approach;
            outln!("  approach (palm normal, hand frame): [{:.3}, {:.3}, {:.3}]", a.x, a.y, a.z);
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
            let p = &hand.palm_point;
            outln!(
                "  palm point (for recipes' palm contacts): ({:.4}, {:.4}, {:.4}) normal ({:.2}, \
                 {:.2}, {:.2}) on {}",
                p.point.x,
                p.point.y,
                p.point.z,
                p.normal.x,
                p.normal.y,
                p.normal.z,
                model.links[p.link]
            );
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
            for c in &self_collisions {
                outln!("    {} and {}, {:.1} mm deep", c.link, c.other, c.depth * 1000.0);
            }
            return Ok(ExitCode::FAILURE);
        }
    }
    Ok(ExitCode::SUCCESS)
}
