//! Settings of the replanner, with the paper's values as defaults where it gives them.

use serde::{Deserialize, Serialize};

use super::select::Selection;
use crate::hand::{ApproachConfig, ClosingConfig, RemovalConfig};
use crate::quality::{QualityConfig, QualityMeasures};

/// Settings of [`replan`](super::replan) and [`replan_naive`](super::replan_naive).
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanConfig {
    /// rho of eq. 7, the weight of the direction term. Default 10 (the paper's).
    pub rho: f64,
    /// The length unit of l_i in eq. 7 (m). Default 1 cm: the paper picks rho "to make compatible
    /// the range of useful distances with the range of the normalized dot products", which holds
    /// for offsets of a few centimetres measured in centimetres (|l|^2 of 1 to 10 against
    /// rho * [0, 2]); in metres the distance term would vanish beside the direction term.
    pub length_unit: f64,
    /// Length (m) below which the direction term of eq. 7 is smoothed: `|l|` is replaced by
    /// `sqrt(|l|^2 + eps^2)`, so the term and its gradient stay finite as `l -> 0`.
    /// Default 1 mm.
    pub direction_epsilon: f64,
    /// The optimiser's settings.
    pub reach: ReachConfig,
    /// Pose samples h_p. Default 100 (the paper's).
    pub pose_samples: usize,
    /// The share of the warped method's pose samples that are closed: every sample's f_c
    /// (eq. 7, at the sampled pose with the optimised joints) is measured first, and only the
    /// `ceil(share * h_p)` lowest go through collision removal, closing and quality; the others
    /// become `skipped` rows at their sampled pose with their f_c. 1 closes every sample (the
    /// paper); the naive baseline, which has no f_c, always closes every sample. Default 1.
    pub sample_share: f64,
    /// Standard deviation of the sampled palm positions (m, isotropic). Default 1 cm.
    pub position_sigma: f64,
    /// The largest angle (rad) between a sampled orientation and the optimised one. Default
    /// 30 degrees.
    pub max_angle: f64,
    /// Realignments h_r: pushes out of collision along rotations about the palm's axes, in the
    /// order +x, -x, +y, -y, +z, -z, x+y, x+z, y+z. Default 9 (the paper's).
    pub realignments: usize,
    /// How each candidate's fingers get from the open hand to closing: the configuration its
    /// pose is freed from collision in, and the one the fingers close from. Default
    /// [`Pregrasp::Preshaped`].
    pub pregrasp: Pregrasp,
    /// Collision removal.
    pub removal: RemovalConfig,
    /// Finger closing.
    pub closing: ClosingConfig,
    /// The approach to contact: where set, every pose freed of collision gives a second
    /// candidate, closed after the open hand moved along its approach direction until a link
    /// touched ([`approach_to_contact`](crate::hand::approach_to_contact)). Default `None`.
    pub approach: Option<ApproachConfig>,
    /// The force-closure test and quality measures. Default: mu 0.5, 8 cone edges, epsilon
    /// only (the hull volume would take about as long as the rest of a candidate).
    pub quality: QualityConfig,
    /// Seed of every candidate's random stream (each derived from the seed and the candidate's
    /// stage and index, so results do not depend on scheduling). Default 0.
    pub seed: u64,
    /// How the warped method scores candidates for the selection (the `f_g` column). Default
    /// [`Selection::Contacts`]; [`Selection::Reference`] is eq. 9 as printed.
    pub selection: Selection,
    /// Early termination: stop once an FC candidate has f_g at most this. Default `None` (off).
    pub stop_below_f_g: Option<f64>,
    /// Early termination: skip sampling and realignment when the optimised f_c exceeds this.
    /// Default `None` (off).
    pub skip_above_f_c: Option<f64>,
    /// Early termination: stop pose sampling after this many evaluated samples in a row that
    /// brought no valid candidate scored (f_g) below the best so far (the rest are `skipped`
    /// rows; realignment still runs). Default `None` (off).
    pub sample_patience: Option<usize>,
}

impl Default for ReplanConfig {
    fn default() -> Self {
        Self {
            rho: 10.0,
            length_unit: 0.01,
            direction_epsilon: 1e-3,
            reach: ReachConfig::default(),
            pose_samples: 100,
            sample_share: 1.0,
            position_sigma: 0.01,
            max_angle: 30f64.to_radians(),
            realignments: 9,
            pregrasp: Pregrasp::Preshaped,
            removal: RemovalConfig::default(),
            closing: ClosingConfig::default(),
            approach: None,
            quality: QualityConfig {
                measures: QualityMeasures::Epsilon,
                ..QualityConfig::default()
            },
            seed: 0,
            selection: Selection::Contacts,
            stop_below_f_g: None,
            skip_above_f_c: None,
            sample_patience: None,
        }
    }
}

/// How a candidate's fingers get from the open hand to closing. The paper checks that the open
/// hand reaches the pose without collision (Sec. III-A, "feasibility of the hand motion") and
/// closes the fingers "starting from G_o", the optimised configuration freed of collisions
/// (Algorithm 1, steps 2-4); [`Pregrasp::Preshaped`] does both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pregrasp {
    /// The hand's open configuration: the hand reaches the pose open and closes from there,
    /// whatever the optimised joints were. Source grasps are authored this way.
    Open,
    /// The optimised joints Q_i of the reach stage: the hand is freed of collision with them
    /// and the fingers close the rest of the way. About three times slower than the others on
    /// the evaluation, as the fingers start inside the object; on the development set it
    /// selects as many functional grasps as [`Pregrasp::Preshaped`] (47 of 60).
    Optimised,
    /// The open hand is freed of collision at the pose (the approach of [`Pregrasp::Open`]);
    /// then each finger moves from there straight towards the optimised joints Q_i until it
    /// touches the object or gets there, and closes the rest of the way. The default: on the
    /// development set (`scripts/selection-dev.sh`) it selects 47 functional grasps of 60 with
    /// [`Selection::Contacts`], against 43 with [`Pregrasp::Open`]. Its weakness: the reach
    /// optimisation places only the reference points, so for contacts on proximal and medial
    /// links it may curl the fingertips into the object, which preshaping then touches first
    /// (a cylinder's power grasp replanned on the cylinder itself is force closure with
    /// [`Pregrasp::Open`], not with this).
    #[default]
    Preshaped,
}

impl Pregrasp {
    /// Every pre-grasp.
    pub const ALL: [Self; 3] = [Self::Open, Self::Optimised, Self::Preshaped];

    /// The name the manifest, the command line and the database's metadata use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Open => "open",
            Self::Optimised => "optimised",
            Self::Preshaped => "preshaped",
        }
    }
}

impl std::str::FromStr for Pregrasp {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}

/// Settings of the reach optimisation (SLSQP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachConfig {
    /// Most objective evaluations. Default 200.
    pub max_evaluations: u32,
    /// Relative tolerance on f_c. Default 1e-6.
    pub f_tolerance: f64,
    /// Relative tolerance on the variables. Default 1e-6.
    pub x_tolerance: f64,
    /// The largest translation of the palm from its initial position (m). Default 0.1.
    pub max_translation: f64,
    /// The largest rotation from the initial orientation, per axis (rad). Default pi/2.
    pub max_rotation: f64,
}

impl Default for ReachConfig {
    fn default() -> Self {
        Self {
            max_evaluations: 200,
            f_tolerance: 1e-6,
            x_tolerance: 1e-6,
            max_translation: 0.1,
            max_rotation: std::f64::consts::FRAC_PI_2,
        }
    }
}
