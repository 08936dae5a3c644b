//! One way of running a scenario: observer mode, initial mu, turn direction, and an
//! observer parameter deliberately off from the plant's. Turns a scenario into the
//! master's experiment.

use crate::master::Experiment;
use crate::metrics::ROLES;
use crate::ssp::{System, Value};
use scenario::Scenario;
use std::collections::BTreeMap;
use std::fmt;

/// The observer component's name in the SSD and its mode parameter (docs/variables.md).
pub const OBSERVER: &str = "Observer";

/// The component that plays the scenario, when the system has one (the ScenarioDriver
/// FMU); a system without it gets the scenario's signals on its inputs from the master.
pub const DRIVER: &str = "Driver";

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Mode {
    Paper,
    Extended,
}

impl Mode {
    pub const BOTH: [Mode; 2] = [Mode::Paper, Mode::Extended];

    /// The `observerMode` enumeration value (paper = 1, extended = 2).
    pub fn value(self) -> i64 {
        match self {
            Mode::Paper => 1,
            Mode::Extended => 2,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Mode::Paper => "paper",
            Mode::Extended => "extended",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A parameter value for one component: (component, variable, value).
pub type Binding = (String, String, Value);

#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub mode: Mode,
    /// Observer's mu_init; None keeps the SSD's / FMU's value.
    pub mu_init: Option<f64>,
    /// Right-hand version of a turn: the steering input negated.
    pub mirrored: bool,
    /// An observer parameter scaled against the value the SSD binds (e.g. ("Cy", 1.2)).
    pub scale: Option<(String, f64)>,
    /// A dispersed car: its number in the campaign and the parameters drawn for it
    /// (component, variable, value), applied after the scenario's.
    pub car: Option<(usize, Vec<Binding>)>,
}

impl Variant {
    pub fn new(mode: Mode) -> Variant {
        Variant {
            mode,
            mu_init: None,
            mirrored: false,
            scale: None,
            car: None,
        }
    }

    /// A short, file-name-safe label: "extended", "extended-mu1.0-right-Cy+20%".
    pub fn label(&self) -> String {
        let mut label = self.mode.name().to_string();
        if let Some(mu) = self.mu_init {
            label += &format!("-mu{mu:.1}");
        }
        if self.mirrored {
            label += "-right";
        }
        if let Some((name, factor)) = &self.scale {
            label += &format!("-{name}{:+.0}%", (factor - 1.0) * 100.0);
        }
        if let Some((index, _)) = &self.car {
            label += &format!("-car{index}");
        }
        label
    }
}

pub struct Options {
    pub step_s: f64,
    /// Overrides the scenario's duration (CI runs short horizons).
    pub duration_s: Option<f64>,
    /// Extra parameter overrides from the command line, applied last.
    pub parameters: Vec<Binding>,
    pub replace: BTreeMap<String, std::path::PathBuf>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            step_s: 1e-3,
            duration_s: None,
            parameters: Vec::new(),
            replace: BTreeMap::new(),
        }
    }
}

/// Names a scaled variant may use for several parameters at once: "Cy" is every tire's
/// cornering stiffness (the observer's deprecated single Cy), front and rear alike.
const GROUPS: [(&str, &[&str]); 1] = [("Cy", &["CyFront", "CyRear"])];

fn members(name: &str) -> Vec<String> {
    GROUPS
        .iter()
        .find(|(group, _)| *group == name)
        .map_or(vec![name.to_string()], |(_, names)| {
            names.iter().map(|n| n.to_string()).collect()
        })
}

/// The value the SSD binds to `component.variable`, which a scaled variant multiplies.
fn bound_value(system: &System, component: &str, variable: &str) -> Result<f64, String> {
    system.bound(component, variable).ok_or(format!(
        "cannot scale {component}.{variable}: the SSD binds no value to it (bind the plant-consistent value there)"
    ))
}

pub fn experiment(
    scenario: &Scenario,
    variant: &Variant,
    system: &System,
    options: &Options,
) -> Result<Experiment, String> {
    if variant.mirrored && !scenario.mirrorable(ROLES.steering) {
        return Err(format!(
            "scenario {} neither steers ({}) nor has a left/right road to mirror",
            scenario.id, ROLES.steering
        ));
    }
    let mut parameters = Vec::new();
    let mut inputs = BTreeMap::new();
    if system.component(DRIVER).is_some() {
        // The driver reads the same file with the same code (crates/scenario).
        let file = std::fs::canonicalize(&scenario.file).unwrap_or_else(|_| scenario.file.clone());
        parameters.push((
            DRIVER.into(),
            "scenarioFile".into(),
            Value::String(file.display().to_string()),
        ));
        parameters.push((DRIVER.into(), "mirror".into(), Value::Boolean(variant.mirrored)));
    } else {
        inputs = if variant.mirrored {
            scenario.mirrored_inputs(ROLES.steering)
        } else {
            scenario.inputs.clone()
        };
    }
    parameters.extend(scenario.parameters.iter().cloned());
    parameters.push((
        OBSERVER.into(),
        "observerMode".into(),
        Value::Integer(variant.mode.value()),
    ));
    if let Some(mu) = variant.mu_init {
        parameters.push((OBSERVER.into(), "mu_init".into(), Value::Real(mu)));
    }
    if let Some((name, factor)) = &variant.scale {
        for member in members(name) {
            let base = bound_value(system, OBSERVER, &member)?;
            parameters.push((OBSERVER.into(), member, Value::Real(base * factor)));
        }
    }
    if let Some((_, drawn)) = &variant.car {
        parameters.extend(drawn.iter().cloned());
    }
    parameters.extend(options.parameters.iter().cloned());
    let stop_s = options.duration_s.unwrap_or(scenario.duration_s);
    if stop_s <= scenario.onset_s {
        return Err(format!(
            "a {stop_s} s run ends before the scenario's onset at {} s: there would be nothing to evaluate",
            scenario.onset_s
        ));
    }
    Ok(Experiment {
        stop_s,
        step_s: options.step_s,
        inputs,
        parameters,
        replace: options.replace.clone(),
    })
}
