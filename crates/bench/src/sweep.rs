//! Many runs at once: the run matrices (summary, floors, robustness) and a small thread
//! pool to work through them. Every run loads its own FMU instances, so runs share nothing
//! but the read-only system description.

use crate::master::Failure;
use crate::metrics::ROLES;
use crate::runner::{Run, run};
use crate::ssp::Ssp;
use crate::variant::{Mode, Options, Variant};
use scenario::Scenario;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

pub type Job = (Scenario, Variant);

/// Initial friction estimates the floors must hold from.
pub const MU_INITS: [f64; 2] = [0.5, 1.0];
/// Observer parameters the robustness runs put off by ±20 % against the plant's: the
/// vehicle data the user gives and the shape of the tire curve (C, E of the Magic Formula).
pub const MISMATCHED: [&str; 5] = ["Cy", "m", "Iz", "mfShape", "mfCurvature"];
pub const MISMATCH: f64 = 0.2;

/// Both modes of every scenario, as the scenario and the SSD define them.
pub fn summary_jobs(scenarios: &[Scenario]) -> Vec<Job> {
    scenarios
        .iter()
        .flat_map(|s| Mode::BOTH.map(|mode| (s.clone(), Variant::new(mode))))
        .collect()
}

/// The runs the floors are judged on: extended mode, mu_hat(0) = 0.5 and 1.0, and both
/// turn directions where the scenario steers.
pub fn floor_jobs(scenarios: &[Scenario]) -> Vec<Job> {
    let mut jobs = Vec::new();
    for s in scenarios {
        let directions: &[bool] = if s.mirrorable(ROLES.steering) {
            &[false, true]
        } else {
            &[false]
        };
        for &mu_init in &MU_INITS {
            for &mirrored in directions {
                let variant = Variant {
                    mode: Mode::Extended,
                    mu_init: Some(mu_init),
                    mirrored,
                    scale: None,
                    car: None,
                };
                jobs.push((s.clone(), variant));
            }
        }
    }
    jobs
}

/// The floor matrix plus, for both modes, each mismatched observer parameter at ±20 %.
pub fn robustness_jobs(scenarios: &[Scenario]) -> Vec<Job> {
    let mut jobs = Vec::new();
    for mode in Mode::BOTH {
        for (s, mut variant) in floor_jobs(scenarios) {
            variant.mode = mode;
            jobs.push((s, variant));
        }
        for s in scenarios.iter().filter(|s| s.steers(ROLES.steering)) {
            for name in MISMATCHED {
                for factor in [1.0 - MISMATCH, 1.0 + MISMATCH] {
                    let variant = Variant {
                        mode,
                        mu_init: None,
                        mirrored: false,
                        scale: Some((name.into(), factor)),
                        car: None,
                    };
                    jobs.push((s.clone(), variant));
                }
            }
        }
    }
    jobs
}

/// Runs `jobs` on `threads` workers, in any order, returning the runs in job order.
/// `progress(done, total, run)` is called after each run finishes; `keep` decides whether a
/// run's recording is kept (a 10 s run records about 6 MB).
pub fn run_jobs(
    ssp: &Ssp,
    jobs: &[Job],
    options: &Options,
    threads: usize,
    keep: &(dyn Fn(&Run) -> bool + Sync),
    progress: &(dyn Fn(usize, usize, &Run) + Sync),
) -> Result<Vec<Run>, Failure> {
    let slots = run_each(ssp, jobs, options, threads, true, keep, progress)?;
    let mut runs = Vec::with_capacity(jobs.len());
    for slot in slots {
        runs.push(slot?);
    }
    Ok(runs)
}

/// Like `run_jobs`, but every job's own result, in job order: a campaign keeps going past
/// a run that fails and reports it (`stop_on_error` false).
pub fn run_jobs_each(
    ssp: &Ssp,
    jobs: &[Job],
    options: &Options,
    threads: usize,
    keep: &(dyn Fn(&Run) -> bool + Sync),
    progress: &(dyn Fn(usize, usize, &Run) + Sync),
) -> Result<Vec<Result<Run, Failure>>, Failure> {
    run_each(ssp, jobs, options, threads, false, keep, progress)
}

fn run_each(
    ssp: &Ssp,
    jobs: &[Job],
    options: &Options,
    threads: usize,
    stop_on_error: bool,
    keep: &(dyn Fn(&Run) -> bool + Sync),
    progress: &(dyn Fn(usize, usize, &Run) + Sync),
) -> Result<Vec<Result<Run, Failure>>, Failure> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Run, Failure>>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1).min(jobs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((scenario, variant)) = jobs.get(i) else { break };
                    let mut result = run(ssp, scenario, variant, options);
                    if let Ok(run) = &mut result {
                        progress(done.fetch_add(1, Ordering::Relaxed) + 1, jobs.len(), run);
                        if !keep(run) {
                            run.recording = Default::default();
                        }
                    }
                    let failed = result.is_err();
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(result);
                    }
                    if failed && stop_on_error {
                        // Stop handing out work: the first error is what the user needs.
                        next.store(jobs.len(), Ordering::Relaxed);
                    }
                }
            });
        }
    });
    let slots = results
        .into_inner()
        .map_err(|_| Failure::Run("a worker thread panicked".into()))?;
    let mut runs = Vec::with_capacity(jobs.len());
    for slot in slots {
        match slot {
            Some(Err(e)) if stop_on_error => return Err(e),
            Some(result) => runs.push(result),
            None => {}
        }
    }
    if runs.len() < jobs.len() {
        return Err(Failure::Run("a run did not finish".into()));
    }
    Ok(runs)
}

/// Worker threads to use: the machine's cores, at most 4 (each run is single-threaded).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).min(4)
}
