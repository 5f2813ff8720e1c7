//! Every stage's settings for a run, built once from the manifest's [`Parameters`] and seed:
//! what the units of a [`Plan`](super::Plan) share, so that no stage assembles its own config
//! from the parameters at a call site.

use crate::align::{AlignConfig, AlignSeeds};
use crate::hand::{ApproachConfig, ClosingConfig, RemovalConfig};
use crate::io::LoadOptions;
use crate::quality::{QualityConfig, QualityMeasures};
use crate::replan::ReplanConfig;
use crate::validate::ValidateConfig;
use crate::warp::WarpConfig;

use super::manifest::{ApproachMode, EarlyStop, Parameters, RemovalMode, ValidateMode};

/// The settings of every stage of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct StageConfigs {
    /// Reading the meshes (their length unit).
    pub load: LoadOptions,
    /// The seeds of the source and target surflets and of the alignment (its settings:
    /// [`align`](Self::align)).
    pub seeds: AlignSeeds,
    /// The warp.
    pub warp: WarpConfig,
    /// Closing the source grasp's fingers onto its source object.
    pub source_closing: ClosingConfig,
    /// The source grasp's own quality on its source object (epsilon only).
    pub source_quality: QualityConfig,
    /// The replanner, without early termination and with seed 0: [`replan`](Self::replan) gives
    /// a variant's.
    pub replan: ReplanConfig,
    /// The most contact variants replanned per warped unit.
    pub variants: usize,
    /// The warped method's early termination, where the manifest asks for it.
    pub early_stop: Option<EarlyStop>,
    /// The physics test's protocol.
    pub validate: ValidateConfig,
    /// Which candidates the physics test simulates, and in which order.
    pub validation: ValidationPlan,
    /// The most surflets one object may need (`parameters.max_surflets`).
    pub max_surflets: usize,
}

/// Which of a unit's candidates the physics test simulates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidationPlan {
    /// `parameters.validate`.
    pub mode: ValidateMode,
    /// The most candidates simulated per unit: `parameters.validate_limit` for
    /// [`ValidateMode::Selected`], every valid one for [`ValidateMode::Fc`], none for
    /// [`ValidateMode::None`].
    pub limit: usize,
    /// Candidates with at least this epsilon are simulated first
    /// (`parameters.validate_min_epsilon`).
    pub min_epsilon: f64,
    /// Only candidates scored within `(1 + band)` times the best are simulated
    /// (`parameters.validate_band`).
    pub band: Option<f64>,
}

impl StageConfigs {
    /// The settings a manifest with `parameters` and run seed `seed` asks for.
    pub fn new(parameters: &Parameters, seed: u64) -> Self {
        let p = parameters;
        let seeds = AlignSeeds::new(seed);
        let quality =
            |measures| QualityConfig { friction: p.friction, cone_edges: p.cone_edges, measures };
        let replan = ReplanConfig {
            pose_samples: p.pose_samples,
            sample_share: p.sample_share,
            realignments: p.realignments,
            quality: quality(if p.volume {
                QualityMeasures::EpsilonAndVolume
            } else {
                QualityMeasures::Epsilon
            }),
            selection: p.selection,
            pregrasp: p.pregrasp,
            approach: match p.approach {
                ApproachMode::None => None,
                ApproachMode::Both => Some(ApproachConfig {
                    max_distance: p.approach_distance,
                    ..ApproachConfig::default()
                }),
            },
            removal: match p.removal {
                RemovalMode::Exact => RemovalConfig::default(),
                RemovalMode::Fast => RemovalConfig::fast(),
            },
            stop_below_f_g: None,
            skip_above_f_c: None,
            seed: 0,
            ..ReplanConfig::default()
        };
        Self {
            load: LoadOptions { units: p.units, ..Default::default() },
            seeds,
            warp: WarpConfig::default(),
            source_closing: ClosingConfig::default(),
            source_quality: quality(QualityMeasures::Epsilon),
            replan,
            variants: p.variants,
            early_stop: p.early_stop,
            validate: p.physics.config(p.friction),
            validation: ValidationPlan {
                mode: p.validate,
                limit: match p.validate {
                    ValidateMode::None => 0,
                    ValidateMode::Selected => p.validate_limit,
                    ValidateMode::Fc => usize::MAX,
                },
                min_epsilon: p.validate_min_epsilon,
                band: p.validate_band,
            },
            max_surflets: p.max_surflets,
        }
    }

    /// The alignment's settings: the defaults, seeded by the run seed ([`AlignSeeds::config`]).
    pub fn align(&self) -> AlignConfig {
        self.seeds.config()
    }

    /// The replanner's settings for a variant seeded `seed`; `early` applies the manifest's
    /// early stop (the warped method's variants; the naive baseline always runs in full).
    pub fn replan(&self, seed: u64, early: bool) -> ReplanConfig {
        let early = self.early_stop.filter(|_| early);
        ReplanConfig {
            seed,
            stop_below_f_g: early.map(|e| e.f_g),
            skip_above_f_c: early.and_then(|e| e.f_c),
            sample_patience: early.and_then(|e| e.patience),
            ..self.replan.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parameters(toml_text: &str) -> Result<Parameters, toml::de::Error> {
        toml::from_str(toml_text)
    }

    #[test]
    fn the_removal_parameter_picks_the_exact_or_the_fast_removal() {
        let configs = |p: &Parameters| StageConfigs::new(p, 0).replan.removal;
        assert_eq!(configs(&parameters("").unwrap()), RemovalConfig::default());
        assert_eq!(configs(&parameters("removal = \"exact\"").unwrap()), RemovalConfig::default());
        let fast = configs(&parameters("removal = \"fast\"").unwrap());
        assert_eq!(fast, RemovalConfig::fast());
        assert_ne!(fast, RemovalConfig::default());
        let wrong = parameters("removal = \"quick\"").unwrap_err().to_string();
        assert!(
            wrong.contains("quick") && wrong.contains("exact") && wrong.contains("fast"),
            "{wrong}"
        );
    }
}
