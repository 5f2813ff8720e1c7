//! Settings of the physics validation, with the values the anchors' tests use where they apply.

use serde::Serialize;

/// Settings of [`validate_grasp`](super::validate_grasp).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValidateConfig {
    /// The object's density (kg/m^3); its mass is this times its volume. Default 500 (a
    /// hollow plastic tool or a wooden handle: 0.2 to 0.6 kg for the default dataset).
    pub density: f64,
    /// Coulomb friction between hand and object. Default 0.5 (the quality model's mu).
    pub friction: f64,
    /// How far (rad) every finger joint that closes is driven past the grasp's closed
    /// configuration, along its closing direction, to squeeze the object. Default 0.05.
    pub squeeze: f64,
    /// The constant acceleration applied to the object in each of the six axis directions of
    /// the hand frame (m/s^2). Default 9.81 (gravity).
    pub acceleration: f64,
    /// The simulation step (s). Default 1/60, with `substeps` solver substeps (collision
    /// detection runs once per step, the solver per substep).
    pub dt: f64,
    /// Solver substeps per step. Default 8 (substeps of 2 ms).
    pub substeps: usize,
    /// Time to drive the fingers into the squeeze, without load (s); the six loads start from
    /// the squeezed state. Default 0.1.
    pub squeeze_time: f64,
    /// Time the acceleration acts (s). Default 0.3 (an object that is not held falls 44 cm).
    pub load_time: f64,
    /// The largest displacement of the object's centre of mass relative to the hand for a pass
    /// (m). Default 0.02.
    pub max_displacement: f64,
    /// The largest rotation of the object relative to the hand for a pass (rad). Default 15
    /// degrees.
    pub max_rotation: f64,
    /// Voxel resolution of the object's convex decomposition (V-HACD). Default 32.
    pub decomposition_resolution: u32,
    /// The most convex pieces of the decomposition. Default 16.
    pub max_convex_hulls: u32,
}

impl Default for ValidateConfig {
    fn default() -> Self {
        Self {
            density: 500.0,
            friction: 0.5,
            squeeze: 0.05,
            acceleration: 9.81,
            dt: 1.0 / 60.0,
            substeps: 8,
            squeeze_time: 0.1,
            load_time: 0.3,
            max_displacement: 0.02,
            max_rotation: 15f64.to_radians(),
            decomposition_resolution: 32,
            max_convex_hulls: 16,
        }
    }
}
