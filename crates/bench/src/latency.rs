//! Step latency: what a real-time master pays per communication step for each component
//! (read its outputs, set its inputs, fmi2DoStep), over many steps of a scenario, as the
//! percentiles a HIL bench budgets with. The worst step matters there, not the mean.

use crate::master::Failure;
use crate::runner::run;
use crate::ssp::Ssp;
use crate::variant::{Options, Variant};
use scenario::Scenario;

/// Step-time percentiles of one component in one scenario, in ns.
#[derive(Clone, Debug, PartialEq)]
pub struct Latency {
    pub scenario: String,
    pub component: String,
    pub steps: usize,
    pub p50_ns: u32,
    pub p99_ns: u32,
    pub p999_ns: u32,
    pub max_ns: u32,
}

/// The value below which a share `q` of the samples lie (nearest rank); `sorted` ascending
/// and not empty.
fn percentile(sorted: &[u32], q: f64) -> u32 {
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

impl Latency {
    /// Percentiles of `step_ns` (any order).
    pub fn of(scenario: &str, component: &str, mut step_ns: Vec<u32>) -> Option<Latency> {
        if step_ns.is_empty() {
            return None;
        }
        step_ns.sort_unstable();
        Some(Latency {
            scenario: scenario.to_string(),
            component: component.to_string(),
            steps: step_ns.len(),
            p50_ns: percentile(&step_ns, 0.5),
            p99_ns: percentile(&step_ns, 0.99),
            p999_ns: percentile(&step_ns, 0.999),
            max_ns: step_ns[step_ns.len() - 1],
        })
    }
}

/// Runs `scenario` (extended mode) back to back until every component has made at least
/// `steps` steps, and returns each component's percentiles. Each run starts from a fresh
/// instance, so the first steps after initialization (cold caches) are part of the sample.
pub fn measure(ssp: &Ssp, scenario: &Scenario, options: &Options, steps: usize) -> Result<Vec<Latency>, Failure> {
    let variant = Variant::new(crate::variant::Mode::Extended);
    let mut per_component: Vec<(String, Vec<u32>)> = Vec::new();
    while per_component.first().is_none_or(|(_, ns)| ns.len() < steps) {
        let outcome = run(ssp, scenario, &variant, options)?;
        if outcome.timing.components.is_empty() {
            return Err(Failure::Setup(format!(
                "scenario {}: the system has no components",
                scenario.id
            )));
        }
        if per_component.is_empty() {
            per_component = outcome
                .timing
                .components
                .iter()
                .map(|c| (c.name.clone(), Vec::with_capacity(steps + c.step_ns.len())))
                .collect();
        }
        for (collected, component) in per_component.iter_mut().zip(&outcome.timing.components) {
            if component.step_ns.is_empty() {
                return Err(Failure::Run(format!(
                    "scenario {}: component {} made no steps",
                    scenario.id, component.name
                )));
            }
            collected.1.extend_from_slice(&component.step_ns);
        }
    }
    Ok(per_component
        .into_iter()
        .filter_map(|(name, ns)| Latency::of(&scenario.id, &name, ns))
        .collect())
}

/// A Markdown table of the results, one row per scenario and component.
pub fn table(results: &[Latency]) -> String {
    let mut out =
        String::from("| scenario | component | steps | p50 | p99 | p99.9 | max |\n|---|---|---|---|---|---|---|\n");
    for r in results {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.scenario,
            r.component,
            r.steps,
            format_ns(r.p50_ns),
            format_ns(r.p99_ns),
            format_ns(r.p999_ns),
            format_ns(r.max_ns)
        ));
    }
    out
}

fn format_ns(ns: u32) -> String {
    if ns < 10_000 {
        format!("{ns} ns")
    } else if ns < 10_000_000 {
        format!("{:.1} us", f64::from(ns) / 1e3)
    } else {
        format!("{:.1} ms", f64::from(ns) / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_by_nearest_rank() {
        // 1..=1000 ns: p50 is the 500th value, p99 the 990th, p99.9 the 999th
        let samples: Vec<u32> = (1..=1000).rev().collect();
        let l = Latency::of("s", "c", samples).expect("samples");
        assert_eq!((l.p50_ns, l.p99_ns, l.p999_ns, l.max_ns), (500, 990, 999, 1000));
        assert_eq!(l.steps, 1000);
        // one sample: every percentile is it
        let l = Latency::of("s", "c", vec![7]).expect("one sample");
        assert_eq!((l.p50_ns, l.p999_ns, l.max_ns), (7, 7, 7));
        assert!(Latency::of("s", "c", Vec::new()).is_none());
    }

    #[test]
    fn the_table_has_a_row_per_result_in_readable_units() {
        let l = Latency::of("5.4", "Observer", vec![500, 20_000, 30_000_000]).expect("samples");
        let t = table(&[l]);
        assert!(
            t.contains("| 5.4 | Observer | 3 | 20.0 us | 30.0 ms | 30.0 ms | 30.0 ms |"),
            "{t}"
        );
    }
}
