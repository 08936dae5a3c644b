//! Every scenario against its floors (the turns', and the braking and traction ones'), in extended mode from mu_hat(0) = 0.5 and 1.0
//! and in both turn directions. A missed floor is not hidden: it must be listed, with the
//! value measured and the reason, in crates/bench/known-shortfalls.toml, and this test
//! fails if a miss appears, grows beyond its recorded value, or disappears.

mod common;

use bench::floors::check;
use bench::shortfalls::{Judged, List};
use bench::sweep::{default_threads, floor_jobs, run_jobs};
use bench::variant::Options;

#[test]
fn floors_match_the_known_shortfall_list() {
    let digests = floors_match("crates/bench/known-shortfalls.toml", &Options::default());
    outputs_match_the_recorded_digests(digests);
}

/// The same floor matrix on a production car's sensors (`sensors/production-esc.toml`:
/// body roll and pitch, vibration, drift, torque estimates, tone wheels, CAN timing, and
/// what the observer is told of them), against its own list.
#[test]
fn floors_on_production_sensors_match_their_shortfall_list() {
    let preset = scenario::ParameterFile::load(&common::workspace().join(PRODUCTION_SENSORS)).unwrap();
    let options = Options {
        parameters: preset.parameters,
        ..Options::default()
    };
    floors_match("crates/bench/known-shortfalls-production-esc.toml", &options);
}

const PRODUCTION_SENSORS: &str = "sensors/production-esc.toml";

/// Runs the floor matrix with `options` and compares its misses with the list at
/// `list` (workspace-relative); returns the runs' output digests.
fn floors_match(list: &str, options: &Options) -> Vec<String> {
    let ssp = common::ssp();
    let jobs = floor_jobs(&common::scenarios());
    // the recordings are dropped after each run: their digests are taken on the way
    let digests = std::sync::Mutex::new(Vec::new());
    let runs = run_jobs(&ssp, &jobs, options, default_threads(), &|_| false, &|_, _, run| {
        digests.lock().unwrap().push(bench::digest::line(run))
    })
    .unwrap();
    let checks: Vec<_> = runs.iter().map(check).collect();
    let judged: Vec<Judged> = runs
        .iter()
        .zip(&checks)
        .flat_map(|(run, cs)| {
            cs.iter().map(|c| Judged {
                scenario: &run.scenario.id,
                variant: run.variant.label(),
                check: c,
            })
        })
        .collect();
    // Every run of the matrix is judged on at least coverage and both RMSE floors.
    assert!(
        checks.iter().all(|c| c.len() >= 4),
        "a run was judged on too few floors"
    );
    let near_limit = judged
        .iter()
        .filter(|j| j.check.floor == bench::floors::Floor::NearLimitConvergence)
        .count();
    assert!(
        near_limit >= 8,
        "5.3 and the mu step must be judged at the limit (got {near_limit} checks)"
    );

    let list_path = common::workspace().join(list);
    let list = List::load(&list_path).unwrap();
    assert!(
        list.shortfalls.iter().all(|s| !s.reason.trim().is_empty()),
        "every known shortfall needs a reason"
    );
    for j in judged.iter().filter(|j| !j.check.passed) {
        eprintln!(
            "known shortfall: {} [{}] {}: {:.4} vs {}",
            j.scenario,
            j.variant,
            j.check.floor.name(),
            j.check.measured,
            j.check.limit
        );
    }
    let findings = list.compare(&judged);
    let report: Vec<String> = findings.iter().map(ToString::to_string).collect();
    assert!(
        findings.is_empty(),
        "the floors moved against {}:\n{}\n(re-measure with `bench floors --write-shortfalls` and give every entry a reason)",
        list_path.display(),
        report.join("\n")
    );
    digests.into_inner().unwrap()
}

/// Where: one line per run of the floor matrix, `scenario variant digest`.
const DIGESTS: &str = "crates/bench/known-output-digests.txt";

/// A refactoring that means to change nothing must change no bit of any recorded signal
/// (driver, plant and observer, every sample) of the floor matrix: each run's digest
/// (`bench::digest`) is compared with the list in `DIGESTS`. A change that means to move
/// the outputs records the new digests with `BENCH_WRITE_DIGESTS=1`.
fn outputs_match_the_recorded_digests(mut measured: Vec<String>) {
    measured.sort();
    let path = common::workspace().join(DIGESTS);
    if std::env::var_os("BENCH_WRITE_DIGESTS").is_some() {
        std::fs::write(&path, measured.join("\n") + "\n").unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&path).unwrap_or_default();
    let recorded: Vec<&str> = recorded.lines().collect();
    let changed: Vec<&String> = measured.iter().filter(|m| !recorded.contains(&m.as_str())).collect();
    assert!(
        changed.is_empty() && recorded.len() == measured.len(),
        "{} of {} runs' outputs differ from {DIGESTS} (first: {:?}); if the change means to move them, \
         record them with `BENCH_WRITE_DIGESTS=1 cargo test --release -p bench --test floors`",
        changed.len().max(recorded.len().abs_diff(measured.len())),
        measured.len(),
        changed.first()
    );
}

/// Plant and observer are symmetric, and so must the master be: without sensor noise a
/// right-hand turn scores exactly like the left-hand one.
#[test]
fn mirrored_turns_score_like_the_originals() {
    let ssp = common::ssp();
    let noiseless: Vec<_> = common::scenarios()
        .into_iter()
        .filter(|s| {
            !s.parameters
                .iter()
                .any(|(_, name, v)| name == "noisePeakFraction" && v.as_f64().is_some_and(|x| x > 0.0))
        })
        .collect();
    let jobs: Vec<_> = floor_jobs(&noiseless)
        .into_iter()
        .filter(|(_, v)| v.mu_init == Some(0.5))
        .collect();
    let runs = run_jobs(
        &ssp,
        &jobs,
        &Options::default(),
        default_threads(),
        &|_| false,
        &|_, _, _| {},
    )
    .unwrap();
    let mut pairs = 0;
    for left in runs.iter().filter(|r| !r.variant.mirrored) {
        let Some(right) = runs
            .iter()
            .find(|r| r.variant.mirrored && r.scenario.id == left.scenario.id)
        else {
            continue;
        };
        pairs += 1;
        let (a, b) = (&left.metrics, &right.metrics);
        for (name, x, y) in [
            ("final mu error", a.final_mu_error, b.final_mu_error),
            ("RMSE vx", a.rmse_vx, b.rmse_vx),
            ("RMSE vy", a.rmse_vy, b.rmse_vy),
            ("band coverage", a.band_coverage, b.band_coverage),
            ("peak friction use", a.peak_friction_use, b.peak_friction_use),
        ] {
            assert!(
                (x - y).abs() <= 1e-6 * x.abs().max(1.0),
                "{}: {name} left {x} vs right {y}",
                left.scenario.id
            );
        }
    }
    assert!(pairs >= 7, "only {pairs} turns were mirrored");
}

/// The robustness matrix reaches the observer: every turn gets each mismatched parameter
/// (Cy, m, Iz, the tire curve's C and E) at ±20 % in both modes, and a mismatched parameter
/// changes the estimate (the override is not lost).
#[test]
fn robustness_variants_change_the_observer_only() {
    let scenarios = common::scenarios();
    let jobs = bench::sweep::robustness_jobs(&scenarios);
    let turns = scenarios
        .iter()
        .filter(|s| s.steers(bench::metrics::ROLES.steering))
        .count();
    let floor_runs = floor_jobs(&scenarios).len();
    assert_eq!(
        jobs.len(),
        2 * (floor_runs + turns * 2 * bench::sweep::MISMATCHED.len())
    );

    let ssp = common::ssp();
    let s53 = scenarios.iter().find(|s| s.id == "5.3").unwrap().clone();
    let base = bench::variant::Variant::new(bench::variant::Mode::Extended);
    let stiff = bench::variant::Variant {
        scale: Some(("Cy".into(), 1.2)),
        car: None,
        ..base.clone()
    };
    let sharper = bench::variant::Variant {
        scale: Some(("mfShape".into(), 1.2)),
        car: None,
        ..base.clone()
    };
    let options = Options {
        duration_s: Some(2.5),
        ..Options::default()
    };
    let runs = run_jobs(
        &ssp,
        &[(s53.clone(), base), (s53.clone(), stiff), (s53, sharper)],
        &options,
        2,
        &|_| true,
        &|_, _, _| {},
    )
    .unwrap();
    let (a, b) = (&runs[0].recording, &runs[1].recording);
    assert_eq!(
        a.require("Plant.vy").unwrap(),
        b.require("Plant.vy").unwrap(),
        "the plant must not see the change"
    );
    assert_ne!(
        a.require("Observer.vy_est").unwrap(),
        b.require("Observer.vy_est").unwrap(),
        "Cy +20 % had no effect"
    );
    let c = &runs[2].recording;
    assert_eq!(a.require("Plant.vy").unwrap(), c.require("Plant.vy").unwrap());
    assert_ne!(
        a.require("Observer.mu_est").unwrap(),
        c.require("Observer.mu_est").unwrap(),
        "the tire curve's C +20 % had no effect (is the SSD's tireCurve the Magic Formula?)"
    );
}
