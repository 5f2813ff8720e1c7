//! The reach optimisation of Algorithm 1, step 1: minimise f_c (eq. 7) over the hand pose and
//! the joints with SLSQP from NLopt and analytic gradients. The only module that uses nlopt.
//!
//! Variables: a translation `v` (m) and a rotation vector `w` (rad) of the hand about its
//! initial palm origin `c` (object frame), then the actuated joints. The pose is
//! `T(v, w) = Trans(c + v) * exp(w) * Trans(-c) * T_w`, a minimal local parameterisation that is
//! the identity at the initial guess.
//!
//! Units: `l_i` is measured in `ReplanConfig::length_unit` (default cm; see there).
//!
//! Sign convention: `l_i = r_i - p_i`, from the target point to the reference point. With the
//! object's outward normal `n_p`, the direction term `1 - n_p . l / |l|` of eq. 7 vanishes when
//! the reference point sits outside the surface right above its target, which is what the
//! paper's Fig. 3b shows.

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use nlopt::{Algorithm, Nlopt, Target};
use serde::Serialize;

use super::config::ReplanConfig;
use super::target::ReachTarget;
use crate::hand::{Hand, Kinematics, point_jacobian};

/// The outcome of the reach optimisation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reach {
    /// The optimised hand pose T_i (hand frame to object frame).
    pub pose: Isometry3<f64>,
    /// The optimised joints Q_i.
    pub q: Vec<f64>,
    /// f_c at the initial guess.
    pub initial_cost: f64,
    /// f_c at the result.
    pub cost: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// NLopt's stop reason, or its failure.
    pub outcome: String,
    /// Whether NLopt reported success (a result is returned either way: the best point seen).
    pub converged: bool,
}

/// Evaluates f_c and, if asked, its gradient for the variables `x` (see the module docs).
pub struct ReachProblem<'a> {
    hand: &'a Hand,
    targets: &'a [ReachTarget],
    start: Isometry3<f64>,
    centre: Point3<f64>,
    rho: f64,
    epsilon: f64,
    unit: f64,
}

impl<'a> ReachProblem<'a> {
    /// The problem of pulling `hand`'s reference points to `targets` from the pose `start`.
    pub fn new(
        hand: &'a Hand,
        targets: &'a [ReachTarget],
        start: &Isometry3<f64>,
        config: &ReplanConfig,
    ) -> Self {
        let mut kinematics = Kinematics::new(&hand.model);
        kinematics.update(&hand.model, start, &hand.open);
        let centre = kinematics.point(hand.palm, &Point3::origin());
        Self {
            hand,
            targets,
            start: *start,
            centre,
            rho: config.rho,
            epsilon: config.direction_epsilon / config.length_unit,
            unit: config.length_unit,
        }
    }

    /// Number of variables: 6 + the hand's DOF.
    pub fn dimension(&self) -> usize {
        6 + self.hand.model.dof()
    }

    /// The hand pose for the variables `x`.
    pub fn pose(&self, x: &[f64]) -> Isometry3<f64> {
        let c = self.centre.coords;
        Translation3::from(c + Vector3::new(x[0], x[1], x[2]))
            * UnitQuaternion::from_scaled_axis(Vector3::new(x[3], x[4], x[5]))
            * Translation3::from(-c)
            * self.start
    }

    /// The variables of the initial guess: no motion, joints `q`.
    pub fn initial(&self, q: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; 6];
        x.extend_from_slice(q);
        x
    }

    /// f_c at `x`; with `gradient`, also its gradient (same length as `x`).
    pub fn cost(
        &self,
        x: &[f64],
        gradient: Option<&mut [f64]>,
        kinematics: &mut Kinematics,
        jacobian: &mut [Vector3<f64>],
    ) -> f64 {
        let model = &self.hand.model;
        let pose = self.pose(x);
        kinematics.update(model, &pose, &x[6..]);
        let w = Vector3::new(x[3], x[4], x[5]);
        let left = left_jacobian(&w);
        let moved_centre = self.centre + Vector3::new(x[0], x[1], x[2]);
        let mut total = 0.0;
        let mut grad = gradient;
        if let Some(g) = grad.as_deref_mut() {
            g.fill(0.0);
        }
        for t in self.targets {
            let r = &self.hand.reference_points[t.reference_point];
            let position = kinematics.point(r.link, &r.point);
            let l = (position - t.point) / self.unit;
            let s = (l.norm_squared() + self.epsilon * self.epsilon).sqrt();
            let along = t.normal.dot(&l);
            total += t.weight * l.norm_squared() + self.rho * (1.0 - along / s);
            let Some(g) = grad.as_deref_mut() else { continue };
            point_jacobian(model, kinematics, r.link, &r.point, jacobian);
            // d f / d r: the distance term and the smoothed direction term.
            let d_r = (l * (2.0 * t.weight)
                + (-t.normal.into_inner() / s + l * (along / (s * s * s))) * self.rho)
                / self.unit;
            // Translation v moves r one to one; rotation w turns r - (c + v) about c + v.
            let arm = position - moved_centre;
            let d_w = -skew(&arm) * left;
            for k in 0..3 {
                g[k] += d_r[k];
                g[3 + k] += d_r.dot(&d_w.column(k));
            }
            for (i, column) in jacobian[6..].iter().enumerate() {
                g[6 + i] += d_r.dot(column);
            }
        }
        total
    }
}

/// Minimises f_c from (`start`, `q`) within the joint limits and the configured pose bounds.
pub fn optimise_reach(
    hand: &Hand,
    targets: &[ReachTarget],
    start: &Isometry3<f64>,
    q: &[f64],
    config: &ReplanConfig,
) -> Reach {
    let problem = ReachProblem::new(hand, targets, start, config);
    let model = &hand.model;
    let n = problem.dimension();
    let mut x = problem.initial(q);
    let workspace = (Kinematics::new(model), vec![Vector3::zeros(); n], 0usize);
    let initial_cost = {
        let (mut k, mut j) = (Kinematics::new(model), vec![Vector3::zeros(); n]);
        problem.cost(&x, None, &mut k, &mut j)
    };
    let objective = |x: &[f64],
                     gradient: Option<&mut [f64]>,
                     ws: &mut (Kinematics, Vec<Vector3<f64>>, usize)| {
        ws.2 += 1;
        problem.cost(x, gradient, &mut ws.0, &mut ws.1)
    };
    let mut optimiser = Nlopt::new(Algorithm::Slsqp, n, objective, Target::Minimize, workspace);
    let reach = &config.reach;
    let (t, r) = (reach.max_translation, reach.max_rotation);
    let mut lower = vec![-t, -t, -t, -r, -r, -r];
    let mut upper = vec![t, t, t, r, r, r];
    for &j in &model.dofs {
        let (lo, hi) = model.joints[j].limits;
        lower.push(lo.max(-1e3));
        upper.push(hi.min(1e3));
    }
    // Settings NLopt rejects only for invalid values, which the config's ranges exclude.
    let _ = optimiser.set_lower_bounds(&lower);
    let _ = optimiser.set_upper_bounds(&upper);
    let _ = optimiser.set_maxeval(reach.max_evaluations);
    let _ = optimiser.set_ftol_rel(reach.f_tolerance);
    let _ = optimiser.set_xtol_rel(reach.x_tolerance);
    for (v, (lo, hi)) in x.iter_mut().zip(lower.iter().zip(&upper)) {
        *v = v.clamp(*lo, *hi);
    }
    let (outcome, converged, cost) = match optimiser.optimize(&mut x) {
        Ok((state, cost)) => (format!("{state:?}"), true, cost),
        Err((state, cost)) => (format!("{state:?}"), false, cost),
    };
    let evaluations = optimiser.recover_user_data().2;
    // NLopt leaves the best point seen in x.
    let pose = problem.pose(&x);
    let (mut k, mut j) = (Kinematics::new(model), vec![Vector3::zeros(); n]);
    let final_cost = if cost.is_finite() { problem.cost(&x, None, &mut k, &mut j) } else { cost };
    Reach {
        pose,
        q: x[6..].to_vec(),
        initial_cost,
        cost: final_cost,
        evaluations,
        outcome,
        converged,
    }
}

/// The cross-product matrix of `v`.
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The left Jacobian of SO(3) at `w`: `d exp(w) = [J_l(w) dw]x exp(w)`.
fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let k = skew(w);
    if theta < 1e-6 {
        return Matrix3::identity() + k * 0.5;
    }
    let t2 = theta * theta;
    Matrix3::identity()
        + k * ((1.0 - theta.cos()) / t2)
        + k * k * ((theta - theta.sin()) / (t2 * theta))
}
