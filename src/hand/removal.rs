//! Collision removal (Algorithm 1, steps 2, 8 and 12): from a configuration where the hand
//! penetrates the object or itself, a nearby one where it does not. Like the paper's physics
//! push-out, each iteration moves the hand pose and the joints along the penetration normals,
//! here by a damped least-squares Jacobian-transpose step on parry's contacts; or, given a
//! preferred motion, it moves along that motion only, as far as needed.

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::collision::{
    Exactness, HandShapes, ObjectCollider, Penetration, collides, object_penetrations,
    self_penetrations,
};
use super::{Hand, Kinematics, point_jacobian};

/// Settings of [`remove_collisions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RemovalConfig {
    /// Penetrations up to this depth count as touching, not colliding (m). Default 0.5 mm.
    pub tolerance: f64,
    /// Each push goes this much beyond the measured depth (m). Default 0.2 mm.
    pub overshoot: f64,
    /// The length a rotation of 1 rad weighs as in the least-squares step (m/rad). Default 0.1,
    /// about a hand's size, so the hand turns as readily as it slides.
    pub rotation_scale: f64,
    /// The length a joint motion of 1 rad weighs as (m/rad); larger keeps the fingers where they
    /// are. Default 0.05.
    pub joint_scale: f64,
    /// The largest weighted step of one iteration (m). Default 1 cm.
    pub max_step: f64,
    /// The most iterations of the free push before it slides out along the summed penetration
    /// normals instead. Default 30.
    pub max_iterations: usize,
    /// The farthest weighted motion along a preferred direction before giving up (m).
    /// Default 0.15.
    pub max_travel: f64,
    /// Self-collisions are removed too. Default true.
    pub self_collision: bool,
}

impl Default for RemovalConfig {
    fn default() -> Self {
        Self {
            tolerance: 5e-4,
            overshoot: 2e-4,
            rotation_scale: 0.1,
            joint_scale: 0.05,
            max_step: 0.01,
            max_iterations: 30,
            max_travel: 0.15,
            self_collision: true,
        }
    }
}

/// How to push the hand out.
#[derive(Debug, Clone, PartialEq)]
pub enum Push {
    /// Along the penetration normals, by the smallest weighted motion.
    Free,
    /// Only along this generalised direction (`6 + dof` entries: translation (m) and rotation
    /// (rad, about the palm's origin), both in the object frame, then joint motions), as far as
    /// needed. The realignment stage uses rotations about the hand's axes.
    Along(Vec<f64>),
}

/// The result of [`remove_collisions`].
#[derive(Debug, Clone, PartialEq)]
pub struct Removal {
    /// The final hand pose (hand frame to object frame).
    pub pose: Isometry3<f64>,
    /// The final joint values.
    pub q: Vec<f64>,
    /// Whether the final configuration is free of collisions (every penetration within the
    /// tolerance).
    pub resolved: bool,
    /// The deepest penetration left (m); at most the tolerance when resolved.
    pub depth: f64,
    /// How far the palm's origin moved (m).
    pub translation: f64,
    /// How far the hand turned (rad).
    pub rotation: f64,
    /// The largest change of one joint (rad or m).
    pub joints: f64,
    /// Least-squares iterations plus configurations tried along a direction.
    pub iterations: usize,
}

/// Pushes the hand at `pose` with joints `q` out of the object and out of itself. A
/// configuration that is already free comes back unchanged with `iterations == 0`.
#[allow(clippy::too_many_arguments)]
pub fn remove_collisions(
    hand: &Hand,
    shapes: &HandShapes,
    object: &ObjectCollider,
    pose: &Isometry3<f64>,
    q: &[f64],
    push: &Push,
    config: &RemovalConfig,
    kinematics: &mut Kinematics,
) -> Removal {
    let start = (*pose, q.to_vec());
    let palm = palm_origin(hand);
    let mut penetrations = Vec::new();
    let mut state = start.clone();
    let mut exactness = Exactness::Sampled;
    let depth_of = |state: &(Isometry3<f64>, Vec<f64>),
                    k: &mut Kinematics,
                    out: &mut Vec<Penetration>,
                    exactness: Exactness| {
        k.update(&hand.model, &state.0, &state.1);
        out.clear();
        object_penetrations(shapes, k, object, config.tolerance, exactness, out);
        if config.self_collision {
            self_penetrations(shapes, k, config.tolerance, out);
        }
        out.iter().map(|p| p.depth).fold(0.0, f64::max)
    };
    let mut depth = depth_of(&state, kinematics, &mut penetrations, exactness);
    let mut iterations = 0;
    let directions = match push {
        Push::Free => {
            while iterations < config.max_iterations {
                if depth <= config.tolerance {
                    // Free by the fast measure: confirm with the exact one, else go on with it.
                    if exactness == Exactness::Exact {
                        break;
                    }
                    exactness = Exactness::Exact;
                    depth = depth_of(&state, kinematics, &mut penetrations, exactness);
                    continue;
                }
                iterations += 1;
                let step = free_step(hand, &palm, kinematics, &state, &penetrations, config);
                state = apply(hand, &palm, &state, &step);
                depth = depth_of(&state, kinematics, &mut penetrations, exactness);
            }
            if exactness == Exactness::Sampled {
                depth = depth_of(&state, kinematics, &mut penetrations, Exactness::Exact);
            }
            // Stuck (pushes from opposite sides cancel, or the nearest surface flips from side to
            // side inside a thin part): slide out along the summed penetration normals, else
            // straight away from the object's centre, which always ends outside.
            let sum: Vector3<f64> =
                penetrations.iter().map(|p| p.direction.into_inner() * p.depth).sum();
            let away = state.0 * palm - object.centre();
            [sum, away]
                .iter()
                .filter_map(|d| d.try_normalize(1e-12))
                .map(|d| {
                    let mut along = vec![0.0; 6 + hand.model.dof()];
                    along[..3].copy_from_slice(d.as_slice());
                    along
                })
                .collect()
        }
        Push::Along(direction) => vec![direction.clone()],
    };
    // A free push that got stuck slides with the joints it started from (its own joint changes
    // may have made the hand self-collide); a directed push starts where it was asked to.
    let from = (state.0, start.1.clone());
    kinematics.update(&hand.model, &from.0, &from.1);
    let reach = shapes
        .shapes
        .iter()
        .map(|s| (kinematics.link_pose(s.link) * s.centre - from.0 * palm).norm() + s.radius)
        .fold(0.0, f64::max);
    for (attempt, direction) in directions.iter().enumerate() {
        if depth <= config.tolerance {
            break;
        }
        // The last resort may travel until the whole hand is out of the object's bounding ball.
        let travel = if attempt > 0 {
            config.max_travel + object.radius() + (object.centre() - from.0 * palm).norm() + reach
        } else {
            config.max_travel
        };
        let norm = weighted_norm(hand, direction, config);
        let trial = |s: f64| apply(hand, &palm, &from, &scaled(direction, s));
        // Only whether a trial collides matters until the last: stop at its first penetration.
        let mut hint = 0;
        let mut collides_at = |s: f64, k: &mut Kinematics, exactness: Exactness| {
            iterations += 1;
            let trial = trial(s);
            k.update(&hand.model, &trial.0, &trial.1);
            let tolerance = config.tolerance;
            collides(shapes, k, object, tolerance, exactness, config.self_collision, &mut hint)
        };
        // March out in 2 mm steps and bisect back to the first free configuration by the fast
        // measure; confirm with the exact one, marching on with it where the fast one was wrong.
        let unit = if norm > 0.0 { 0.002 / norm } else { 0.0 };
        let (mut inside, mut outside) = (0.0, None);
        let mut s = 0.0;
        let mut exactness = Exactness::Sampled;
        while unit > 0.0 && s * norm < travel {
            s += unit;
            if collides_at(s, kinematics, exactness) {
                inside = s;
                continue;
            }
            if exactness == Exactness::Sampled {
                for _ in 0..8 {
                    let mid = 0.5 * (inside + s);
                    if collides_at(mid, kinematics, exactness) {
                        inside = mid;
                    } else {
                        s = mid;
                    }
                }
                if !collides_at(s, kinematics, Exactness::Exact) {
                    outside = Some(s);
                    break;
                }
                exactness = Exactness::Exact;
                inside = s;
                continue;
            }
            outside = Some(s);
            break;
        }
        if let Some(out) = outside {
            iterations += 1;
            state = trial(out);
            depth = depth_of(&state, kinematics, &mut penetrations, Exactness::Exact);
        }
    }
    let centre = |p: &Isometry3<f64>| p * palm;
    Removal {
        translation: (centre(&state.0) - centre(&start.0)).norm(),
        rotation: state.0.rotation.angle_to(&start.0.rotation),
        joints: state.1.iter().zip(&start.1).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
        resolved: depth <= config.tolerance,
        depth,
        pose: state.0,
        q: state.1,
        iterations,
    }
}

/// The palm link's origin in the hand frame (at the zero of any joints above it).
fn palm_origin(hand: &Hand) -> Point3<f64> {
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, &Isometry3::identity(), &vec![0.0; hand.model.dof()]);
    kinematics.point(hand.palm, &Point3::origin())
}

fn scaled(direction: &[f64], s: f64) -> Vec<f64> {
    direction.iter().map(|d| d * s).collect()
}

/// The weight of each generalised coordinate: 1 for translations, the scales otherwise.
fn weights(hand: &Hand, config: &RemovalConfig) -> Vec<f64> {
    let mut w =
        vec![1.0, 1.0, 1.0, config.rotation_scale, config.rotation_scale, config.rotation_scale];
    w.extend(std::iter::repeat_n(config.joint_scale, hand.model.dof()));
    w
}

fn weighted_norm(hand: &Hand, direction: &[f64], config: &RemovalConfig) -> f64 {
    direction.iter().zip(weights(hand, config)).map(|(d, w)| (d * w).powi(2)).sum::<f64>().sqrt()
}

/// Applies a generalised displacement: the hand turns by `d[3..6]` about the palm's origin and
/// moves by `d[0..3]`, joints change by `d[6..]` within their limits.
fn apply(
    hand: &Hand,
    palm: &Point3<f64>,
    state: &(Isometry3<f64>, Vec<f64>),
    d: &[f64],
) -> (Isometry3<f64>, Vec<f64>) {
    let (pose, q) = state;
    let c = pose * palm;
    let rotation = UnitQuaternion::from_scaled_axis(Vector3::new(d[3], d[4], d[5]));
    let motion = Translation3::from(c.coords + Vector3::new(d[0], d[1], d[2]))
        * rotation
        * Translation3::from(-c.coords);
    let q = q
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let (lo, hi) = hand.model.joints[hand.model.dofs[i]].limits;
            (v + d[6 + i]).clamp(lo, hi)
        })
        .collect();
    (motion * pose, q)
}

/// One damped least-squares step that moves every penetrating point out along its direction by
/// its depth plus the overshoot, with the smallest weighted motion, clipped to `max_step`.
fn free_step(
    hand: &Hand,
    palm: &Point3<f64>,
    kinematics: &Kinematics,
    state: &(Isometry3<f64>, Vec<f64>),
    penetrations: &[Penetration],
    config: &RemovalConfig,
) -> Vec<f64> {
    let model = &hand.model;
    let n = 6 + model.dof();
    let w = weights(hand, config);
    let c = state.0 * palm;
    let mut jacobian = vec![Vector3::zeros(); n];
    let mut other = vec![Vector3::zeros(); n];
    let mut rows = DMatrix::zeros(penetrations.len(), n);
    let mut wanted = DVector::zeros(penetrations.len());
    let point_columns = |link: usize, point: &Point3<f64>, out: &mut Vec<Vector3<f64>>| {
        let local = kinematics.link_pose(link).inverse() * point;
        point_jacobian(model, kinematics, link, &local, out);
        // Rotation about the palm's origin rather than the object frame's origin.
        for k in 0..3 {
            let e = Vector3::ith(k, 1.0);
            out[3 + k] -= e.cross(&c.coords);
        }
    };
    for (i, p) in penetrations.iter().enumerate() {
        point_columns(p.link, &p.point, &mut jacobian);
        if let Some((b, point_b)) = p.other {
            point_columns(b, &point_b, &mut other);
            for k in 0..3 {
                // Relative motion: the hand's own pose moves both points alike.
                jacobian[k] = Vector3::zeros();
                jacobian[3 + k] = Vector3::zeros();
            }
            for k in 6..n {
                jacobian[k] -= other[k];
            }
        }
        for k in 0..n {
            rows[(i, k)] = p.direction.dot(&jacobian[k]) / w[k];
        }
        wanted[i] = p.depth + config.overshoot;
    }
    let gram =
        &rows * rows.transpose() + DMatrix::identity(penetrations.len(), penetrations.len()) * 1e-8;
    let Some(solution) = gram.cholesky().map(|c| c.solve(&wanted)) else {
        return vec![0.0; n];
    };
    let mut scaled_step = rows.transpose() * solution;
    let norm = scaled_step.norm();
    if norm > config.max_step {
        scaled_step *= config.max_step / norm;
    }
    (0..n).map(|k| scaled_step[k] / w[k]).collect()
}
