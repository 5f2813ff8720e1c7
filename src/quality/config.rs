//! Parameters of the contact model.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Which hull measures a force-closure contact set gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QualityMeasures {
    /// Epsilon only, by the subset search of [`crate::quality::epsilon()`]: a few milliseconds
    /// for 120 wrenches. For pipelines.
    Epsilon,
    /// Epsilon and volume from the whole hull ([`crate::quality::hull_quality`]): tens of
    /// milliseconds for 120 wrenches. The default.
    #[default]
    EpsilonAndVolume,
}

/// The friction model and the measures to compute. Defaults: mu = 0.5, 8 cone edges, epsilon
/// and volume.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct QualityConfig {
    /// Coulomb friction coefficient mu (dimensionless, >= 0). Default 0.5.
    pub friction: f64,
    /// Edges of the pyramid that replaces each friction cone (>= 3). Default 8.
    pub cone_edges: usize,
    /// The hull measures of force-closure sets. Default: epsilon and volume.
    pub measures: QualityMeasures,
}

impl Default for QualityConfig {
    fn default() -> Self {
        Self { friction: 0.5, cone_edges: 8, measures: QualityMeasures::default() }
    }
}

impl QualityConfig {
    /// Checks the parameters' ranges.
    pub fn validate(&self) -> Result<()> {
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "friction coefficient",
                detail: format!("{}; it must be finite and at least 0", self.friction),
            });
        }
        if self.cone_edges < 3 {
            return Err(Error::InvalidParameter {
                name: "cone edges",
                detail: format!("{}; a friction pyramid needs at least 3 edges", self.cone_edges),
            });
        }
        Ok(())
    }
}
