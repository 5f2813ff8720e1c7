//! Parameters of the warp, with the paper's values as defaults.

use serde::{Deserialize, Serialize};

/// How the minimiser of eq. 4 is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarpSearch {
    /// Skip the assignment wherever cheap lower bounds show it cannot win. Same result as
    /// `BruteForce`, exactly. The default.
    #[default]
    Pruned,
    /// Solve every assignment (for tests and benchmarks).
    BruteForce,
}

/// Parameters of [`crate::warp::warp_contacts`]. Defaults are the paper's (metres, radians).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WarpConfig {
    /// Patch radius r (m). Default 0.013.
    pub patch_radius: f64,
    /// Position weights alpha (1/m), one minimiser each. Default 1/0.03, 1/0.02, 1/0.01.
    pub alphas: Vec<f64>,
    /// Orientation weight beta (1/rad). Default 1.
    pub beta: f64,
    /// Shape weight gamma (1/m). Default 1/0.0025.
    pub gamma: f64,
    /// Target surflets considered per contact: the nearest under eq. 2. Default 100.
    pub candidates: usize,
    /// Turns phi about the target normal (rad). Default -3pi/20 to 3pi/20 in steps of pi/20.
    pub turns: Vec<f64>,
    /// Minimisers closer than this (m) are one alternative. Default 0.001.
    pub distinct_distance: f64,
    /// At most this many contact variants, best (lowest total D) first. Default 64.
    pub max_variants: usize,
    /// A contact farther than this (m) from every source surflet is rejected. Default 0.005.
    pub max_contact_distance: f64,
    /// Pruned (default) or brute-force search.
    pub search: WarpSearch,
}

impl Default for WarpConfig {
    fn default() -> Self {
        use std::f64::consts::PI;
        Self {
            patch_radius: 0.013,
            alphas: vec![1.0 / 0.03, 1.0 / 0.02, 1.0 / 0.01],
            beta: 1.0,
            gamma: 1.0 / 0.0025,
            candidates: 100,
            turns: (-3..=3).map(|k| k as f64 * PI / 20.0).collect(),
            distinct_distance: 0.001,
            max_variants: 64,
            max_contact_distance: 0.005,
            search: WarpSearch::Pruned,
        }
    }
}
