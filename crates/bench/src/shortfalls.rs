//! The known-shortfall list (crates/bench/known-shortfalls.toml): the floors the current
//! observer misses, each with the value measured when it was recorded and why. Comparing a
//! fresh floor run against it fails on a new miss, on a listed miss that got worse, and on
//! a listed miss that is gone, so that the list can never silently drift from the truth.

use crate::floors::{Check, Floor};
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Shortfall {
    pub scenario: String,
    pub variant: String,
    pub floor: String,
    pub measured: f64,
    pub limit: f64,
    /// Why the floor is missed: the mechanism, not a restatement of the number.
    #[serde(default)]
    pub reason: String,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct List {
    #[serde(default, rename = "shortfall")]
    pub shortfalls: Vec<Shortfall>,
}

/// One floor check of one run, keyed as the list keys it.
pub struct Judged<'a> {
    pub scenario: &'a str,
    pub variant: String,
    pub check: &'a Check,
}

#[derive(Debug, PartialEq)]
pub enum Finding {
    /// Missed and not listed.
    New {
        scenario: String,
        variant: String,
        floor: String,
        measured: f64,
        limit: f64,
    },
    /// Listed, still missed, and worse than recorded beyond the slack.
    Worse { listed: Shortfall, measured: f64 },
    /// Listed but now met (or no longer judged): update the list.
    Gone { listed: Shortfall, measured: Option<f64> },
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Finding::New {
                scenario,
                variant,
                floor,
                measured,
                limit,
            } => {
                write!(
                    f,
                    "NEW shortfall: {scenario} [{variant}] {floor}: measured {measured:.4}, floor {limit}"
                )
            }
            Finding::Worse { listed, measured } => write!(
                f,
                "WORSE: {} [{}] {}: measured {measured:.4}, listed {:.4} (floor {})",
                listed.scenario, listed.variant, listed.floor, listed.measured, listed.limit
            ),
            Finding::Gone { listed, measured } => write!(
                f,
                "GONE: {} [{}] {} is listed as missed ({:.4}) but now {}: remove it from the list",
                listed.scenario,
                listed.variant,
                listed.floor,
                listed.measured,
                measured.map_or("is not judged".to_string(), |m| format!("meets the floor ({m:.4})"))
            ),
        }
    }
}

/// How much worse than recorded a listed shortfall may get before it counts as grown:
/// shares 0.02 absolute; times, errors and widths 10 % plus 0.01.
fn worse_than_listed(floor: Floor, measured: f64, listed: f64) -> bool {
    if floor.higher_is_better() {
        measured < listed - 0.02
    } else if listed.is_infinite() {
        false
    } else {
        measured > listed * 1.1 + 0.01
    }
}

impl List {
    pub fn load(path: &Path) -> Result<List, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn to_toml(&self) -> Result<String, String> {
        toml::to_string(self).map_err(|e| format!("cannot write the shortfall list: {e}"))
    }

    fn find(&self, scenario: &str, variant: &str, floor: &str) -> Option<&Shortfall> {
        self.shortfalls
            .iter()
            .find(|s| s.scenario == scenario && s.variant == variant && s.floor == floor)
    }

    /// Every difference between the list and what was measured; empty means they agree.
    pub fn compare(&self, judged: &[Judged]) -> Vec<Finding> {
        let mut findings = Vec::new();
        for j in judged {
            let floor = j.check.floor;
            let listed = self.find(j.scenario, &j.variant, floor.name());
            match (j.check.passed, listed) {
                (false, None) => findings.push(Finding::New {
                    scenario: j.scenario.into(),
                    variant: j.variant.clone(),
                    floor: floor.name().into(),
                    measured: j.check.measured,
                    limit: j.check.limit,
                }),
                (false, Some(listed)) if worse_than_listed(floor, j.check.measured, listed.measured) => {
                    findings.push(Finding::Worse {
                        listed: listed.clone(),
                        measured: j.check.measured,
                    })
                }
                (true, Some(listed)) => findings.push(Finding::Gone {
                    listed: listed.clone(),
                    measured: Some(j.check.measured),
                }),
                _ => {}
            }
        }
        for listed in &self.shortfalls {
            let judged_now = judged.iter().any(|j| {
                j.scenario == listed.scenario && j.variant == listed.variant && j.check.floor.name() == listed.floor
            });
            if !judged_now {
                findings.push(Finding::Gone {
                    listed: listed.clone(),
                    measured: None,
                });
            }
        }
        findings
    }

    /// The list the measurements say, keeping the reasons already written for known keys.
    pub fn from_measurements(judged: &[Judged], previous: &List) -> List {
        let shortfalls = judged
            .iter()
            .filter(|j| !j.check.passed)
            .map(|j| Shortfall {
                scenario: j.scenario.into(),
                variant: j.variant.clone(),
                floor: j.check.floor.name().into(),
                measured: j.check.measured,
                limit: j.check.limit,
                reason: previous
                    .find(j.scenario, &j.variant, j.check.floor.name())
                    .map(|s| s.reason.clone())
                    .unwrap_or_default(),
            })
            .collect();
        List { shortfalls }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(floor: Floor, measured: f64, limit: f64, passed: bool) -> Check {
        Check {
            floor,
            measured,
            limit,
            passed,
        }
    }

    #[test]
    fn a_new_worse_or_vanished_shortfall_is_reported() {
        let list = List {
            shortfalls: vec![Shortfall {
                scenario: "5.4".into(),
                variant: "extended-mu0.5".into(),
                floor: "band-coverage".into(),
                measured: 0.90,
                limit: 0.95,
                reason: "r".into(),
            }],
        };
        let judged = |c: &'static Check| {
            vec![Judged {
                scenario: "5.4",
                variant: "extended-mu0.5".into(),
                check: c,
            }]
        };
        let same: &'static Check = Box::leak(Box::new(check(Floor::BandCoverage, 0.895, 0.95, false)));
        assert!(list.compare(&judged(same)).is_empty());
        let worse: &'static Check = Box::leak(Box::new(check(Floor::BandCoverage, 0.85, 0.95, false)));
        assert!(matches!(list.compare(&judged(worse))[..], [Finding::Worse { .. }]));
        let fixed: &'static Check = Box::leak(Box::new(check(Floor::BandCoverage, 0.97, 0.95, true)));
        assert!(matches!(list.compare(&judged(fixed))[..], [Finding::Gone { .. }]));
        let other: &'static Check = Box::leak(Box::new(check(Floor::RmseVy, 0.7, 0.5, false)));
        let findings = list.compare(&judged(other));
        assert!(
            matches!(
                findings[..],
                [Finding::New { .. }, Finding::Gone { measured: None, .. }]
            ),
            "{findings:?}"
        );
    }
}
