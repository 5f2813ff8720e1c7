//! A warped contact: a source contact with its alternatives on the target, each a minimiser of
//! eq. 4 under one or more alphas. What the search produces and the variants combine.

use nalgebra::{Point3, UnitVector3};
use serde::Serialize;

/// One minimiser of eq. 4 for a contact: where the contact goes on the target and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Alternative {
    /// Index of the chosen target surflet.
    pub target_index: usize,
    /// The warped contact point on the target (m, target object frame).
    pub point: Point3<f64>,
    /// The target's outward normal there.
    pub normal: UnitVector3<f64>,
    /// The turn phi about the target normal (rad).
    pub turn: f64,
    /// |p - A(c)| (m).
    pub position_distance: f64,
    /// The angle of the rotation beyond the alignment (rad).
    pub angle: f64,
    /// Delta of eq. 5 (m).
    pub shape_distance: f64,
    /// The alphas (1/m) whose minimiser this is.
    pub alphas: Vec<f64>,
    /// D of eq. 4 under the first of those alphas.
    pub distance: f64,
}

/// A source contact with its alternatives on the target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarpedContact {
    /// Index of the source contact in the input.
    pub source_index: usize,
    /// The source contact's hand link.
    pub link: Option<String>,
    /// The source contact's weight kappa.
    pub weight: f64,
    /// The source contact moved by the alignment, A(c) (target frame, m).
    pub aligned_point: Point3<f64>,
    /// Its alternatives, in the order of the alphas that found them.
    pub alternatives: Vec<Alternative>,
}
