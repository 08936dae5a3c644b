//! The dispersion campaign: N cars drawn at random around the nominal one, every uncertain
//! plant parameter dispersed at once, the observer keeping the nominal values it is told in
//! the SSD, each car run over the scenario set, and the observer's promises checked on all
//! of them (the floors: docs/design/honest-band.md).
//!
//! The spread of each parameter is what the observer is told it is: the SSD binds the
//! observer's declared uncertainties (`uncertaintyCyFront`, ...), and the plant's value is
//! drawn with exactly that standard deviation. The plant also differs from the observer's
//! model where no parameter says so (the lateral Magic Formula's curvature E is dispersed
//! with the shape's spread; the plant's combined slip and slip relaxation, docs/plant.md).
//! Draws are normal, truncated at 3 sigma (a stiffness can never turn negative), from one
//! seeded generator in car order: the same seed gives the same cars whatever the number of
//! threads.

use crate::metrics::{Metrics, ROLES, SideMetrics, USE_BINS};
use crate::runner::Run;
use crate::ssp::{System, Value};
use crate::sweep::{Job, MU_INITS};
use crate::variant::{Binding, Mode, OBSERVER, Variant};
use rand::SeedableRng;
use rand_chacha::ChaCha12Rng;
use rand_distr::{Distribution, StandardNormal};
use scenario::Scenario;

pub const PLANT: &str = "Plant";

/// How a parameter's standard deviation applies: times the nominal value, or in its unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Relative,
    Absolute,
}

/// One dispersed plant parameter.
#[derive(Clone, Copy, Debug)]
pub struct Spread {
    pub plant: &'static str,
    pub scale: Scale,
    /// The observer's parameter that declares the standard deviation.
    pub declared_by: &'static str,
    /// The observer's parameter for the same quantity: what a told-wrong campaign draws.
    pub observer: &'static str,
}

/// Which side of the comparison a campaign's draw goes to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drawn {
    /// The car: each plant dispersed within the declared spreads, the observer told the
    /// nominal values (a fleet of cars, one datasheet).
    Plant,
    /// The observer: the nominal car, the observer told each value off by a draw of its
    /// declared spread (one car, a datasheet that is off as datasheets are). The sensors a
    /// preset disperses stay the car's.
    Observer,
}

/// The plant parameters the observer declares uncertain, each with the declaring parameter.
/// The curvature E of the lateral Magic Formula is dispersed with the shape factor's
/// relative spread: the observer considers C only, so E's error is one it was not told of.
pub const DECLARED: [Spread; 10] = [
    spread(
        "corneringStiffnessFront",
        Scale::Relative,
        "uncertaintyCyFront",
        "CyFront",
    ),
    spread("corneringStiffnessRear", Scale::Relative, "uncertaintyCyRear", "CyRear"),
    spread("mfShapeY", Scale::Relative, "uncertaintyTireShape", "mfShape"),
    spread("mfCurvatureY", Scale::Relative, "uncertaintyTireShape", "mfCurvature"),
    spread("mass", Scale::Relative, "uncertaintyMass", "m"),
    spread("yawInertia", Scale::Relative, "uncertaintyYawInertia", "Iz"),
    // lr follows so that the wheelbase stays
    spread("lf", Scale::Absolute, "uncertaintyCgPosition", "lf"),
    spread(
        "slipStiffnessPerLoad",
        Scale::Relative,
        "uncertaintySlipStiffness",
        "slipStiffnessPerLoad",
    ),
    spread(
        "frictionLoadSensitivity",
        Scale::Absolute,
        "uncertaintyFrictionLoadSensitivity",
        "frictionLoadSensitivity",
    ),
    spread(
        "corneringStiffnessPeakLoadFactor",
        Scale::Relative,
        "uncertaintyCyPeakLoadFactor",
        "CyPeakLoadFactor",
    ),
];

/// The plant's wheelbase partner of `lf`, which a draw moves with it.
const LR: (&str, &str) = ("lr", "lr");

const fn spread(plant: &'static str, scale: Scale, declared_by: &'static str, observer: &'static str) -> Spread {
    Spread {
        plant,
        scale,
        declared_by,
        observer,
    }
}

/// The observer's name for the plant parameter `plant`, where the draw can go to it.
fn observer_name(plant: &str) -> Option<&'static str> {
    DECLARED
        .iter()
        .find(|s| s.plant == plant)
        .map(|s| s.observer)
        .or((plant == LR.0).then_some(LR.1))
}

/// Draws are cut at this many standard deviations.
pub const TRUNCATE_SIGMAS: f64 = 3.0;
/// The shape factor must stay inside the plant's valid range (1, 2).
const SHAPE_RANGE: (f64, f64) = (1.02, 1.95);

/// One drawn car: its parameters and how far each is from nominal, in standard deviations.
#[derive(Clone, Debug)]
pub struct Car {
    pub index: usize,
    /// (plant parameter, value, z)
    pub drawn: Vec<(String, f64, f64)>,
}

impl Car {
    /// The largest |z| of the draw: the car lies within that many sigma in every parameter.
    pub fn max_sigmas(&self) -> f64 {
        self.drawn.iter().map(|(_, _, z)| z.abs()).fold(0.0, f64::max)
    }

    /// The draw as parameter bindings: each value to the plant, or where `drawn` is the
    /// observer and it has the quantity, to the observer.
    fn overrides(&self, drawn: Drawn) -> Vec<Binding> {
        self.drawn
            .iter()
            .map(|(name, value, _)| {
                let to_observer = (drawn == Drawn::Observer).then(|| observer_name(name)).flatten();
                let (component, name) = match to_observer {
                    Some(observer) => (OBSERVER, observer.to_string()),
                    None => (PLANT, name.clone()),
                };
                (component.to_string(), name, Value::Real(*value))
            })
            .collect()
    }
}

fn bound(system: &System, component: &str, name: &str) -> Result<f64, String> {
    system.bound(component, name).ok_or(format!(
        "the dispersion needs {component}.{name} bound in the SSD (the nominal value both sides agree on)"
    ))
}

/// A plant parameter drawn around a value of its own (a sensor preset's), with a spread
/// given beside it (`scenario::ParameterFile::spreads`). A quantity given as positive (a
/// gain, a level, a time, a gradient) is kept >= 0; one centred on 0 (an offset) is drawn
/// either way.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraSpread {
    pub plant: String,
    pub nominal: f64,
    pub sigma: f64,
}

impl ExtraSpread {
    /// The plant parameters `files` give spreads for, around the values they give.
    pub fn from_files(files: &[scenario::ParameterFile]) -> Result<Vec<ExtraSpread>, String> {
        let mut out = Vec::new();
        for f in files {
            for (component, name, sigma) in &f.spreads {
                if component != PLANT {
                    return Err(format!(
                        "{}: spreads.\"{component}.{name}\": only the plant's (the car's) parameters are dispersed; the observer keeps what it is told",
                        f.file.display()
                    ));
                }
                let nominal = f
                    .parameters
                    .iter()
                    .rev()
                    .find(|(c, n, _)| c == component && n == name)
                    .and_then(|(_, _, v)| v.as_f64())
                    .ok_or(format!(
                        "{}: {component}.{name} has no number to draw around",
                        f.file.display()
                    ))?;
                out.push(ExtraSpread {
                    plant: name.clone(),
                    nominal,
                    sigma: *sigma,
                });
            }
        }
        Ok(out)
    }
}

/// `n` cars from `seed`, around the nominal plant of `system`, with the observer's declared
/// uncertainties as spreads; then, per car, the `extra` parameters around their own values
/// (after the declared ones, so a campaign's cars are the same with and without them).
pub fn draw_cars(system: &System, n: usize, seed: u64, extra: &[ExtraSpread]) -> Result<Vec<Car>, String> {
    // the deprecated Cy would override both axles' stiffness the spreads refer to
    if bound(system, OBSERVER, "Cy").is_ok_and(|cy| cy > 0.0) {
        return Err("the SSD binds Observer.Cy, which overrides CyFront and CyRear: bind those instead".into());
    }
    let mut spreads: Vec<(&str, Scale, f64)> = Vec::new();
    for s in &DECLARED {
        spreads.push((s.plant, s.scale, bound(system, OBSERVER, s.declared_by)?));
    }
    let nominal: Vec<f64> = spreads
        .iter()
        .map(|(name, _, _)| bound(system, PLANT, name))
        .collect::<Result<_, _>>()?;
    let wheelbase_m = bound(system, PLANT, "lf")? + bound(system, PLANT, "lr")?;
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    let mut cars = Vec::with_capacity(n);
    for index in 0..n {
        let mut drawn = Vec::new();
        for (k, &(name, scale, sigma)) in spreads.iter().enumerate() {
            let z: f64 = StandardNormal.sample(&mut rng);
            let z = z.clamp(-TRUNCATE_SIGMAS, TRUNCATE_SIGMAS);
            let mut value = match scale {
                Scale::Relative => nominal[k] * (1.0 + sigma * z),
                Scale::Absolute => nominal[k] + sigma * z,
            };
            if name == "mfShapeY" {
                value = value.clamp(SHAPE_RANGE.0, SHAPE_RANGE.1);
            }
            drawn.push((name.to_string(), value, if sigma > 0.0 { z } else { 0.0 }));
            if name == "lf" {
                drawn.push((LR.0.to_string(), wheelbase_m - value, 0.0));
            }
        }
        for e in extra {
            let z: f64 = StandardNormal.sample(&mut rng);
            let z = z.clamp(-TRUNCATE_SIGMAS, TRUNCATE_SIGMAS);
            let value = e.nominal + e.sigma * z;
            let value = if e.nominal > 0.0 { value.max(0.0) } else { value };
            drawn.push((e.plant.clone(), value, if e.sigma > 0.0 { z } else { 0.0 }));
        }
        cars.push(Car { index, drawn });
    }
    Ok(cars)
}

/// The runs of one car, its draw given to the `drawn` side: every scenario that steers,
/// extended mode, from the default mu_init; the at-the-limit scenarios (turns and ABS
/// stops) also from both `MU_INITS`, the turns in both directions.
pub fn car_jobs(scenarios: &[Scenario], car: &Car, drawn: Drawn) -> Vec<Job> {
    let mut jobs = Vec::new();
    for s in scenarios.iter().filter(|s| s.steers(ROLES.steering) || s.near_limit) {
        let directions: &[bool] = if s.mirrorable(ROLES.steering) {
            &[false, true]
        } else {
            &[false]
        };
        let variants: Vec<(Option<f64>, bool)> = if s.near_limit {
            MU_INITS
                .iter()
                .flat_map(|&mu| directions.iter().map(move |&mirrored| (Some(mu), mirrored)))
                .collect()
        } else {
            vec![(None, false)]
        };
        for (mu_init, mirrored) in variants {
            let variant = Variant {
                mode: Mode::Extended,
                mu_init,
                mirrored,
                scale: None,
                car: Some((car.index, car.overrides(drawn))),
            };
            jobs.push((s.clone(), variant));
        }
    }
    jobs
}

/// The campaign's floors: the band holds mu in >= 95 % of the samples in >= 95 % of the runs.
pub const COVERAGE_SAMPLES: f64 = 0.95;
pub const COVERAGE_RUNS: f64 = 0.95;
pub const COVERAGE_WITHIN_2_SIGMA: f64 = 0.8;
pub const LIMIT_CONVERGENCE_S: f64 = 1.0;
pub const LIMIT_RUNS: f64 = 0.95;
pub const LIMIT_BAND_WIDTH: f64 = 0.1;
/// A run is judged at the limit only if its car got there: peak friction use (|a| / (g mu))
/// at least this. A dispersed car that understeers more than the nominal one may stay
/// below the new road's limit in the mu step, and there no data can say what mu is.
pub const LIMIT_REACHED_USE: f64 = 0.9;
pub const RMSE_VY_MPS: f64 = 0.3;
pub const RMSE_VY_OF_TRIVIAL: f64 = 0.5;
/// Runs that used this much of the friction (peak |a| / (g mu)) end with mu_est at most
/// `OVERSTATED_MU` above the truth in >= `LIMIT_RUNS` of them: a controller reading mu_est
/// must not see grip the road does not have, informed or not.
pub const HIGH_USE: f64 = 0.8;
pub const OVERSTATED_MU: f64 = 0.1;

/// A run of the campaign with the car it drove.
pub struct CarRun<'a> {
    pub car: &'a Car,
    pub run: &'a Run,
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = p * (sorted.len() - 1) as f64;
    let (k, w) = (pos.floor() as usize, pos - pos.floor());
    let next = sorted[(k + 1).min(sorted.len() - 1)];
    sorted[k] + w * (next - sorted[k])
}

fn sorted(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// Per scenario: the figures the docs report and whether its floors hold.
#[derive(Clone, Debug)]
pub struct ScenarioSummary {
    pub scenario: String,
    pub near_limit: bool,
    pub runs: usize,
    pub coverage_min: f64,
    pub coverage_p5: f64,
    pub coverage_median: f64,
    /// share of runs whose coverage is >= `COVERAGE_SAMPLES`
    pub runs_covered: f64,
    /// lowest coverage of a run whose car lies within 2 sigma everywhere (None: no such run)
    pub coverage_within_2_sigma: Option<f64>,
    /// the runs of cars within 2 sigma everywhere: how many, the share of them whose
    /// coverage is >= `COVERAGE_SAMPLES`, and their largest informed-and-wrong share
    pub within_2_sigma_runs: usize,
    pub within_2_sigma_covered: Option<f64>,
    pub within_2_sigma_confidently_wrong_max: Option<f64>,
    pub confidently_wrong_max: f64,
    /// runs of a near-limit scenario whose car reached the limit (`LIMIT_REACHED_USE`)
    pub limit_runs: usize,
    /// of those, the share within +-0.05 within `LIMIT_CONVERGENCE_S`
    pub limit_converged: Option<f64>,
    pub limit_band_width_max: Option<f64>,
    pub limit_band_narrow: Option<f64>,
    /// runs with peak friction use >= `HIGH_USE`, and the share of them whose final mu_est
    /// is at most `OVERSTATED_MU` above the truth (None: no such run)
    pub high_use_runs: usize,
    pub high_use_not_overstated: Option<f64>,
    pub final_error_median: f64,
    pub final_error_worst: f64,
    pub band_width_median: f64,
    pub rmse_vx_max: f64,
    pub rmse_vy_max: f64,
    /// the largest vy RMSE over vy = 0's, over the runs where vy = 0's exceeds `RMSE_VY_MPS`
    /// (0 where none does)
    pub rmse_vy_of_trivial_max: f64,
    pub peak_use_median: f64,
    /// Each side's band and estimate (`Metrics::sides`), None where the runs lack them.
    pub sides: Option<SidesSummary>,
}

/// The sides' figures of one scenario's runs: the share of runs whose worse side's band
/// holds its mu in >= `COVERAGE_SAMPLES` of the samples, the sides' final errors (median
/// over both sides of every run, worst) and the median of the sides' mean band widths.
#[derive(Clone, Debug)]
pub struct SidesSummary {
    pub runs_covered: f64,
    pub final_error_median: f64,
    pub final_error_worst: f64,
    pub band_width_median: f64,
}

fn sides_summary(metrics: &[Metrics]) -> Option<SidesSummary> {
    let sides: Vec<&[SideMetrics; 2]> = metrics.iter().map(|m| m.sides.as_ref()).collect::<Option<_>>()?;
    let n = sides.len() as f64;
    let each = || sides.iter().flat_map(|s| s.iter());
    let finals = sorted(each().map(|s| s.final_mu_error));
    Some(SidesSummary {
        runs_covered: sides
            .iter()
            .filter(|s| s.iter().all(|side| side.band_coverage >= COVERAGE_SAMPLES))
            .count() as f64
            / n,
        final_error_median: percentile(&finals, 0.5),
        final_error_worst: each()
            .map(|s| s.final_mu_error)
            .fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a }),
        band_width_median: percentile(&sorted(each().map(|s| s.mean_band_width)), 0.5),
    })
}

pub fn summarize(runs: &[CarRun]) -> Vec<ScenarioSummary> {
    let mut ids: Vec<String> = runs.iter().map(|r| r.run.scenario.id.clone()).collect();
    ids.dedup();
    let mut seen = std::collections::BTreeSet::new();
    ids.retain(|id| seen.insert(id.clone()));
    ids.iter()
        .map(|id| {
            let these: Vec<&CarRun> = runs.iter().filter(|r| &r.run.scenario.id == id).collect();
            let m = |r: &&CarRun| -> Metrics { r.run.metrics.clone() };
            let metrics: Vec<Metrics> = these.iter().map(m).collect();
            let near_limit = these[0].run.scenario.near_limit;
            let coverage = sorted(metrics.iter().map(|m| m.band_coverage_settled));
            let n = metrics.len() as f64;
            let share = |ok: &dyn Fn(&Metrics) -> bool| metrics.iter().filter(|m| ok(m)).count() as f64 / n;
            let max = |f: &dyn Fn(&Metrics) -> f64| metrics.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
            let within_runs: Vec<&Metrics> = these
                .iter()
                .filter(|r| r.car.max_sigmas() <= 2.0)
                .map(|r| &r.run.metrics)
                .collect();
            let within: Vec<f64> = within_runs.iter().map(|m| m.band_coverage_settled).collect();
            let within_n = within_runs.len();
            let at_limit: Vec<&Metrics> = metrics
                .iter()
                .filter(|m| near_limit && m.peak_friction_use >= LIMIT_REACHED_USE)
                .collect();
            let limit_share = |ok: &dyn Fn(&Metrics) -> bool| {
                (!at_limit.is_empty()).then(|| at_limit.iter().filter(|m| ok(m)).count() as f64 / at_limit.len() as f64)
            };
            let widths = sorted(at_limit.iter().filter_map(|m| m.near_limit_band_width));
            let high_use: Vec<&Metrics> = metrics.iter().filter(|m| m.peak_friction_use >= HIGH_USE).collect();
            let not_overstated = high_use.iter().filter(|m| m.final_mu_error <= OVERSTATED_MU).count();
            let finals = sorted(metrics.iter().map(|m| m.final_mu_error));
            ScenarioSummary {
                scenario: id.clone(),
                near_limit,
                runs: metrics.len(),
                coverage_min: coverage.first().copied().unwrap_or(f64::NAN),
                coverage_p5: percentile(&coverage, 0.05),
                coverage_median: percentile(&coverage, 0.5),
                runs_covered: share(&|m| m.band_coverage_settled >= COVERAGE_SAMPLES),
                coverage_within_2_sigma: within.iter().copied().reduce(f64::min),
                within_2_sigma_runs: within_n,
                within_2_sigma_covered: (within_n > 0)
                    .then(|| within.iter().filter(|&&c| c >= COVERAGE_SAMPLES).count() as f64 / within_n as f64),
                within_2_sigma_confidently_wrong_max: within_runs
                    .iter()
                    .map(|m| m.confidently_wrong_share)
                    .reduce(f64::max),
                confidently_wrong_max: max(&|m| m.confidently_wrong_share),
                limit_runs: at_limit.len(),
                limit_converged: limit_share(&|m| m.mu_convergence_s.is_some_and(|t| t <= LIMIT_CONVERGENCE_S)),
                limit_band_width_max: widths.last().copied(),
                limit_band_narrow: limit_share(&|m| m.near_limit_band_width.is_some_and(|w| w <= LIMIT_BAND_WIDTH)),
                high_use_runs: high_use.len(),
                high_use_not_overstated: (!high_use.is_empty()).then(|| not_overstated as f64 / high_use.len() as f64),
                final_error_median: percentile(&finals, 0.5),
                final_error_worst: metrics
                    .iter()
                    .map(|m| m.final_mu_error)
                    .fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a }),
                band_width_median: percentile(&sorted(metrics.iter().map(|m| m.mean_band_width)), 0.5),
                rmse_vx_max: max(&|m| m.rmse_vx),
                rmse_vy_max: max(&|m| m.rmse_vy),
                // only where vy = 0 is itself off by more than the vy floor: in a straight
                // stop vy = 0 is the truth, and any ratio to it means nothing
                rmse_vy_of_trivial_max: max(&|m| {
                    if m.rmse_vy_trivial > RMSE_VY_MPS {
                        m.rmse_vy / m.rmse_vy_trivial
                    } else {
                        0.0
                    }
                }),
                peak_use_median: percentile(&sorted(metrics.iter().map(|m| m.peak_friction_use)), 0.5),
                sides: sides_summary(&metrics),
            }
        })
        .collect()
}

/// A missed floor: `key` is "<scenario> <floor>", stable across campaign sizes, for the
/// known-miss list; `sentence` says what was measured.
#[derive(Clone, Debug)]
pub struct Miss {
    pub key: String,
    pub sentence: String,
}

/// The floors a scenario misses (empty: all met).
pub fn misses(s: &ScenarioSummary) -> Vec<Miss> {
    let mut out = Vec::new();
    let pct = |x: f64| x * 100.0;
    if s.runs_covered < COVERAGE_RUNS {
        out.push(miss(
            s,
            "coverage-runs",
            format!(
                "{}: the band holds mu in >= {:.0} % of the samples in {:.1} % of the runs (floor {:.0} %)",
                s.scenario,
                pct(COVERAGE_SAMPLES),
                pct(s.runs_covered),
                pct(COVERAGE_RUNS)
            ),
        ));
    }
    if let Some(c) = s.coverage_within_2_sigma.filter(|&c| c < COVERAGE_WITHIN_2_SIGMA) {
        out.push(miss(
            s,
            "coverage-within-2-sigma",
            format!(
                "{}: a car within 2 sigma has coverage {:.1} % (floor {:.0} %)",
                s.scenario,
                pct(c),
                pct(COVERAGE_WITHIN_2_SIGMA)
            ),
        ));
    }
    if s.confidently_wrong_max > 0.0 {
        out.push(miss(s, "informed-and-wrong", format!(
            "{}: mu_informed with |mu_est - mu| > 0.1 and the truth outside the band in {:.2} % of a run's samples (floor 0)",
            s.scenario,
            pct(s.confidently_wrong_max)
        )));
    }
    if s.near_limit && s.limit_runs == 0 {
        out.push(miss(
            s,
            "limit-reached",
            format!(
                "{}: no run reached the limit (peak friction use >= {LIMIT_REACHED_USE}): the scenario judges nothing at the limit",
                s.scenario
            ),
        ));
    }
    if let Some(c) = s.limit_converged.filter(|&c| c < LIMIT_RUNS) {
        out.push(miss(
            s,
            "limit-convergence",
            format!(
                "{}: within 0.05 of mu within {LIMIT_CONVERGENCE_S} s in {:.1} % of the runs that reach the limit (floor {:.0} %)",
                s.scenario,
                pct(c),
                pct(LIMIT_RUNS)
            ),
        ));
    }
    if let Some(c) = s.limit_band_narrow.filter(|&c| c < LIMIT_RUNS) {
        out.push(miss(
            s,
            "limit-band-width",
            format!(
                "{}: band <= {LIMIT_BAND_WIDTH} at the limit in {:.1} % of the runs that reach it (floor {:.0} %)",
                s.scenario,
                pct(c),
                pct(LIMIT_RUNS)
            ),
        ));
    }
    if let Some(c) = s.high_use_not_overstated.filter(|&c| c < LIMIT_RUNS) {
        out.push(miss(
            s,
            "overstated-at-end",
            format!(
                "{}: mu_est ends at most {OVERSTATED_MU} above mu in {:.1} % of the runs that use >= {HIGH_USE} of the friction (floor {:.0} %)",
                s.scenario,
                pct(c),
                pct(LIMIT_RUNS)
            ),
        ));
    }
    if let Some(sides) = s.sides.as_ref().filter(|sides| sides.runs_covered < COVERAGE_RUNS) {
        out.push(miss(
            s,
            "side-coverage-runs",
            format!(
                "{}: both sides' bands hold their mu in >= {:.0} % of the samples in {:.1} % of the runs (floor {:.0} %)",
                s.scenario,
                pct(COVERAGE_SAMPLES),
                pct(sides.runs_covered),
                pct(COVERAGE_RUNS)
            ),
        ));
    }
    if s.rmse_vy_max > RMSE_VY_MPS {
        out.push(miss(
            s,
            "rmse-vy",
            format!(
                "{}: vy RMSE up to {:.3} m/s (floor {RMSE_VY_MPS})",
                s.scenario, s.rmse_vy_max
            ),
        ));
    }
    if s.rmse_vy_of_trivial_max > RMSE_VY_OF_TRIVIAL {
        out.push(miss(
            s,
            "rmse-vy-of-trivial",
            format!(
                "{}: vy RMSE up to {:.2} of the trivial vy = 0 (floor {RMSE_VY_OF_TRIVIAL})",
                s.scenario, s.rmse_vy_of_trivial_max
            ),
        ));
    }
    out
}

fn miss(s: &ScenarioSummary, floor: &str, sentence: String) -> Miss {
    Miss {
        key: format!("{} {floor}", s.scenario),
        sentence,
    }
}

/// The known-miss list: one "<scenario> <floor>" per line, `#` starts a comment (the
/// reason, which every entry needs). Returns the keys.
pub fn parse_known_misses(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect()
}

/// Differences between this campaign's misses and the known ones, as sentences: a miss not
/// on the list, or a listed one that no longer happens (the list must stay current).
pub fn compare_with_known(missed: &[Miss], known: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for m in missed.iter().filter(|m| !known.contains(&m.key)) {
        out.push(format!("NEW: {}", m.sentence));
    }
    for k in known.iter().filter(|k| !missed.iter().any(|m| &m.key == *k)) {
        out.push(format!(
            "GONE: {k} is listed as missed but is met now: remove it from the list"
        ));
    }
    out
}

/// Median over runs of the mean band width in each friction-use bin, with the run count.
pub fn band_width_by_use(runs: &[CarRun]) -> Vec<(f64, Option<f64>, usize)> {
    USE_BINS
        .iter()
        .enumerate()
        .map(|(b, &(centre, _, _))| {
            let widths = sorted(runs.iter().filter_map(|r| r.run.metrics.band_width_by_use[b]));
            let n = widths.len();
            (centre, (n > 0).then(|| percentile(&widths, 0.5)), n)
        })
        .collect()
}

/// One CSV row per run: the car, the scenario and variant, every drawn value, the metrics.
pub fn runs_csv(runs: &[CarRun]) -> String {
    let Some(first) = runs.first() else {
        return String::new();
    };
    let mut out = String::from("car,scenario,variant,max_sigmas");
    for (name, _, _) in &first.car.drawn {
        out += &format!(",{name}");
    }
    out += ",coverage,coverage_from_0.5s,confidently_wrong_share,t_mu_0.05_s,final_mu_error,mean_band_width,\
            near_limit_band_width,rmse_vx_mps,rmse_vy_mps,rmse_vy_trivial_mps,peak_friction_use,lost_control_s,\
            coverage_left,coverage_right,final_mu_error_left,final_mu_error_right\n";
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for r in runs {
        let m = &r.run.metrics;
        out += &format!(
            "{},{},{},{}",
            r.car.index,
            r.run.scenario.id,
            r.run.variant.label(),
            r.car.max_sigmas()
        );
        for (_, value, _) in &r.car.drawn {
            out += &format!(",{value}");
        }
        out += &format!(
            ",{},{},{},{},{},{},{},{},{},{},{},{}",
            m.band_coverage,
            m.band_coverage_settled,
            m.confidently_wrong_share,
            opt(m.mu_convergence_s),
            m.final_mu_error,
            m.mean_band_width,
            opt(m.near_limit_band_width),
            m.rmse_vx,
            m.rmse_vy,
            m.rmse_vy_trivial,
            m.peak_friction_use,
            opt(m.lost_control_s),
        );
        let side = |f: fn(&SideMetrics) -> f64| m.sides.map(|[l, r]| [f(&l), f(&r)]);
        let [cov_l, cov_r] = side(|s| s.band_coverage).map_or([None; 2], |v| v.map(Some));
        let [err_l, err_r] = side(|s| s.final_mu_error).map_or([None; 2], |v| v.map(Some));
        out += &format!(",{},{},{},{}\n", opt(cov_l), opt(cov_r), opt(err_l), opt(err_r));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert_eq!(percentile(&v, 1.0), 5.0);
        assert!((percentile(&v, 0.05) - 1.2).abs() < 1e-12);
    }

    /// A told-wrong car gives every declared quantity, lr with lf, to the observer under
    /// its own name, and a sensor the preset disperses to the plant.
    #[test]
    fn a_told_wrong_draw_goes_to_the_observer_and_the_sensors_stay_the_cars() {
        let car = Car {
            index: 0,
            drawn: vec![
                ("corneringStiffnessFront".into(), 18000.0, -1.0),
                ("mass".into(), 1800.0, 0.9),
                ("lf".into(), 1.3, 1.4),
                ("lr".into(), 1.4, 0.0),
                ("brakeTorqueGain".into(), 1.2, 0.7),
            ],
        };
        let at = |b: &[Binding], name: &str| b.iter().find(|(_, n, _)| n == name).map(|(c, _, _)| c.clone());
        let told = car.overrides(Drawn::Observer);
        assert_eq!(at(&told, "CyFront").as_deref(), Some(OBSERVER));
        assert_eq!(at(&told, "m").as_deref(), Some(OBSERVER));
        assert_eq!(at(&told, "lf").as_deref(), Some(OBSERVER));
        assert_eq!(at(&told, "lr").as_deref(), Some(OBSERVER));
        assert_eq!(at(&told, "brakeTorqueGain").as_deref(), Some(PLANT));
        let dispersed = car.overrides(Drawn::Plant);
        assert!(dispersed.iter().all(|(c, _, _)| c == PLANT));
        assert_eq!(at(&dispersed, "mass").as_deref(), Some(PLANT));
        for s in &DECLARED {
            assert_eq!(observer_name(s.plant), Some(s.observer));
        }
    }
}
