//! Markdown tables of metrics: one row per run for the console and the robustness report,
//! and the summary with both modes side by side and the paper's figure beside them.

use crate::metrics::Metrics;
use crate::runner::Run;
use crate::variant::Mode;
use std::fmt::Write;

fn seconds(value: Option<f64>) -> String {
    value.map_or("never".into(), |s| format!("{s:.2} s"))
}

fn num(value: f64, digits: usize) -> String {
    if value.is_finite() {
        format!("{value:.digits$}")
    } else {
        "n/a".into()
    }
}

fn percent(value: f64) -> String {
    format!("{:.1} %", value * 100.0)
}

/// The convergence time, with the reason when there is none to speak of.
fn convergence(m: &Metrics, unobservable: bool) -> String {
    if unobservable {
        "n/a (held)".into()
    } else {
        seconds(m.mu_convergence_s)
    }
}

pub fn runs_table(runs: &[&Run]) -> String {
    let mut out = String::from(
        "| scenario | variant | t(mu ±0.05) | final mu err | RMSE vx | RMSE vy | max err vx / vy | band coverage | mu_est in band | mean band width | peak friction use | informed | lost control |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for run in runs {
        let m = &run.metrics;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {:+.3} | {} m/s | {} m/s | {} / {} m/s | {} | {} | {} | {} | {} | {} |",
            run.scenario.id,
            run.variant.label(),
            convergence(m, run.scenario.unobservable),
            m.final_mu_error,
            num(m.rmse_vx, 3),
            num(m.rmse_vy, 3),
            num(m.max_error_vx, 2),
            num(m.max_error_vy, 2),
            percent(m.band_coverage),
            percent(m.estimate_in_band),
            num(m.mean_band_width, 3),
            num(m.peak_friction_use, 2),
            percent(m.informed_share),
            m.lost_control_s.map_or("no".into(), |t| format!("at {t:.2} s")),
        );
    }
    out
}

/// Whether a run converged within the time the paper reports for its scenario.
fn reproduced(run: &Run) -> &'static str {
    match (
        run.scenario.paper.as_ref().and_then(|p| p.mu_convergence),
        run.metrics.mu_convergence_s,
    ) {
        (None, _) => "—",
        (Some(paper), Some(t)) if t <= paper => "yes",
        (Some(_), Some(_)) => "slower",
        (Some(_), None) => "no",
    }
}

/// One row per scenario: paper and extended mode side by side, the paper's figure third.
pub fn summary_table(runs: &[Run]) -> String {
    let mut out = String::from(
        "| scenario | peak friction use | t(mu ±0.05) paper | t(mu ±0.05) extended | paper reports | paper's time reproduced (paper / ext) | final mu err paper / ext | RMSE vx paper / ext | RMSE vy paper / ext | band coverage paper / ext | band width paper / ext |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut ids: Vec<&str> = Vec::new();
    for run in runs {
        if !ids.contains(&run.scenario.id.as_str()) {
            ids.push(&run.scenario.id);
        }
    }
    for id in ids {
        let find = |mode| runs.iter().find(|r| r.scenario.id == id && r.variant.mode == mode);
        let (Some(p), Some(e)) = (find(Mode::Paper), find(Mode::Extended)) else {
            continue;
        };
        let (pm, em) = (&p.metrics, &e.metrics);
        let paper = p
            .scenario
            .paper
            .as_ref()
            .map_or("—".into(), |f| match f.mu_convergence {
                Some(s) => format!("{s:.0} s ({})", f.result),
                None => f.result.clone(),
            });
        let unobs = p.scenario.unobservable;
        let _ = writeln!(
            out,
            "| {} {} | {} | {} | {} | {} | {} / {} | {:+.3} / {:+.3} | {} / {} | {} / {} | {} / {} | {} / {} |",
            id,
            p.scenario.title.split(':').next().unwrap_or(""),
            num(em.peak_friction_use, 2),
            convergence(pm, unobs),
            convergence(em, unobs),
            paper,
            reproduced(p),
            reproduced(e),
            pm.final_mu_error,
            em.final_mu_error,
            num(pm.rmse_vx, 3),
            num(em.rmse_vx, 3),
            num(pm.rmse_vy, 3),
            num(em.rmse_vy, 3),
            percent(pm.band_coverage),
            percent(em.band_coverage),
            num(pm.mean_band_width, 2),
            num(em.mean_band_width, 2),
        );
    }
    out
}

/// results/summary.md: what produced it, the side-by-side table, and the per-run details.
pub fn summary_markdown(runs: &[Run], command: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Bench summary\n");
    let _ = writeln!(
        out,
        "Produced by `{command}`: every scenario in both observer modes, from the SSD's parameters"
    );
    let _ = writeln!(
        out,
        "(observer consistent with the plant, mu_init from the FMU), 1 ms communication step.\n"
    );
    let _ = writeln!(
        out,
        "t(mu ±0.05): seconds from the scenario's onset until |mu_est - mu| <= 0.05 for good; \"never\" if it does \
         not stay there until the end of the evaluation window (the run's end, or where |sideslip| > 15 deg). \
         Friction use: peak of low-passed |a| / (mu g) after onset. Band width: mean of mu_upper - mu_lower after onset.\n"
    );
    out += &summary_table(runs);
    let _ = writeln!(out, "\n## Every run\n");
    out += &runs_table(&runs.iter().collect::<Vec<_>>());
    out
}

/// The floor checks of the floor matrix, one row per check that applies.
pub fn floors_markdown(runs: &[Run], findings: &[crate::shortfalls::Finding], command: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Floors: cornering, braking and traction\n\nProduced by `{command}` (extended mode, mu_init 0.5 and 1.0, both turn directions).\n"
    );
    let _ = writeln!(
        out,
        "| scenario | variant | floor | measured | limit | result |\n|---|---|---|---|---|---|"
    );
    for run in runs {
        for check in crate::floors::check(run) {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                run.scenario.id,
                run.variant.label(),
                check.floor.description().replace('|', "\\|"),
                num(check.measured, 3),
                check.limit,
                if check.passed { "met" } else { "**missed**" }
            );
        }
    }
    if !findings.is_empty() {
        let _ = writeln!(out, "\n## Differences from the known-shortfall list\n");
        for finding in findings {
            let _ = writeln!(out, "- {finding}");
        }
    }
    out
}

/// The dispersion campaign's tables: per scenario, and the band width against friction use.
pub fn dispersion_markdown(
    summaries: &[crate::dispersion::ScenarioSummary],
    by_use: &[(f64, Option<f64>, usize)],
    cars: usize,
    seed: u64,
    drawn: crate::dispersion::Drawn,
    command: &str,
) -> String {
    use crate::dispersion as d;
    let pct = |x: f64| format!("{:.1} %", x * 100.0);
    let opt_pct = |x: Option<f64>| x.map_or("—".to_string(), pct);
    let what = match drawn {
        d::Drawn::Plant => {
            "every declared uncertain plant parameter (and the tire curve's curvature, which the observer does not \
             declare) dispersed at once, the observer told the nominal car"
        }
        d::Drawn::Observer => {
            "the nominal car, the observer told every declared parameter (and the tire curve's curvature) off by a \
             draw of its declared spread at once"
        }
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Dispersion campaign\n\nProduced by `{command}`: {cars} cars (seed {seed}), {what}. Coverage: share \
         of the samples from {} s after onset with mu_lower <= mu <= mu_upper. Floors: coverage >= {:.0} % in >= {:.0} % of \
         the runs, >= {:.0} % in every run within 2 sigma, never informed and wrong by > 0.1 outside the band; at the limit \
         within 0.05 in {} s and a band <= {} in >= {:.0} % of the runs that reach it (peak friction use >= {}); where a run uses >= {} \
         of the friction, mu_est ends at most {} above mu in >= {:.0} % of them; vy RMSE <= {} m/s and <= {} of vy = 0's where that exceeds the same.\n",
        crate::metrics::COVERAGE_SETTLING_S,
        d::COVERAGE_SAMPLES * 100.0,
        d::COVERAGE_RUNS * 100.0,
        d::COVERAGE_WITHIN_2_SIGMA * 100.0,
        d::LIMIT_CONVERGENCE_S,
        d::LIMIT_BAND_WIDTH,
        d::LIMIT_RUNS * 100.0,
        d::LIMIT_REACHED_USE,
        d::HIGH_USE,
        d::OVERSTATED_MU,
        d::LIMIT_RUNS * 100.0,
        d::RMSE_VY_MPS,
        d::RMSE_VY_OF_TRIVIAL,
    );
    let _ = writeln!(
        out,
        "| scenario | runs | peak use (median) | coverage lowest / 5th pct / median | runs >= 95 % | lowest within 2 sigma | \
         informed and wrong | within 2 sigma: runs / >= 95 % / informed and wrong | at the limit: runs / t <= 1 s / band <= 0.1 (widest) | \
         final mu err median / worst | use >= 0.8: runs / ends <= mu + 0.1 | band width median | RMSE vx / vy max | vy RMSE / trivial max | floors |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for s in summaries {
        let limit = match (s.limit_converged, s.limit_band_narrow) {
            (Some(c), Some(b)) => format!(
                "{} / {} / {} ({})",
                s.limit_runs,
                pct(c),
                pct(b),
                s.limit_band_width_max.map_or("—".into(), |w| num(w, 3))
            ),
            _ => "—".into(),
        };
        let missed = d::misses(s).len();
        let _ = writeln!(
            out,
            "| {} | {} | {:.2} | {} / {} / {} | {} | {} | {} | {} / {} / {} | {} | {:+.3} / {:+.3} | {} / {} | {:.3} | {:.3} / {:.3} m/s | {:.2} | {} |",
            s.scenario,
            s.runs,
            s.peak_use_median,
            pct(s.coverage_min),
            pct(s.coverage_p5),
            pct(s.coverage_median),
            pct(s.runs_covered),
            opt_pct(s.coverage_within_2_sigma),
            pct(s.confidently_wrong_max),
            s.within_2_sigma_runs,
            opt_pct(s.within_2_sigma_covered),
            opt_pct(s.within_2_sigma_confidently_wrong_max),
            limit,
            s.final_error_median,
            s.final_error_worst,
            s.high_use_runs,
            opt_pct(s.high_use_not_overstated),
            s.band_width_median,
            s.rmse_vx_max,
            s.rmse_vy_max,
            s.rmse_vy_of_trivial_max,
            if missed == 0 {
                "met".to_string()
            } else {
                format!("**{missed} missed**")
            }
        );
    }
    if summaries.iter().any(|s| s.sides.is_some()) {
        let _ = writeln!(
            out,
            "\nEach side's friction (`mu_est_left`/`_right` and their bands against the plant's `mu_left`/`_right`; \
             both sides of every run):\n\n| scenario | runs with both sides >= 95 % | final side mu err median / worst | \
             side band width median |\n|---|---|---|---|"
        );
        for s in summaries {
            if let Some(sides) = &s.sides {
                let _ = writeln!(
                    out,
                    "| {} | {} | {:+.3} / {:+.3} | {:.3} |",
                    s.scenario,
                    pct(sides.runs_covered),
                    sides.final_error_median,
                    sides.final_error_worst,
                    sides.band_width_median
                );
            }
        }
    }
    let _ = writeln!(
        out,
        "\nMedian band width against friction use (mean width of each run's samples in the bin, median over the runs \
         that reached it):\n\n| friction use | median band width | runs |\n|---|---|---|"
    );
    for &(centre, width, n) in by_use {
        let _ = writeln!(
            out,
            "| {centre:.1} | {} | {n} |",
            width.map_or("—".to_string(), |w| num(w, 3))
        );
    }
    out
}
