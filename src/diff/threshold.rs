//! Thresholds on a [`DiffReport`] that a nightly job fails on (`warpgrasp diff --fail-on
//! NAME=VALUE`): each measures one number of the report over every category and both methods
//! and is exceeded when that number is more than its value.
//!
//! - `functional-drop=N`, `fc-drop=N`, `sim-pass-drop=N`, `keys-ok-drop=N`: of the transfers
//!   both databases hold, more than N fewer have a selected grasp with the label true in NEW
//!   than in OLD (the transfers that lost it less those that gained it).
//! - `slowdown=R`: NEW's time per candidate is more than R times OLD's, over the transfers both
//!   hold.
//! - `missing=N`: more than N of OLD's transfers are not in NEW.
//! - `changed=N`: more than N of the transfers both hold have another selected grasp.

use serde::Serialize;

use super::report::{DiffReport, Label};

/// What a threshold measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// The net loss of transfers whose selected grasp has the label true.
    Drop(Label),
    /// NEW's time per candidate over OLD's.
    Slowdown,
    /// OLD's transfers that NEW lacks.
    Missing,
    /// Transfers whose selected grasp changed.
    Changed,
}

impl Measure {
    /// Every measure.
    pub const ALL: [Measure; 7] = [
        Measure::Drop(Label::Functional),
        Measure::Drop(Label::Fc),
        Measure::Drop(Label::SimPass),
        Measure::Drop(Label::KeysOk),
        Measure::Slowdown,
        Measure::Missing,
        Measure::Changed,
    ];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Drop(Label::Functional) => "functional-drop",
            Measure::Drop(Label::Fc) => "fc-drop",
            Measure::Drop(Label::SimPass) => "sim-pass-drop",
            Measure::Drop(Label::KeysOk) => "keys-ok-drop",
            Measure::Slowdown => "slowdown",
            Measure::Missing => "missing",
            Measure::Changed => "changed",
        }
    }

    /// Its value in `report`; `None` where the report has none (no time to compare).
    pub fn of(self, report: &DiffReport) -> Option<f64> {
        let all = report.overall();
        match self {
            Measure::Drop(label) => {
                let change = all.label(label);
                Some(change.lost as f64 - change.gained as f64)
            }
            Measure::Slowdown => all.time_ratio,
            Measure::Missing => Some(report.only.old.transfers.len() as f64),
            Measure::Changed => Some(all.changed as f64),
        }
    }
}

/// A measure and the most it may be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    /// What is measured.
    pub measure: Measure,
    /// The most it may be (a count, or for `slowdown` a ratio).
    pub limit: f64,
}

/// A threshold that is not `NAME=VALUE` with a known name and a valid value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{text:?}: {problem}")]
pub struct ThresholdError {
    text: String,
    problem: String,
}

impl std::str::FromStr for Threshold {
    type Err = ThresholdError;

    /// Parses `NAME=VALUE`: a count (0, 1, ...) for the drops, `missing` and `changed`, a ratio
    /// above 0 for `slowdown`.
    fn from_str(s: &str) -> Result<Self, ThresholdError> {
        let bad = |problem: String| ThresholdError { text: s.into(), problem };
        let names = || Measure::ALL.map(Measure::name).join(", ");
        let (name, value) = s
            .split_once('=')
            .ok_or_else(|| bad(format!("expected NAME=VALUE, NAME one of {}", names())))?;
        let measure =
            Measure::ALL.into_iter().find(|m| m.name() == name.trim()).ok_or_else(|| {
                bad(format!("unknown threshold {name:?}; expected one of {}", names()))
            })?;
        let value = value.trim();
        let limit = if measure == Measure::Slowdown {
            value
                .parse::<f64>()
                .ok()
                .filter(|r| r.is_finite() && *r > 0.0)
                .ok_or_else(|| bad(format!("{value:?} is not a ratio above 0, e.g. 1.5")))?
        } else {
            value
                .parse::<u64>()
                .map_err(|_| bad(format!("{value:?} is not a count (0, 1, 2, ...)")))?
                as f64
        };
        Ok(Self { measure, limit })
    }
}

impl std::fmt::Display for Threshold {
    /// `NAME=VALUE`, as it parses.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.measure.name(), self.limit)
    }
}

/// A threshold checked on a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The threshold, as `NAME=VALUE`.
    pub threshold: String,
    /// The measure's value (`None`: nothing to measure, which exceeds nothing).
    pub value: Option<f64>,
    /// Whether the value is more than the limit.
    pub exceeded: bool,
}

impl Threshold {
    /// Checks the threshold on `report`.
    pub fn check(&self, report: &DiffReport) -> Check {
        let value = self.measure.of(report);
        Check {
            threshold: self.to_string(),
            value,
            exceeded: value.is_some_and(|v| v > self.limit),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_parse_by_name_and_refuse_bad_values() {
        let parsed: Threshold = "functional-drop=2".parse().unwrap();
        assert_eq!(parsed, Threshold { measure: Measure::Drop(Label::Functional), limit: 2.0 });
        assert_eq!(parsed.to_string(), "functional-drop=2");
        let slow: Threshold = "slowdown=1.5".parse().unwrap();
        assert_eq!((slow.measure, slow.limit), (Measure::Slowdown, 1.5));
        for measure in Measure::ALL {
            let text = format!("{}=1", measure.name());
            assert_eq!(text.parse::<Threshold>().unwrap().measure, measure, "{text}");
        }
        for bad in ["functional-drop", "speed=2", "missing=-1", "changed=1.5", "slowdown=0"] {
            let error = bad.parse::<Threshold>().unwrap_err().to_string();
            assert!(error.contains(bad), "{error}");
        }
        let unknown = "speed=2".parse::<Threshold>().unwrap_err().to_string();
        assert!(unknown.contains("keys-ok-drop") && unknown.contains("changed"), "{unknown}");
    }
}
