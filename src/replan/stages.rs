//! Algorithm 1: feasibility, pose sampling, sampled realignment and functional selection, for
//! one contact variant; and the naive baseline of the paper's Sec. IV-D.

use crate::profile::{self, Operation, measure};
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::candidate::{Candidate, CandidateContact, Stage, Status};
use super::config::{Pregrasp, ReplanConfig};
use super::reach::{Reach, ReachProblem, optimise_reach};
use super::select::{best_candidate, functional_distance};
use super::target::ReachTarget;
use crate::hand::{
    Hand, HandShapes, Kinematics, ObjectCollider, Push, approach_to_contact, close_fingers,
    deepest_self_penetration, preshape_fingers, remove_collisions,
};
use crate::quality::{Contact, QualityEvaluator, WrenchFrame};

/// What the replanner works on: the hand, its shapes, the target object's collider and the
/// wrench frame of its centre of mass. Shared read-only; one per (hand, target object).
#[derive(Debug, Clone, Copy)]
pub struct Scene<'a> {
    /// The hand.
    pub hand: &'a Hand,
    /// Its collision shapes.
    pub shapes: &'a HandShapes,
    /// The target object.
    pub object: &'a ObjectCollider,
    /// The target object's wrench frame (centre of mass, torque scale).
    pub frame: WrenchFrame,
}

/// The outcome of replanning one variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Replan {
    /// The reach optimisation (absent for the naive method).
    pub reach: Option<Reach>,
    /// Every candidate, in stage order.
    pub candidates: Vec<Candidate>,
    /// The selected candidate (lowest f_g among the valid ones), if any is valid.
    pub best: Option<usize>,
    /// Wall time per stage.
    pub times: StageTimes,
}

/// Wall time of each stage of one variant's replanning (microseconds).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct StageTimes {
    /// The reach optimisation (0 for the naive method).
    pub reach_us: u64,
    /// Collision removal, closing and quality of the optimised (or naive) pose.
    pub feasibility_us: u64,
    /// The h_p pose samples.
    pub sampling_us: u64,
    /// The h_r realignments.
    pub realignment_us: u64,
}

impl StageTimes {
    /// The sum over the stages (microseconds).
    pub fn total_us(&self) -> u64 {
        self.reach_us + self.feasibility_us + self.sampling_us + self.realignment_us
    }
}

/// How candidates are scored: against warped targets (f_g of eq. 9) or, for the naive method,
/// by the distance of the closed joints to the source grasp's.
enum Scoring<'a> {
    Functional(&'a [ReachTarget]),
    Joints(&'a [f64]),
}

/// Replans one contact variant (Algorithm 1): `targets` are its warped contacts, `start` the
/// transformed source hand pose T_w.
pub fn replan(
    scene: &Scene,
    targets: &[ReachTarget],
    start: &Isometry3<f64>,
    config: &ReplanConfig,
) -> Replan {
    let clock = Instant::now();
    let reach = measure(Operation::Reach, || {
        optimise_reach(scene.hand, targets, start, &scene.hand.open, config)
    });
    let reach_us = clock.elapsed().as_micros() as u64;
    let problem = ReachProblem::new(scene.hand, targets, start, config);
    // f_c of any configuration, re-expressed in the problem's variables.
    let f_c_at = |pose: &Isometry3<f64>, q: &[f64]| {
        let mut k = Kinematics::new(&scene.hand.model);
        let mut j = vec![Vector3::zeros(); problem.dimension()];
        let x = variables_of(&problem, start, pose, q, scene.hand);
        problem.cost(&x, None, &mut k, &mut j)
    };
    let skip = config.skip_above_f_c.is_some_and(|bound| reach.cost > bound);
    let mut result = run_stages(
        scene,
        &Scoring::Functional(targets),
        &reach.pose,
        &reach.q,
        config,
        !reach.converged,
        skip,
        &f_c_at,
    );
    result.times.reach_us = reach_us;
    result.reach = Some(reach);
    result
}

/// The naive baseline (paper Sec. IV-D): the transformed source pose `start` with the open hand,
/// the same collision removal, pose sampling and realignment, and selection by the smallest
/// Euclidean distance between a candidate's closed joints and the source grasp's `source_q`.
/// Without an optimisation there are no optimised joints: the hand approaches open and closes
/// from there whatever `config.pregrasp` says.
pub fn replan_naive(
    scene: &Scene,
    start: &Isometry3<f64>,
    source_q: &[f64],
    config: &ReplanConfig,
) -> Replan {
    let no_cost = |_: &Isometry3<f64>, _: &[f64]| f64::NAN;
    let config = ReplanConfig { pregrasp: Pregrasp::Open, ..config.clone() };
    run_stages(
        scene,
        &Scoring::Joints(source_q),
        start,
        &scene.hand.open,
        &config,
        false,
        false,
        &no_cost,
    )
}

/// The variables of `problem` that give `pose` and `q` (the inverse of `ReachProblem::pose`).
fn variables_of(
    problem: &ReachProblem,
    start: &Isometry3<f64>,
    pose: &Isometry3<f64>,
    q: &[f64],
    hand: &Hand,
) -> Vec<f64> {
    let mut kinematics = Kinematics::new(&hand.model);
    kinematics.update(&hand.model, start, &hand.open);
    let c = kinematics.point(hand.palm, &Point3::origin());
    let rotation = pose.rotation * start.rotation.inverse();
    let w = rotation.scaled_axis();
    // pose = Trans(c + v) R Trans(-c) start maps the palm origin start^-1(c) to c + v.
    let moved = pose * (start.inverse() * c);
    let v = moved - c;
    let mut x = vec![v.x, v.y, v.z, w.x, w.y, w.z];
    x.extend_from_slice(q);
    debug_assert!({
        let back = problem.pose(&x);
        (back.translation.vector - pose.translation.vector).norm() < 1e-9
    });
    x
}

/// One variant's candidate maker: what every candidate of the variant shares (the scene, the
/// scoring, the pre-grasp, the workspaces), and the steps one candidate goes through.
struct Evaluator<'s> {
    scene: &'s Scene<'s>,
    scoring: &'s Scoring<'s>,
    config: &'s ReplanConfig,
    optimised_q: &'s [f64],
    pregrasp: &'s [f64],
    f_c_at: &'s dyn Fn(&Isometry3<f64>, &[f64]) -> f64,
    /// The reach optimisation did not converge: an invalid feasibility candidate says so.
    optimiser_failed: bool,
    kinematics: Kinematics,
    quality: QualityEvaluator,
}

impl Evaluator<'_> {
    /// The candidates of one pose: freed of collision with the pre-grasp hand (`push` says
    /// how), then closed where it was freed and, with the approach on, closed again after the
    /// open hand approached to contact (two candidates, the approach one second).
    fn candidates(
        &mut self,
        stage: Stage,
        sample: usize,
        pose: Isometry3<f64>,
        push: Push,
    ) -> Vec<Candidate> {
        let clock = Instant::now();
        let (scene, config) = (self.scene, self.config);
        let f_c = (self.f_c_at)(&pose, self.optimised_q);
        // The hand must reach the pose in its pre-grasp (open) configuration without collision;
        // the fingers then close from there (paper Sec. III-A, "feasibility of the hand motion").
        let removal = measure(Operation::Removal, || {
            remove_collisions(
                scene.hand,
                scene.shapes,
                scene.object,
                &pose,
                self.pregrasp,
                &push,
                &config.removal,
                &mut self.kinematics,
            )
        });
        let mut unclosed = Candidate::unclosed(
            stage,
            sample,
            removal.pose,
            removal.q.clone(),
            f64::INFINITY,
            Status::CollisionUnresolved,
        );
        unclosed.f_c = f_c;
        unclosed.removal_translation = removal.translation;
        unclosed.removal_rotation = removal.rotation;
        let mut found = Vec::with_capacity(2);
        let removal_us = clock.elapsed().as_micros() as u64;
        if !removal.resolved {
            unclosed.time_us = removal_us;
            found.push(unclosed.clone());
            if config.approach.is_some() {
                found.push(Candidate { time_us: 0, ..unclosed.approached(true) });
            }
        } else {
            let clock = Instant::now();
            found.push(self.close(unclosed.clone(), &removal.pose, &removal.q));
            found[0].time_us = removal_us + clock.elapsed().as_micros() as u64;
            if let Some(approach_config) = &config.approach {
                let clock = Instant::now();
                let approach = measure(Operation::Approach, || {
                    approach_to_contact(
                        scene.hand,
                        scene.shapes,
                        scene.object,
                        &removal.pose,
                        &removal.q,
                        approach_config,
                        &mut self.kinematics,
                    )
                });
                let twin = unclosed.approached(true);
                let moved = approach.distance >= approach_config.contact_distance;
                let mut candidate = match approach.touched {
                    Some(_) if moved => {
                        let mut closed = self.close(twin, &approach.pose, &removal.q);
                        closed.approach_distance = Some(approach.distance);
                        closed
                    }
                    _ => Candidate { status: Status::NoApproach, ..twin },
                };
                candidate.time_us = clock.elapsed().as_micros() as u64;
                found.push(candidate);
            }
        }
        for candidate in &mut found {
            if stage == Stage::Feasibility
                && self.optimiser_failed
                && candidate.status != Status::Ok
            {
                candidate.status = Status::OptimiserFailed;
            }
            profile::count(Operation::Candidate);
        }
        found
    }

    /// `candidate` closed at `pose` from the pre-grasp joints `q` (preshaped first where the
    /// config says so): its contacts, quality, score and status.
    fn close(&mut self, mut candidate: Candidate, pose: &Isometry3<f64>, q: &[f64]) -> Candidate {
        let (scene, config) = (self.scene, self.config);
        let hand = scene.hand;
        let preshaped;
        let start = match config.pregrasp {
            Pregrasp::Preshaped => {
                preshaped = measure(Operation::Preshape, || {
                    preshape_fingers(
                        hand,
                        scene.shapes,
                        scene.object,
                        pose,
                        q,
                        self.optimised_q,
                        &config.closing,
                        &mut self.kinematics,
                    )
                });
                &preshaped
            }
            Pregrasp::Open | Pregrasp::Optimised => q,
        };
        let closing = measure(Operation::Closing, || {
            close_fingers(
                hand,
                scene.shapes,
                scene.object,
                pose,
                start,
                &config.closing,
                &mut self.kinematics,
            )
        });
        let contacts: Vec<Contact> =
            closing.contacts.iter().map(|c| Contact::new(c.point, c.normal.into_inner())).collect();
        let quality = measure(Operation::Quality, || self.quality.evaluate(&contacts));
        self.kinematics.update(&hand.model, pose, &closing.q);
        candidate.f_g = match self.scoring {
            Scoring::Functional(targets) => functional_distance(
                hand,
                &self.kinematics,
                targets,
                &closing.contacts,
                config.selection,
            ),
            Scoring::Joints(source) => {
                closing.q.iter().zip(*source).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt()
            }
        };
        candidate.pose = *pose;
        candidate.fc = quality.fc;
        candidate.epsilon = quality.epsilon;
        candidate.volume = quality.volume;
        // The final configuration is checked against itself: closing stops at the hand, so
        // only a start that already overlapped can leave two links deeper in each other than
        // the removal's tolerance, and such a hand is no grasp whatever its contacts.
        let self_depth = deepest_self_penetration(scene.shapes, &self.kinematics)
            .map_or(0.0, |p| p.depth.max(0.0));
        candidate.self_penetration = Some(self_depth);
        candidate.status = if self_depth > config.removal.tolerance {
            Status::SelfCollision
        } else if quality.fc {
            Status::Ok
        } else {
            Status::NotFc
        };
        candidate.q = closing.q;
        candidate.contacts = closing.contacts.iter().map(CandidateContact::from).collect();
        candidate
    }
}

/// The score (f_g) of the selection's best valid candidate among `found`; infinite where none
/// is valid.
fn best_valid_score(found: &[Candidate]) -> f64 {
    best_candidate(found).map_or(f64::INFINITY, |i| found[i].f_g)
}

/// The skipped candidates of one pose (two with the approach on).
fn skipped_pose(
    config: &ReplanConfig,
    stage: Stage,
    sample: usize,
    pose: &Isometry3<f64>,
    q: &[f64],
) -> Vec<Candidate> {
    let one = skipped(stage, sample, pose, q);
    match config.approach {
        Some(_) => vec![one.clone(), one.approached(true)],
        None => vec![one],
    }
}

#[allow(clippy::too_many_arguments)]
fn run_stages(
    scene: &Scene,
    scoring: &Scoring,
    optimised_pose: &Isometry3<f64>,
    optimised_q: &[f64],
    config: &ReplanConfig,
    optimiser_failed: bool,
    skip_local: bool,
    f_c_at: &dyn Fn(&Isometry3<f64>, &[f64]) -> f64,
) -> Replan {
    let hand = scene.hand;
    let mut kinematics = Kinematics::new(&hand.model);
    let palm = {
        kinematics.update(&hand.model, &Isometry3::identity(), &hand.open);
        kinematics.point(hand.palm, &Point3::origin())
    };
    let pregrasp = match config.pregrasp {
        Pregrasp::Open | Pregrasp::Preshaped => &hand.open[..],
        Pregrasp::Optimised => optimised_q,
    };
    let mut evaluator = Evaluator {
        scene,
        scoring,
        config,
        optimised_q,
        pregrasp,
        f_c_at,
        optimiser_failed,
        kinematics,
        quality: QualityEvaluator::new(scene.frame, config.quality),
    };
    let mut candidates = Vec::new();
    let mut times = StageTimes::default();
    let stop = |found: &[Candidate]| {
        config
            .stop_below_f_g
            .is_some_and(|bound| found.iter().any(|c| c.status == Status::Ok && c.f_g <= bound))
    };

    // Steps 1-5: the optimised configuration.
    let clock = Instant::now();
    let first = evaluator.candidates(Stage::Feasibility, 0, *optimised_pose, Push::Free);
    let mut done = stop(&first);
    candidates.extend(first);
    times.feasibility_us = clock.elapsed().as_micros() as u64;

    // Steps 6-10: pose sampling around the optimised pose (about the palm's origin); only the
    // samples nearest the warped contacts by f_c are closed (`ReplanConfig::sample_share`).
    let clock = Instant::now();
    let centre = optimised_pose * palm;
    let poses: Vec<Isometry3<f64>> = (0..config.pose_samples)
        .map(|sample| {
            let mut rng = candidate_rng(config.seed, Stage::Sampling, sample);
            let offset = Vector3::from_fn(|_, _| gaussian(&mut rng)) * config.position_sigma;
            let turn = sample_rotation_within(&mut rng, config.max_angle);
            Translation3::from(centre.coords + offset)
                * turn
                * Translation3::from(-centre.coords)
                * optimised_pose
        })
        .collect();
    // Per sample, its f_c where `sample_share` leaves it out (measured once, for the ranking
    // and the skipped row); `None` where it is closed.
    let left_out: Vec<Option<f64>> = match scoring {
        Scoring::Functional(_) if config.sample_share < 1.0 && !(done || skip_local) => {
            let costs: Vec<f64> = poses.iter().map(|pose| f_c_at(pose, optimised_q)).collect();
            let closed = nearest_samples(&costs, config.sample_share);
            costs.into_iter().zip(closed).map(|(f_c, closed)| (!closed).then_some(f_c)).collect()
        }
        _ => vec![None; poses.len()],
    };
    // The patience: evaluated samples since the best valid score last fell.
    let mut best = best_valid_score(&candidates);
    let mut since_better = 0;
    for (sample, pose) in poses.into_iter().enumerate() {
        if done || skip_local {
            candidates.extend(skipped_pose(
                config,
                Stage::Sampling,
                sample,
                optimised_pose,
                optimised_q,
            ));
            continue;
        }
        if let Some(f_c) = left_out[sample] {
            let rows = skipped_pose(config, Stage::Sampling, sample, &pose, optimised_q);
            candidates.extend(rows.into_iter().map(|row| Candidate { f_c, ..row }));
            continue;
        }
        if config.sample_patience.is_some_and(|patience| since_better >= patience) {
            candidates.extend(skipped_pose(config, Stage::Sampling, sample, &pose, optimised_q));
            continue;
        }
        let found = evaluator.candidates(Stage::Sampling, sample, pose, Push::Free);
        done |= stop(&found);
        let score = best_valid_score(&found);
        if score < best {
            (best, since_better) = (score, 0);
        } else {
            since_better += 1;
        }
        candidates.extend(found);
    }
    times.sampling_us = clock.elapsed().as_micros() as u64;

    // Steps 11-14: realignment, pushing out along rotations about the palm's axes.
    let clock = Instant::now();
    let axes = realignment_axes();
    for sample in 0..config.realignments {
        if done || skip_local {
            candidates.extend(skipped_pose(
                config,
                Stage::Realignment,
                sample,
                optimised_pose,
                optimised_q,
            ));
            continue;
        }
        let axis = optimised_pose.rotation * axes[sample % axes.len()];
        let mut direction = vec![0.0; 6 + hand.model.dof()];
        direction[3..6].copy_from_slice(axis.as_slice());
        let found = evaluator.candidates(
            Stage::Realignment,
            sample,
            *optimised_pose,
            Push::Along(direction),
        );
        done |= stop(&found);
        candidates.extend(found);
    }
    times.realignment_us = clock.elapsed().as_micros() as u64;

    let best = best_candidate(&candidates);
    Replan { reach: None, candidates, best, times }
}

/// Which of the samples whose f_c are `costs` are closed: the `ceil(share * n)` lowest (ties by
/// index, a non-finite f_c last), every one for a share of 1 or more.
fn nearest_samples(costs: &[f64], share: f64) -> Vec<bool> {
    let keep = (share * costs.len() as f64).ceil() as usize;
    if keep >= costs.len() {
        return vec![true; costs.len()];
    }
    let key = |i: usize| if costs[i].is_finite() { costs[i] } else { f64::INFINITY };
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
    let mut closed = vec![false; costs.len()];
    for &i in &order[..keep] {
        closed[i] = true;
    }
    closed
}

/// The realignments' rotation axes (hand frame), in the order of `ReplanConfig::realignments`.
fn realignment_axes() -> [Vector3<f64>; 9] {
    [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
        (Vector3::x() + Vector3::y()).normalize(),
        (Vector3::x() + Vector3::z()).normalize(),
        (Vector3::y() + Vector3::z()).normalize(),
    ]
}

fn skipped(stage: Stage, sample: usize, pose: &Isometry3<f64>, q: &[f64]) -> Candidate {
    Candidate::unclosed(stage, sample, *pose, q.to_vec(), f64::INFINITY, Status::Skipped)
}

/// The random stream of one candidate, from the seed and the candidate's identity only.
fn candidate_rng(seed: u64, stage: Stage, sample: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(((stage as u64) << 32) | sample as u64);
    rng
}

/// A standard normal variate (Box-Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// A uniformly random rotation (Shoemake's method, the paper's ref. \[21\]) kept only if it turns by
/// at most `max_angle` (rad): uniform over that cap of SO(3).
pub fn sample_rotation_within(rng: &mut ChaCha8Rng, max_angle: f64) -> UnitQuaternion<f64> {
    loop {
        let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let (t2, t3) = (std::f64::consts::TAU * u2, std::f64::consts::TAU * u3);
        let q = nalgebra::Quaternion::new(b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin());
        let rotation = UnitQuaternion::new_normalize(q);
        if rotation.angle() <= max_angle {
            return rotation;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_samples_are_the_lowest_costs_ties_by_index_and_non_finite_last() {
        let costs = [3.0, f64::NAN, 1.0, 2.0, 1.0, f64::INFINITY];
        let closed = |share| nearest_samples(&costs, share);
        assert_eq!(closed(0.3), [false, false, true, false, true, false], "ceil(1.8) = 2");
        assert_eq!(closed(0.5), [false, false, true, true, true, false]);
        assert_eq!(closed(0.8), [true, true, true, true, true, false], "NaN before inf by index");
        assert_eq!(closed(1.0), [true; 6]);
    }
}
