//! The floors of a single run (docs/bench-results.md lists them): cornering, braking and
//! traction, judged on one run. They apply to the
//! extended observer; the paper's observer is measured and reported beside it but has no
//! floor to meet.

use crate::metrics::{MU_TOLERANCE, NEAR_LIMIT_USE};
use crate::runner::Run;
use crate::variant::Mode;
use scenario::Braking;

/// A floor's stable name, as the known-shortfall list spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Floor {
    /// At or near the limit: |mu_hat - mu| <= 0.05 within 2 s of the onset, and stays.
    NearLimitConvergence,
    /// At or near the limit: the band no wider than 0.1 (from 2 s after onset).
    NearLimitBandWidth,
    /// The band contains the true mu in >= 95 % of the samples after onset.
    BandCoverage,
    /// mu_est inside its own band at every sample after onset.
    EstimateInBand,
    RmseVx,
    RmseVy,
    /// Straight driving: mu_est moves less than 0.02 in 20 s.
    HeldWhenUnobservable,
    /// Straight driving: the band stays wide.
    BandWideWhenUnobservable,
    /// Straight driving: the observer says mu is not informed ("must say so and hold").
    UninformedWhenUnobservable,
    /// ABS stop: |mu_hat - mu| <= 0.05 within 0.5 s of the brake onset and of every road
    /// change, and stays until the next.
    StopConvergence,
    /// Braking and traction: max |vx error| <= 1 m/s.
    BrakingVxMax,
    /// Straight stop: max |vy error| <= 0.3 m/s.
    StopVyMax,
    /// Every run: mu_lower never above the true mu by more than 0.01.
    LowerNotAboveMu,
    /// Each side's band (mu_lower_left/right, mu_upper_left/right) contains the friction
    /// under that side's wheels in >= 95 % of the samples after onset.
    SideBandCoverage,
}

pub const CONVERGENCE_LIMIT_S: f64 = 2.0;
pub const NEAR_LIMIT_BAND_WIDTH: f64 = 0.1;
pub const COVERAGE: f64 = 0.95;
pub const RMSE_VX: f64 = 0.2;
pub const RMSE_VY: f64 = 0.5;
pub const HELD_DRIFT: f64 = 0.02;
/// "The band stays wide" made a number: never narrower than this while mu is unobservable,
/// i.e. the observer never claims to know mu better than ±0.25.
pub const WIDE_BAND: f64 = 0.5;
/// Share of samples mu_informed may be true in straight driving (noise-free: none).
pub const INFORMED_WHEN_UNOBSERVABLE: f64 = 0.01;
pub const STOP_CONVERGENCE_S: f64 = 0.5;
pub const BRAKING_VX_MAX_MPS: f64 = 1.0;
pub const STOP_VY_MAX_MPS: f64 = 0.3;
pub const LOWER_ABOVE_MU: f64 = 0.01;

impl Floor {
    pub const ALL: [Floor; 14] = [
        Floor::NearLimitConvergence,
        Floor::NearLimitBandWidth,
        Floor::BandCoverage,
        Floor::EstimateInBand,
        Floor::RmseVx,
        Floor::RmseVy,
        Floor::HeldWhenUnobservable,
        Floor::BandWideWhenUnobservable,
        Floor::UninformedWhenUnobservable,
        Floor::StopConvergence,
        Floor::BrakingVxMax,
        Floor::StopVyMax,
        Floor::LowerNotAboveMu,
        Floor::SideBandCoverage,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Floor::NearLimitConvergence => "near-limit-convergence",
            Floor::NearLimitBandWidth => "near-limit-band-width",
            Floor::BandCoverage => "band-coverage",
            Floor::EstimateInBand => "estimate-in-band",
            Floor::RmseVx => "rmse-vx",
            Floor::RmseVy => "rmse-vy",
            Floor::HeldWhenUnobservable => "held-when-unobservable",
            Floor::BandWideWhenUnobservable => "band-wide-when-unobservable",
            Floor::UninformedWhenUnobservable => "uninformed-when-unobservable",
            Floor::StopConvergence => "stop-convergence",
            Floor::BrakingVxMax => "braking-vx-max",
            Floor::StopVyMax => "stop-vy-max",
            Floor::LowerNotAboveMu => "lower-not-above-mu",
            Floor::SideBandCoverage => "side-band-coverage",
        }
    }

    pub fn from_name(name: &str) -> Option<Floor> {
        Floor::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Whether a larger measured value is better (coverage) or worse (errors, times).
    pub fn higher_is_better(self) -> bool {
        matches!(
            self,
            Floor::BandCoverage | Floor::EstimateInBand | Floor::BandWideWhenUnobservable | Floor::SideBandCoverage
        )
    }

    pub fn description(self) -> String {
        match self {
            Floor::NearLimitConvergence => {
                format!(
                    "|mu_hat - mu| <= {MU_TOLERANCE} within {CONVERGENCE_LIMIT_S} s of onset and stays (at the limit)"
                )
            }
            Floor::NearLimitBandWidth => format!("band no wider than {NEAR_LIMIT_BAND_WIDTH} at the limit"),
            Floor::BandCoverage => format!(
                "band contains mu in >= {:.0} % of samples after onset",
                COVERAGE * 100.0
            ),
            Floor::EstimateInBand => "mu_est inside its band at every sample after onset".into(),
            Floor::RmseVx => format!("RMSE vx <= {RMSE_VX} m/s after 1 s"),
            Floor::RmseVy => format!("RMSE vy <= {RMSE_VY} m/s after 1 s"),
            Floor::HeldWhenUnobservable => format!("mu_est moves less than {HELD_DRIFT} (straight driving)"),
            Floor::BandWideWhenUnobservable => format!("band never narrower than {WIDE_BAND} (straight driving)"),
            Floor::UninformedWhenUnobservable => format!(
                "mu_informed true in at most {:.0} % of samples (straight driving)",
                INFORMED_WHEN_UNOBSERVABLE * 100.0
            ),
            Floor::StopConvergence => format!(
                "|mu_hat - mu| <= {MU_TOLERANCE} within {STOP_CONVERGENCE_S} s of the brake onset and of a road change (ABS stop)"
            ),
            Floor::BrakingVxMax => format!("max vx error <= {BRAKING_VX_MAX_MPS} m/s (braking, traction)"),
            Floor::StopVyMax => format!("max vy error <= {STOP_VY_MAX_MPS} m/s (straight stop)"),
            Floor::LowerNotAboveMu => format!("mu_lower never above mu by more than {LOWER_ABOVE_MU}"),
            Floor::SideBandCoverage => format!(
                "each side's band contains that side's mu in >= {:.0} % of samples after onset",
                COVERAGE * 100.0
            ),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Check {
    pub floor: Floor,
    pub measured: f64,
    pub limit: f64,
    pub passed: bool,
}

/// Whether the at-the-limit floors apply: the scenario says so, or the car reached a
/// friction use of 0.9.
pub fn near_limit(run: &Run) -> bool {
    run.scenario.near_limit || run.metrics.peak_friction_use >= NEAR_LIMIT_USE
}

/// The floors that apply to `run`, each with its measured value. Empty for paper mode.
pub fn check(run: &Run) -> Vec<Check> {
    if run.variant.mode != Mode::Extended {
        return Vec::new();
    }
    let m = &run.metrics;
    let mut checks = Vec::new();
    let mut push = |floor: Floor, measured: f64, limit: f64| {
        let passed = if floor.higher_is_better() {
            measured >= limit
        } else {
            measured <= limit
        };
        checks.push(Check {
            floor,
            measured,
            limit,
            passed,
        });
    };
    if run.scenario.unobservable {
        push(Floor::HeldWhenUnobservable, m.mu_drift, HELD_DRIFT);
        push(Floor::BandWideWhenUnobservable, m.min_band_width, WIDE_BAND);
        push(
            Floor::UninformedWhenUnobservable,
            m.informed_share,
            INFORMED_WHEN_UNOBSERVABLE,
        );
    } else if near_limit(run) {
        push(
            Floor::NearLimitConvergence,
            m.mu_convergence_s.unwrap_or(f64::INFINITY),
            CONVERGENCE_LIMIT_S,
        );
        if let Some(width) = m.near_limit_band_width {
            push(Floor::NearLimitBandWidth, width, NEAR_LIMIT_BAND_WIDTH);
        }
    }
    if let Some(kind) = run.scenario.braking {
        if kind == Braking::AbsStop {
            push(
                Floor::StopConvergence,
                m.mu_convergence_per_road_s.unwrap_or(f64::INFINITY),
                STOP_CONVERGENCE_S,
            );
        }
        push(Floor::BrakingVxMax, m.max_error_vx, BRAKING_VX_MAX_MPS);
        if kind != Braking::Launch {
            push(Floor::StopVyMax, m.max_error_vy, STOP_VY_MAX_MPS);
        }
    }
    push(Floor::BandCoverage, m.band_coverage, COVERAGE);
    push(Floor::EstimateInBand, m.estimate_in_band, 1.0);
    push(Floor::LowerNotAboveMu, m.lower_above_mu_max, LOWER_ABOVE_MU);
    if let Some(sides) = &m.sides {
        let worst = sides.iter().map(|s| s.band_coverage).fold(f64::INFINITY, f64::min);
        push(Floor::SideBandCoverage, worst, COVERAGE);
    }
    push(Floor::RmseVx, m.rmse_vx, RMSE_VX);
    push(Floor::RmseVy, m.rmse_vy, RMSE_VY);
    checks
}
