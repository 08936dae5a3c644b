//! One scenario in one variant: simulate, evaluate, and write the run's CSV and PNG.

use crate::master::{Failure, Timing, simulate};
use crate::metrics::{Metrics, evaluate};
use crate::record::Recording;
use crate::ssp::Ssp;
use crate::variant::{Options, Variant, experiment};
use scenario::Scenario;
use std::path::{Path, PathBuf};

pub struct Run {
    pub scenario: Scenario,
    pub variant: Variant,
    pub recording: Recording,
    pub metrics: Metrics,
    pub timing: Timing,
}

pub fn run(ssp: &Ssp, scenario: &Scenario, variant: &Variant, options: &Options) -> Result<Run, Failure> {
    let context = format!("scenario {} ({})", scenario.id, variant.label());
    let setup = |e: String| Failure::Setup(format!("{context}: {e}"));
    let experiment = experiment(scenario, variant, &ssp.system, options).map_err(setup)?;
    let outcome = simulate(ssp, &experiment).map_err(|e| e.context(&context))?;
    // A recording without a signal the evaluation needs means the system does not fit the bench.
    let metrics = evaluate(&outcome.recording, scenario).map_err(setup)?;
    Ok(Run {
        scenario: scenario.clone(),
        variant: variant.clone(),
        recording: outcome.recording,
        metrics,
        timing: outcome.timing,
    })
}

/// File-name-safe form of an id or label: "5.4" stays, "Cy+20%" becomes "Cy+20pct",
/// anything else outside [A-Za-z0-9.+-] becomes '-'.
pub fn slug(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '%' => "pct".to_string(),
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+') => c.to_string(),
            _ => "-".to_string(),
        })
        .collect()
}

impl Run {
    /// Writes `<dir>/<scenario>/<variant>.csv` and `.png`; returns both paths.
    pub fn write(&self, dir: &Path, plot: bool) -> Result<Vec<PathBuf>, String> {
        let folder = dir.join(slug(&self.scenario.id));
        std::fs::create_dir_all(&folder).map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
        // Not Path::with_extension: a label like "extended-mu1.0" would lose its ".0".
        let stem = slug(&self.variant.label());
        let csv = folder.join(format!("{stem}.csv"));
        self.recording.write_csv(&csv)?;
        let mut written = vec![csv];
        if plot {
            let png = folder.join(format!("{stem}.png"));
            let title = format!(
                "{} [{}]: {}",
                self.scenario.id,
                self.variant.label(),
                self.scenario.title
            );
            let mut markers = vec![(self.metrics.onset_s, " onset".to_string())];
            if let Some(t) = self.metrics.lost_control_s {
                markers.push((t, " control lost".to_string()));
            }
            crate::plot::write_png(&self.recording, &title, &markers, &png)?;
            written.push(png);
        }
        Ok(written)
    }
}
