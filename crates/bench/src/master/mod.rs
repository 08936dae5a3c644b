//! The co-simulation master: fixed communication step, Jacobi exchange.
//!
//! At each communication point t_k every component's outputs are read, recorded, and
//! copied to the inputs they are connected to; then every component steps [t_k, t_k + h]
//! with those inputs held. Jacobi (rather than Gauss-Seidel) makes the result independent
//! of the order in which the SSD lists its components, which is what lets any master that
//! follows the same rule (tests/python/ssp_master.py) reproduce a run exactly; for the
//! observer it is also the physical picture: an ECU samples its sensors at t_k and
//! integrates forward.

pub mod component;
mod wiring;

use crate::record::Recording;
use crate::ssp::{Ssp, Value};
use component::{Exchange, Fmu, Instance};
use scenario::Signal;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};
pub use wiring::Wiring;
use wiring::{Group, wire};

#[derive(Clone, Debug)]
pub struct Experiment {
    pub stop_s: f64,
    pub step_s: f64,
    /// Signals played into the system's input connectors, by connector name. A system
    /// input without a signal keeps the start value of the inputs it drives.
    pub inputs: BTreeMap<String, Signal>,
    /// (component, variable, value), applied after the SSD's bindings, so they win.
    pub parameters: Vec<(String, String, Value)>,
    /// Use this .fmu instead of the archive's for the named component.
    pub replace: BTreeMap<String, PathBuf>,
}

/// Wall time of a run: setting up (unpacking, loading, instantiating, initializing), and
/// within the communication loop the time inside each component's FMI calls (doStep and
/// the exchange).
#[derive(Clone, Debug, Default)]
pub struct Timing {
    pub setup: Duration,
    pub components: Vec<ComponentTiming>,
    pub total: Duration,
}

/// One component's time inside its FMI calls during the communication loop.
#[derive(Clone, Debug, Default)]
pub struct ComponentTiming {
    pub name: String,
    pub busy: Duration,
    /// Per communication step, in ns: reading the outputs at t_k, setting the inputs and
    /// fmi2DoStep to t_k + h, i.e. what a real-time master pays for the component per step
    /// (saturating at u32::MAX, 4.3 s).
    pub step_ns: Vec<u32>,
}

impl Timing {
    /// The master's own share of the loop: signal evaluation, copying, recording.
    pub fn master(&self) -> Duration {
        self.total
            .saturating_sub(self.setup)
            .saturating_sub(self.components.iter().map(|c| c.busy).sum())
    }
}

/// Why a simulation failed. Everything up to the end of initialization is `Setup` (the
/// system, the experiment or the FMUs do not fit together: fix the input); a failure while
/// stepping is `Run` (an FMU refused to go on).
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    Setup(String),
    Run(String),
}

impl Failure {
    pub fn message(&self) -> &str {
        match self {
            Failure::Setup(m) | Failure::Run(m) => m,
        }
    }

    /// The same failure with `context: ` in front of its message.
    pub fn context(self, context: &str) -> Failure {
        match self {
            Failure::Setup(m) => Failure::Setup(format!("{context}: {m}")),
            Failure::Run(m) => Failure::Run(format!("{context}: {m}")),
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

pub struct Outcome {
    pub recording: Recording,
    pub timing: Timing,
}

struct Member {
    name: String,
    instance: Instance,
    ports: wiring::Ports,
    busy: Duration,
    step_ns: Vec<u32>,
}

/// Runs the experiment on the system of `ssp`. Errors say which component and time failed.
pub fn simulate(ssp: &Ssp, experiment: &Experiment) -> Result<Outcome, Failure> {
    let started = Instant::now();
    let (mut members, wiring, signals) = set_up(ssp, experiment).map_err(Failure::Setup)?;
    let setup = started.elapsed();
    // Initialization calls are setup, not loop time.
    members.iter_mut().for_each(|m| m.busy = Duration::ZERO);
    let recording = step(&mut members, &wiring, &signals, experiment).map_err(Failure::Run)?;
    for member in &mut members {
        let _ = member.instance.terminate();
    }
    let timing = Timing {
        setup,
        components: members
            .iter_mut()
            .map(|m| ComponentTiming {
                name: m.name.clone(),
                busy: m.busy,
                step_ns: std::mem::take(&mut m.step_ns),
            })
            .collect(),
        total: started.elapsed(),
    };
    Ok(Outcome { recording, timing })
}

type Prepared<'a> = (Vec<Member>, Wiring, Vec<Option<&'a Signal>>);

/// Loads, wires, parameterizes and initializes every component.
fn set_up<'a>(ssp: &Ssp, experiment: &'a Experiment) -> Result<Prepared<'a>, String> {
    let system = &ssp.system;
    step_count(experiment)?;
    for name in experiment.inputs.keys() {
        if !system.connectors.iter().any(|c| &c.name == name) {
            let known: Vec<&str> = system.connectors.iter().map(|c| c.name.as_str()).collect();
            return Err(format!(
                "the system has no input \"{name}\" (it has: {})",
                known.join(", ")
            ));
        }
    }
    for name in experiment.replace.keys() {
        if system.component(name).is_none() {
            return Err(format!("cannot replace \"{name}\": the system has no such component"));
        }
    }
    let mut fmus = Vec::new();
    for (i, component) in system.components.iter().enumerate() {
        let path = experiment
            .replace
            .get(&component.name)
            .cloned()
            .unwrap_or_else(|| ssp.fmu_path(i));
        let fmu = Fmu::open(&path).map_err(|e| format!("component \"{}\": {e}", component.name))?;
        fmus.push(fmu);
    }
    let mut wiring = wire(system, &fmus)?;
    let signals: Vec<Option<&Signal>> = wiring.slot_names[..wiring.system_inputs]
        .iter()
        .map(|name| experiment.inputs.get(name))
        .collect();
    // A system input the experiment does not play must not overwrite the start values of
    // the inputs it feeds with the bus's 0.
    wiring.drop_unplayed_inputs(&signals.iter().map(Option::is_some).collect::<Vec<_>>());

    let mut members = Vec::new();
    for (i, (component, fmu)) in system.components.iter().zip(&fmus).enumerate() {
        let mut instance = fmu.instantiate(&component.name)?;
        let fail = |e: String| format!("component \"{}\": {e}", component.name);
        let overrides = experiment.parameters.iter().filter(|(c, _, _)| c == &component.name);
        for (name, value) in component
            .parameters
            .iter()
            .map(|(n, v)| (n, v))
            .chain(overrides.map(|(_, n, v)| (n, v)))
        {
            set_parameter(&mut instance, fmu, name, value)
                .map_err(|e| format!("component \"{}\": {e}", component.name))?;
        }
        instance.enter_initialization(experiment.stop_s).map_err(fail)?;
        members.push(Member {
            name: component.name.clone(),
            instance,
            ports: wiring.ports[i].clone(),
            busy: Duration::ZERO,
            step_ns: Vec::new(),
        });
    }

    let mut bus = initial_bus(&wiring);
    // Inputs are set once inside initialization mode so that the FMUs initialize from the
    // scenario's t = 0 values (the plant takes its road friction from there).
    sample_inputs(&signals, 0.0, &mut bus);
    for member in &mut members {
        member.read_outputs(&mut bus, 0.0)?;
    }
    for member in &mut members {
        member.write_inputs(&bus, 0.0)?;
        member
            .instance
            .exit_initialization()
            .map_err(|e| format!("component \"{}\": {e}", member.name))?;
    }

    Ok((members, wiring, signals))
}

/// The communication loop: sample, record, exchange, step.
fn step(
    members: &mut [Member],
    wiring: &Wiring,
    signals: &[Option<&Signal>],
    experiment: &Experiment,
) -> Result<Recording, String> {
    let steps = step_count(experiment)?;
    let mut bus = initial_bus(wiring);
    let mut recording = Recording::new(wiring.slot_names.clone());
    for member in members.iter_mut() {
        member.step_ns.reserve_exact(steps);
    }
    let mut busy_before = vec![Duration::ZERO; members.len()];
    for k in 0..=steps {
        // t_k from k, not by accumulation: no drift over 20 000 steps.
        let t = k as f64 * experiment.step_s;
        sample_inputs(signals, t, &mut bus);
        for (member, before) in members.iter_mut().zip(&mut busy_before) {
            *before = member.busy;
            member.read_outputs(&mut bus, t)?;
        }
        recording.push(t, &bus);
        if k == steps {
            break;
        }
        for (member, before) in members.iter_mut().zip(&busy_before) {
            member.write_inputs(&bus, t)?;
            let begin = Instant::now();
            let result = member.instance.do_step(t, experiment.step_s);
            member.busy += begin.elapsed();
            result.map_err(|e| format!("component \"{}\" at t = {t} s: {e}", member.name))?;
            let step_ns = (member.busy - *before).as_nanos();
            member.step_ns.push(u32::try_from(step_ns).unwrap_or(u32::MAX));
        }
    }
    Ok(recording)
}

fn step_count(experiment: &Experiment) -> Result<usize, String> {
    let (stop, h) = (experiment.stop_s, experiment.step_s);
    if !(h > 0.0 && h.is_finite()) {
        return Err(format!("communication step {h} s must be positive"));
    }
    if !(stop > 0.0 && stop.is_finite()) {
        return Err(format!("stop time {stop} s must be positive"));
    }
    let n = (stop / h).round();
    if (n * h - stop).abs() > 1e-9 * stop.max(1.0) {
        return Err(format!(
            "stop time {stop} s is not a whole number of {h} s communication steps"
        ));
    }
    Ok(n as usize)
}

fn initial_bus(wiring: &Wiring) -> Vec<f64> {
    let mut bus = vec![0.0; wiring.slot_names.len()];
    bus[..wiring.system_inputs].copy_from_slice(&wiring.start_values);
    bus
}

fn sample_inputs(signals: &[Option<&Signal>], t: f64, bus: &mut [f64]) {
    for (slot, signal) in signals.iter().enumerate() {
        if let Some(signal) = signal {
            bus[slot] = signal.value(t);
        }
    }
}

fn set_parameter(instance: &mut Instance, fmu: &Fmu, name: &str, value: &Value) -> Result<(), String> {
    let declared = fmu
        .variable(name)
        .ok_or(format!("{}.fmu has no parameter \"{name}\"", fmu.model_identifier()))?;
    let (vr, kind) = (declared.vr, declared.kind);
    let mismatch = || format!("parameter \"{name}\" has FMI type {kind}; {value:?} does not fit it");
    let result = match (declared.exchange, value) {
        (Some(Exchange::Real), _) => {
            let x = value.as_f64().ok_or_else(mismatch)?;
            instance.set_real(&[vr], &[x])
        }
        (Some(Exchange::Integer), Value::Integer(i)) => {
            let n = i32::try_from(*i).map_err(|_| format!("parameter \"{name}\" = {i} does not fit an FMI Integer"))?;
            instance.set_integer(&[vr], &[n])
        }
        (Some(Exchange::Enumeration), Value::Integer(i)) => instance.set_enumeration(&[vr], &[*i]),
        (Some(Exchange::Boolean), Value::Boolean(b)) => instance.set_boolean(&[vr], &[*b]),
        (Some(Exchange::String), Value::String(text)) => {
            let text = std::ffi::CString::new(text.as_str())
                .map_err(|_| format!("parameter \"{name}\": a string with a NUL byte cannot be passed to an FMU"))?;
            instance.set_string(&[vr], &[&text])
        }
        _ => return Err(mismatch()),
    };
    result.map_err(|e| format!("setting parameter \"{name}\": {e}"))
}

impl Member {
    fn read_outputs(&mut self, bus: &mut [f64], t: f64) -> Result<(), String> {
        let begin = Instant::now();
        let result = read_groups(&mut self.instance, &self.ports.outputs, bus);
        self.busy += begin.elapsed();
        result.map_err(|e| format!("component \"{}\" at t = {t} s: {e}", self.name))
    }

    fn write_inputs(&mut self, bus: &[f64], t: f64) -> Result<(), String> {
        let begin = Instant::now();
        let result = write_groups(&mut self.instance, &self.ports.inputs, bus);
        self.busy += begin.elapsed();
        result.map_err(|e| format!("component \"{}\" at t = {t} s: {e}", self.name))
    }
}

fn read_groups(instance: &mut Instance, groups: &[Group; 4], bus: &mut [f64]) -> Result<(), String> {
    let [real, integer, enumeration, boolean] = groups;
    if !real.vrs.is_empty() {
        let mut values = vec![0.0; real.vrs.len()];
        instance.get_real(&real.vrs, &mut values)?;
        real.slots.iter().zip(values).for_each(|(&s, v)| bus[s] = v);
    }
    if !integer.vrs.is_empty() {
        let mut values = vec![0; integer.vrs.len()];
        instance.get_integer(&integer.vrs, &mut values)?;
        integer
            .slots
            .iter()
            .zip(values)
            .for_each(|(&s, v)| bus[s] = f64::from(v));
    }
    if !enumeration.vrs.is_empty() {
        let mut values = vec![0; enumeration.vrs.len()];
        instance.get_enumeration(&enumeration.vrs, &mut values)?;
        // An enumeration's items are small integers, exact in an f64.
        enumeration
            .slots
            .iter()
            .zip(values)
            .for_each(|(&s, v)| bus[s] = v as f64);
    }
    if !boolean.vrs.is_empty() {
        let mut values = vec![false; boolean.vrs.len()];
        instance.get_boolean(&boolean.vrs, &mut values)?;
        boolean
            .slots
            .iter()
            .zip(values)
            .for_each(|(&s, v)| bus[s] = f64::from(u8::from(v)));
    }
    Ok(())
}

fn write_groups(instance: &mut Instance, groups: &[Group; 4], bus: &[f64]) -> Result<(), String> {
    let [real, integer, enumeration, boolean] = groups;
    if !real.vrs.is_empty() {
        let values: Vec<f64> = real.slots.iter().map(|&s| bus[s]).collect();
        instance.set_real(&real.vrs, &values)?;
    }
    if !integer.vrs.is_empty() {
        // Integer slots only ever hold values that came from an FMI Integer.
        let values: Vec<i32> = integer.slots.iter().map(|&s| bus[s] as i32).collect();
        instance.set_integer(&integer.vrs, &values)?;
    }
    if !enumeration.vrs.is_empty() {
        let values: Vec<i64> = enumeration.slots.iter().map(|&s| bus[s] as i64).collect();
        instance.set_enumeration(&enumeration.vrs, &values)?;
    }
    if !boolean.vrs.is_empty() {
        let values: Vec<bool> = boolean.slots.iter().map(|&s| bus[s] != 0.0).collect();
        instance.set_boolean(&boolean.vrs, &values)?;
    }
    Ok(())
}
