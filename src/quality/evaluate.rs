//! Quality of whole contact sets: validation, wrenches, force closure, then epsilon and volume.

use serde::Serialize;

use super::config::{QualityConfig, QualityMeasures};
use super::contact::Contact;
use super::epsilon::epsilon;
use super::force_closure::ForceClosureSolver;
use super::hull::hull_quality;
use super::wrench::{Wrench, WrenchFrame, primitive_wrenches};

/// Why a contact set has, or lacks, quality values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum QualityStatus {
    /// Force closure; epsilon and volume computed.
    Ok,
    /// Not force closure: no epsilon or volume.
    NotForceClosure,
    /// Fewer than two contacts: never force closure with point contacts.
    TooFewContacts,
    /// A contact has a non-finite point or a zero or non-finite normal.
    InvalidContact,
    /// Force closure by the LP, but qhull could not build the hull.
    HullFailed,
}

/// The quality of one contact set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspQuality {
    /// What was computed, or why not.
    pub status: QualityStatus,
    /// Contacts in the set.
    pub contacts: usize,
    /// Force closure.
    pub fc: bool,
    /// The force-closure LP's relative margin `N t*` (see `force_closure`).
    pub fc_margin: f64,
    /// Ferrari-Canny epsilon (L1); `None` unless `status` is `Ok`.
    pub epsilon: Option<f64>,
    /// Wrench hull volume; `None` unless `status` is `Ok` and the volume was asked for
    /// ([`QualityMeasures::EpsilonAndVolume`]).
    pub volume: Option<f64>,
    /// qhull's message when `status` is `HullFailed`.
    pub message: Option<String>,
}

impl GraspQuality {
    fn rejected(status: QualityStatus, contacts: usize) -> Self {
        Self {
            status,
            contacts,
            fc: false,
            fc_margin: 0.0,
            epsilon: None,
            volume: None,
            message: None,
        }
    }

    /// This set's epsilon over `source`'s: the paper's Table II ratio. `None` unless both have
    /// an epsilon and the source's is positive.
    pub fn epsilon_ratio(&self, source: &GraspQuality) -> Option<f64> {
        match (self.epsilon, source.epsilon) {
            (Some(e), Some(s)) if s > 0.0 => Some(e / s),
            _ => None,
        }
    }
}

/// Evaluates contact sets on one object, reusing its wrench and LP buffers across calls. One
/// evaluator per thread.
#[derive(Debug, Clone)]
pub struct QualityEvaluator {
    frame: WrenchFrame,
    config: QualityConfig,
    wrenches: Vec<Wrench>,
    solver: ForceClosureSolver,
}

impl QualityEvaluator {
    /// An evaluator for an object's wrench frame; `config` must be valid
    /// ([`QualityConfig::validate`]).
    pub fn new(frame: WrenchFrame, config: QualityConfig) -> Self {
        Self { frame, config, wrenches: Vec::new(), solver: ForceClosureSolver::default() }
    }

    /// The quality of one contact set: FC test always, epsilon and volume only when FC.
    pub fn evaluate(&mut self, contacts: &[Contact]) -> GraspQuality {
        if contacts.len() < 2 {
            return GraspQuality::rejected(QualityStatus::TooFewContacts, contacts.len());
        }
        if !contacts.iter().all(Contact::is_valid) {
            return GraspQuality::rejected(QualityStatus::InvalidContact, contacts.len());
        }
        self.wrenches.clear();
        primitive_wrenches(contacts, &self.frame, &self.config, &mut self.wrenches);
        let fc = self.solver.test(&self.wrenches);
        let mut quality = GraspQuality::rejected(QualityStatus::NotForceClosure, contacts.len());
        quality.fc_margin = fc.margin;
        if !fc.fc {
            return quality;
        }
        quality.fc = true;
        let measured = crate::profile::measure(crate::profile::Operation::Epsilon, || {
            match self.config.measures {
                QualityMeasures::Epsilon => epsilon(&self.wrenches).map(|e| (e, None)),
                QualityMeasures::EpsilonAndVolume => {
                    hull_quality(&self.wrenches).map(|h| (h.epsilon, Some(h.volume)))
                }
            }
        });
        match measured {
            Ok((epsilon, volume)) => {
                quality.status = QualityStatus::Ok;
                quality.epsilon = Some(epsilon);
                quality.volume = volume;
            }
            Err(error) => {
                quality.status = QualityStatus::HullFailed;
                quality.message = Some(match error {
                    crate::error::Error::Hull { detail } => detail,
                    other => other.to_string(),
                });
            }
        }
        quality
    }

    /// The quality of every set in `sets`, in order, through one reused buffer.
    pub fn evaluate_batch<'a>(
        &mut self,
        sets: impl IntoIterator<Item = &'a [Contact]>,
    ) -> Vec<GraspQuality> {
        sets.into_iter().map(|contacts| self.evaluate(contacts)).collect()
    }
}
