//! Parameters of the alignment, with their defaults.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Parameters of [`crate::align::align`]. Lengths are fractions of the source object's diameter
/// (its bounding-sphere diameter about the centroid of its surflets), so the defaults work at any
/// scale; angles are radians.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AlignConfig {
    /// Surflet pairs drawn from the source. Default 1500.
    pub source_pairs: usize,
    /// Surflet pairs drawn from the target and indexed by feature. Default 30,000.
    pub target_pairs: usize,
    /// Shortest pair distance, as a fraction of the diameter. Default 0.15.
    pub min_pair_distance: f64,
    /// Longest pair distance, as a fraction of the diameter. Default 0.9.
    pub max_pair_distance: f64,
    /// Feature bin width for the pair distance, as a fraction of the diameter. Default 0.05.
    pub distance_bin: f64,
    /// Feature bin width for the three angles (rad). Default 0.21 (12 degrees).
    pub angle_bin: f64,
    /// Mean-shift bandwidth for the translation, as a fraction of the diameter. Default 0.05.
    pub translation_bandwidth: f64,
    /// Mean-shift bandwidth for the rotation (rad). Default 0.15.
    pub rotation_bandwidth: f64,
    /// Mean-shift starting points (a deterministic subset of the pose samples). Default 200.
    pub seeds: usize,
    /// Fraction of the modes, strongest first, whose overlap is computed (the paper: half).
    /// Default 0.5.
    pub keep_fraction: f64,
    /// At most this many modes are scored. Default 40.
    pub max_modes: usize,
    /// Point-to-plane ICP steps applied to the best modes before the final ranking (not in the
    /// paper; 0 turns it off). Default 15.
    pub refine_iterations: usize,
    /// How many of the best-scoring modes are refined and rescored. Default 3.
    pub refine_modes: usize,
    /// Source surflets used for the overlap score (a fixed random sample, with replacement). Default 600.
    pub overlap_points: usize,
    /// Seed of every random choice. Default 0.
    pub seed: u64,
}

impl Default for AlignConfig {
    fn default() -> Self {
        Self {
            source_pairs: 1500,
            target_pairs: 30_000,
            min_pair_distance: 0.15,
            max_pair_distance: 0.9,
            distance_bin: 0.05,
            angle_bin: 0.21,
            translation_bandwidth: 0.05,
            rotation_bandwidth: 0.15,
            seeds: 200,
            keep_fraction: 0.5,
            max_modes: 40,
            refine_iterations: 15,
            refine_modes: 3,
            overlap_points: 600,
            seed: 0,
        }
    }
}

impl AlignConfig {
    /// Checks every range, naming the first bad parameter.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |name: &'static str, detail: String| Err(Error::InvalidParameter { name, detail });
        let positive = [
            ("distance bin", self.distance_bin),
            ("angle bin", self.angle_bin),
            ("translation bandwidth", self.translation_bandwidth),
            ("rotation bandwidth", self.rotation_bandwidth),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, format!("{value}; it must be positive"));
            }
        }
        if !(0.0..self.max_pair_distance).contains(&self.min_pair_distance) {
            return bad(
                "pair distance range",
                format!("{}..{}", self.min_pair_distance, self.max_pair_distance),
            );
        }
        if !(self.keep_fraction > 0.0 && self.keep_fraction <= 1.0) {
            return bad("keep fraction", format!("{}; it must be in (0, 1]", self.keep_fraction));
        }
        if self.source_pairs == 0
            || self.target_pairs == 0
            || self.seeds == 0
            || self.overlap_points == 0
        {
            return bad("counts", "pairs, seeds and overlap points must be at least 1".into());
        }
        Ok(())
    }
}
