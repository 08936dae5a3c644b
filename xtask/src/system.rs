//! What the bench system's .ssp carries besides the SSD and the FMUs: one parameter file
//! (SSV) per scenario, and a short documentation page. Both come from scenarios/*.toml, the
//! files the bench and the ScenarioDriver FMU read, so they cannot disagree with them.

use crate::docs::escape;
use fmi_import::Standard;
use scenario::{Scenario, Value};
use std::fmt::Write;

/// The archive path of a scenario's SSV.
pub fn ssv_path(scenario: &Scenario) -> String {
    format!("resources/scenarios/{}.ssv", scenario.id)
}

/// What a scenario changes against the SSD's bindings, with component-prefixed names
/// ("Driver.scenarioNumber", "Plant.initialSpeed"): the form fmpy's `parameter_set` and a
/// system-level binding take. A scenario without a number is not built into the driver
/// and gets no SSV.
pub fn ssv(scenario: &Scenario) -> Option<String> {
    let number = scenario.number?;
    let mut parameters = vec![("Driver.scenarioNumber".to_string(), Value::Integer(i64::from(number)))];
    parameters.extend(
        scenario
            .parameters
            .iter()
            .map(|(component, variable, value)| (format!("{component}.{variable}"), value.clone())),
    );
    let mut xml = String::new();
    let w = &mut xml;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(w, "<!-- {} -->", escape(&scenario.title)).unwrap();
    writeln!(
        w,
        r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="{}">"#,
        escape(&scenario.id)
    )
    .unwrap();
    writeln!(w, "  <ssv:Parameters>").unwrap();
    for (name, value) in parameters {
        let (kind, text) = match value {
            Value::Real(x) => ("Real", format!("{x:?}")),
            Value::Integer(i) => ("Integer", i.to_string()),
            Value::Boolean(b) => ("Boolean", b.to_string()),
            Value::String(s) => ("String", s),
        };
        writeln!(
            w,
            r#"    <ssv:Parameter name="{}"><ssv:{kind} value="{}"/></ssv:Parameter>"#,
            escape(&name),
            escape(&text)
        )
        .unwrap();
    }
    writeln!(w, "  </ssv:Parameters>\n</ssv:ParameterSet>").unwrap();
    Some(xml)
}

/// documentation/index.html of the .ssp: what the system is, the scenarios, how to run it.
pub fn index_html(scenarios: &[Scenario], standard: Standard) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>ObserverBench</title>\n\
<style>body{font-family:sans-serif;max-width:75em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left}</style>\n\
</head>\n<body>\n<h1>ObserverBench</h1>\n\
<p>A closed SSP 1.0 system of three @STANDARD@ Co-Simulation FMUs: <code>Driver</code> (ScenarioDriver) plays a driving \
scenario into <code>Plant</code> (VehiclePlant, a two-track vehicle with Magic Formula tires), whose sensor signals drive \
<code>Observer</code> (VelocityFrictionObserver), which estimates vx, vy and the tire-road friction mu with an honest band. \
Step 1 ms (the OMSimulator annotation and the Open Simulation Platform annotation in the DefaultExperiment say so); \
the default scenario is the J-turn (5.4), 10 s.</p>\n\
<h2>Scenarios</h2>\n<p>Choose one by binding <code>Driver.scenarioNumber</code>, or apply its parameter file, \
which also sets what the scenario changes in the plant:</p>\n\
<table>\n<tr><th>scenarioNumber</th><th>id</th><th>parameter file</th><th>stop time</th><th>what happens</th></tr>\n",
    );
    for s in scenarios.iter().filter(|s| s.number.is_some()) {
        writeln!(
            html,
            "<tr><td>{}</td><td>{}</td><td><code>{}</code></td><td>{} s</td><td>{}</td></tr>",
            s.number.unwrap_or_default(),
            escape(&s.id),
            ssv_path(s),
            s.duration_s,
            escape(&s.title)
        )
        .unwrap();
    }
    html = html.replace("@STANDARD@", standard.name());
    if standard == Standard::Fmi3 {
        html.push_str(
            "</table>\n<h2>Running it</h2>\n<ul>\n\
<li>The bench of the repository: <code>bench --fmi 3</code> (or <code>--ssp fmu/fmi3/ObserverBench.ssp</code>); it gives \
the same outputs, bit for bit, as the FMI 2.0 system <code>fmu/ObserverBench.ssp</code>.</li>\n\
<li>fmpy 0.3 (simulate_ssp) and libcosim (libcosimpy 0.0.6) run SSP systems of FMI 1.0 and 2.0 FMUs only: use <code>fmu/ObserverBench.ssp</code> there, \
or the FMI 3.0 FMUs one by one (fmpy's <code>simulate_fmu</code>).</li>\n</ul>\n</body>\n</html>\n",
        );
        return html;
    }
    html.push_str(
        "</table>\n<h2>Running it</h2>\n<ul>\n\
<li>fmpy: <code>simulate_ssp(\"ObserverBench.ssp\", stop_time=10, step_size=1e-3)</code>; for another scenario pass \
<code>parameter_set=read_ssv(\"ObserverBench.ssp\", resource=\"resources/scenarios/5.3.ssv\")</code>. fmpy 0.3.32 does \
not apply the SSD's bindings: the FMUs run with their own defaults, which for the plant are the bound values.</li>\n\
<li>libcosim: <code>CosimExecution.from_ssp_file(ssp_path=\"ObserverBench.ssp\", step_size=1_000_000)</code>; another \
scenario by <code>integer_initial_value</code> / <code>real_initial_value</code> of the file's parameters. libcosim does not \
load FMI 2.0 Enumeration variables, so the observer's <code>tireCurve</code> binding is not applied there.</li>\n\
<li>OMSimulator: <code>OMSimulator --stopTime=10 ObserverBench.ssp</code>.</li>\n</ul>\n</body>\n</html>\n",
    );
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_ssv_holds_the_driver_number_and_the_scenario_parameters() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
        let noise = Scenario::find(&dir, "5.5").unwrap();
        let xml = ssv(&noise).unwrap();
        assert!(
            xml.contains(r#"<ssv:Parameter name="Driver.scenarioNumber"><ssv:Integer value="5"/>"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<ssv:Parameter name="Plant.noiseSeed"><ssv:Integer value="1"/>"#),
            "{xml}"
        );
        assert!(
            xml.contains(r#"<ssv:Parameter name="Plant.noisePeakFraction"><ssv:Real value="0.03"/>"#),
            "{xml}"
        );
        assert_eq!(ssv_path(&noise), "resources/scenarios/5.5.ssv");
    }
}
