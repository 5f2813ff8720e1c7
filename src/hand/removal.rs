//! Collision removal (Algorithm 1, steps 2, 8 and 12): from a configuration where the hand
//! penetrates the object or itself, a nearby one where it does not. Like the paper's physics
//! push-out, each iteration moves the hand pose and the joints along the penetration normals,
//! here by a damped least-squares Jacobian-transpose step on parry's contacts; or, given a
//! preferred motion, it moves along that motion only, as far as needed. [`RemovalConfig::fast`]
//! trades exact rows for speed: its steps measure the fingers' penetrations by the object's
//! interpolated signed distance ([`Exactness::Interpolated`]; the end is still confirmed by
//! exact queries, so `resolved` stays exact). With `stall_iterations` set, a free push that
//! stalls gives up early and slides.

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
    /// The free push also stops (and slides) after this many iterations in a row that brought
    /// the deepest penetration no lower than `1 - stall_gain` times its depth at the last such
    /// gain (at the start, the first):
    /// a push that has stalled rarely gets out later (on `datasets/generate.toml`, 24 % of the
    /// pushes ran all 30 iterations, 61 % of all iterations, their depths flat at millimetres).
    /// Default 0: never stops early (6 was measured; README, Development).
    pub stall_iterations: usize,
    /// The share (in 0..1) by which a step must lower the depth to count as a gain; see
    /// `stall_iterations`. Default 0.05.
    pub stall_gain: f64,
    /// How the steps of a push measure the penetrations before the exact measure confirms
    /// their end: [`Exactness::Sampled`] (default) or [`Exactness::Interpolated`]
    /// ([`fast`](Self::fast)).
    pub steps: Exactness,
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
            stall_iterations: 0,
            stall_gain: 0.05,
            steps: Exactness::Sampled,
            max_travel: 0.15,
            self_collision: true,
        }
    }
}

impl RemovalConfig {
    /// The fast removal (`removal = "fast"` in a manifest): the default with interpolated
    /// steps. Its rows are not the default's; see the README (Development) for what it gains and
    /// costs. (The stall rule is not part of it: measured alone and with the interpolation, it
    /// cost holding grasps on the development set.)
    pub fn fast() -> Self {
        Self { steps: Exactness::Interpolated, ..Self::default() }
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
    /// The least-squares iterations alone (each measures every penetration, the dear part).
    pub steps: usize,
}

/// Pushes the hand at `pose` with joints `q` out of the object and out of itself. A
/// configuration that is already free comes back unchanged with `iterations == 0`.
///
/// A free push takes damped least-squares steps and, where they get stuck, slides out along a
/// straight line (the summed penetration normals, else away from the object's centre); a
/// directed push only slides, along its direction.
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
    let mut remover = Remover {
        hand,
        shapes,
        object,
        config,
        palm: palm_origin(hand),
        kinematics,
        state: start.clone(),
        penetrations: Vec::new(),
        depth: 0.0,
        iterations: 0,
        steps: 0,
    };
    remover.measure(config.steps);
    let directions = match push {
        Push::Free => remover.push_free(),
        Push::Along(direction) => vec![direction.clone()],
    };
    // A free push that got stuck slides with the joints it started from (its own joint changes
    // may have made the hand self-collide); a directed push starts where it was asked to.
    let from = (remover.state.0, start.1.clone());
    let reach = remover.reach(&from);
    for (attempt, direction) in directions.iter().enumerate() {
        if remover.depth <= config.tolerance {
            break;
        }
        // The last resort may travel until the whole hand is out of the object's bounding ball.
        let travel = if attempt > 0 {
            let palm = from.0 * remover.palm;
            config.max_travel + object.radius() + (object.centre() - palm).norm() + reach
        } else {
            config.max_travel
        };
        if let Some(out) = remover.slide(&from, direction, travel) {
            remover.iterations += 1;
            remover.state = apply(hand, &remover.palm, &from, &scaled(direction, out));
            remover.measure(Exactness::Exact);
        }
    }
    remover.removal(&start)
}

/// Whether a free push has stalled: how many iterations since it last brought the deepest
/// penetration clearly below its depth at the gain before.
struct Stall {
    /// The depth at the last clear gain (m).
    lowest: f64,
    since: usize,
}

impl Stall {
    fn new(depth: f64) -> Self {
        Self { lowest: depth, since: 0 }
    }

    /// Takes the depth an iteration reached; true once `config.stall_iterations` in a row did
    /// not bring it below `1 - stall_gain` times the depth at the last gain (never with
    /// `stall_iterations == 0`).
    fn stalled(&mut self, depth: f64, config: &RemovalConfig) -> bool {
        if depth < self.lowest * (1.0 - config.stall_gain) {
            *self = Self::new(depth);
            return false;
        }
        self.since += 1;
        config.stall_iterations > 0 && self.since >= config.stall_iterations
    }
}

/// A hand pose and its joints.
type State = (Isometry3<f64>, Vec<f64>);

/// One collision removal under way: what it pushes out of what, and where it stands.
struct Remover<'a> {
    hand: &'a Hand,
    shapes: &'a HandShapes,
    object: &'a ObjectCollider,
    config: &'a RemovalConfig,
    /// The palm's origin in the hand frame.
    palm: Point3<f64>,
    kinematics: &'a mut Kinematics,
    /// The configuration reached.
    state: State,
    /// Its penetrations, as last measured.
    penetrations: Vec<Penetration>,
    /// The deepest of them.
    depth: f64,
    /// Least-squares iterations plus configurations tried along a direction.
    iterations: usize,
    /// The least-squares iterations alone.
    steps: usize,
}

impl Remover<'_> {
    /// Measures the penetrations of the state reached (of the hand into the object and, where
    /// the config asks, into itself) and their deepest, by `exactness`.
    fn measure(&mut self, exactness: Exactness) {
        let (k, out, config) = (&mut *self.kinematics, &mut self.penetrations, self.config);
        k.update(&self.hand.model, &self.state.0, &self.state.1);
        out.clear();
        object_penetrations(self.shapes, k, self.object, config.tolerance, exactness, out);
        if config.self_collision {
            self_penetrations(self.shapes, k, config.tolerance, out);
        }
        self.depth = out.iter().map(|p| p.depth).fold(0.0, f64::max);
    }

    /// The free push: least-squares steps until the state is free by the exact measure (the
    /// fast one first, then confirmed), the iterations run out or the push stalls. Returns the
    /// directions to slide along should it be stuck.
    fn push_free(&mut self) -> Vec<Vec<f64>> {
        let config = self.config;
        let mut exactness = config.steps;
        let mut stall = Stall::new(self.depth);
        while self.iterations < config.max_iterations {
            if self.depth <= config.tolerance {
                // Free by the fast measure: confirm with the exact one, else go on with it.
                if exactness == Exactness::Exact {
                    break;
                }
                exactness = Exactness::Exact;
                self.measure(exactness);
                stall = Stall::new(self.depth);
                continue;
            }
            self.iterations += 1;
            self.steps += 1;
            let step = free_step(
                self.hand,
                &self.palm,
                self.kinematics,
                &self.state,
                &self.penetrations,
                config,
            );
            self.state = apply(self.hand, &self.palm, &self.state, &step);
            self.measure(exactness);
            if self.depth > config.tolerance && stall.stalled(self.depth, config) {
                break;
            }
        }
        if exactness != Exactness::Exact {
            self.measure(Exactness::Exact);
        }
        // Stuck (pushes from opposite sides cancel, or the nearest surface flips from side to
        // side inside a thin part): slide out along the summed penetration normals, else
        // straight away from the object's centre, which always ends outside.
        let sum: Vector3<f64> =
            self.penetrations.iter().map(|p| p.direction.into_inner() * p.depth).sum();
        let away = self.state.0 * self.palm - self.object.centre();
        [sum, away]
            .iter()
            .filter_map(|d| d.try_normalize(1e-12))
            .map(|d| {
                let mut along = vec![0.0; 6 + self.hand.model.dof()];
                along[..3].copy_from_slice(d.as_slice());
                along
            })
            .collect()
    }

    /// How far the hand's shapes reach from the palm's origin at `from` (m).
    fn reach(&mut self, from: &State) -> f64 {
        self.kinematics.update(&self.hand.model, &from.0, &from.1);
        let k = &*self.kinematics;
        self.shapes
            .shapes
            .iter()
            .map(|s| (k.link_pose(s.link) * s.centre - from.0 * self.palm).norm() + s.radius)
            .fold(0.0, f64::max)
    }

    /// The first free configuration along `direction` from `from`, as its multiple of the
    /// direction, within a weighted `travel`: marching out in 2 mm steps and bisecting back to
    /// the first free one by the fast measure, confirmed with the exact one (marching on with
    /// it where the fast one was wrong). `None` where none is free within the travel.
    fn slide(&mut self, from: &State, direction: &[f64], travel: f64) -> Option<f64> {
        let norm = weighted_norm(self.hand, direction, self.config);
        // Only whether a trial collides matters until the last: stop at its first penetration.
        let mut hint = 0;
        let unit = if norm > 0.0 { 0.002 / norm } else { 0.0 };
        let mut inside = 0.0;
        let mut s = 0.0;
        let mut exactness = self.config.steps;
        while unit > 0.0 && s * norm < travel {
            s += unit;
            if self.collides_at(from, direction, s, exactness, &mut hint) {
                inside = s;
                continue;
            }
            if exactness != Exactness::Exact {
                for _ in 0..8 {
                    let mid = 0.5 * (inside + s);
                    if self.collides_at(from, direction, mid, exactness, &mut hint) {
                        inside = mid;
                    } else {
                        s = mid;
                    }
                }
                if !self.collides_at(from, direction, s, Exactness::Exact, &mut hint) {
                    return Some(s);
                }
                exactness = Exactness::Exact;
                inside = s;
                continue;
            }
            return Some(s);
        }
        None
    }

    /// Whether the configuration `s` times `direction` from `from` collides (counted as an
    /// iteration); `hint` is the shape that collided last, tried first.
    fn collides_at(
        &mut self,
        from: &State,
        direction: &[f64],
        s: f64,
        exactness: Exactness,
        hint: &mut usize,
    ) -> bool {
        self.iterations += 1;
        let trial = apply(self.hand, &self.palm, from, &scaled(direction, s));
        let (k, config) = (&mut *self.kinematics, self.config);
        k.update(&self.hand.model, &trial.0, &trial.1);
        collides(
            self.shapes,
            k,
            self.object,
            config.tolerance,
            exactness,
            config.self_collision,
            hint,
        )
    }

    /// The result, measured from `start`.
    fn removal(self, start: &State) -> Removal {
        let centre = |p: &Isometry3<f64>| p * self.palm;
        let (pose, q) = self.state;
        Removal {
            translation: (centre(&pose) - centre(&start.0)).norm(),
            rotation: pose.rotation.angle_to(&start.0.rotation),
            joints: q.iter().zip(&start.1).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
            resolved: self.depth <= self.config.tolerance,
            depth: self.depth,
            pose,
            q,
            iterations: self.iterations,
            steps: self.steps,
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn config(stall_iterations: usize) -> RemovalConfig {
        RemovalConfig { stall_iterations, stall_gain: 0.05, ..RemovalConfig::default() }
    }

    /// How many iterations (reaching `depths`, from a start of 10 mm) the stall rule takes
    /// before it says the push has stalled; `None` when it never does.
    fn stalls_after(depths: &[f64], config: &RemovalConfig) -> Option<usize> {
        let mut stall = Stall::new(0.01);
        depths.iter().position(|&d| stall.stalled(d, config)).map(|i| i + 1)
    }

    #[test]
    fn a_push_stalls_after_the_set_number_of_iterations_without_a_clear_gain() {
        let six = config(6);
        // Flat at 10 mm: the sixth iteration without a gain is the last.
        assert_eq!(stalls_after(&[0.01; 20], &six), Some(6));
        // 0.5 % lower each time adds up to no clear gain within six iterations; 1 % adds up to
        // one (5.9 %) at every sixth, and 6 % is one every time.
        let slow: Vec<f64> = (1..=20).map(|i| 0.01 * 0.995f64.powi(i)).collect();
        let steady: Vec<f64> = (1..=40).map(|i| 0.01 * 0.99f64.powi(i)).collect();
        let fast: Vec<f64> = (1..=20).map(|i| 0.01 * 0.94f64.powi(i)).collect();
        assert_eq!(stalls_after(&steady, &six), None);
        assert_eq!(stalls_after(&slow, &six), Some(6));
        assert_eq!(stalls_after(&fast, &six), None);
        // A gain resets the count; a deeper detour does not.
        let mut mixed = vec![0.02, 0.015, 0.01, 0.0099, 0.009];
        mixed.extend([0.009; 10]);
        assert_eq!(stalls_after(&mixed, &six), Some(5 + 6));
        // 0 never stalls.
        assert_eq!(stalls_after(&[0.01; 100], &config(0)), None);
    }
}
