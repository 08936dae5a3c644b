//! Turns the SSD's names into value references: checks every connector against the FMU's
//! model description and resolves every connection to a slot on the master's signal bus.

use super::component::{Exchange, Fmu};
use crate::ssp::{Component, Endpoint, Kind, System};
use std::collections::BTreeMap;

/// Value references of one type, and the bus slot each one reads from or writes to.
#[derive(Clone, Debug, Default)]
pub struct Group {
    pub vrs: Vec<u32>,
    pub slots: Vec<usize>,
}

/// One component's exchange with the bus, split by how the values travel
/// ([`Exchange::ON_THE_BUS`]) so that every exchange is a single batched Get/Set call.
#[derive(Clone, Debug, Default)]
pub struct Ports {
    pub outputs: [Group; 4],
    pub inputs: [Group; 4],
}

fn group_index(exchange: Exchange) -> usize {
    Exchange::ON_THE_BUS
        .iter()
        .position(|&e| e == exchange)
        .expect("only bus types are wired")
}

/// The bus: slot names (`name` for system inputs, `Component.name` for outputs) in order.
#[derive(Clone, Debug, Default)]
pub struct Wiring {
    pub slot_names: Vec<String>,
    /// How many leading slots are system inputs (the rest are component outputs).
    pub system_inputs: usize,
    /// Per system input: the start value of the first FMU input it drives (0 if none), so
    /// that an input the experiment does not play records what the FMU actually uses.
    pub start_values: Vec<f64>,
    pub ports: Vec<Ports>,
}

impl Wiring {
    /// Removes the connections from system inputs whose `played[slot]` is false.
    pub fn drop_unplayed_inputs(&mut self, played: &[bool]) {
        for ports in &mut self.ports {
            for group in &mut ports.inputs {
                let keep: Vec<bool> = group.slots.iter().map(|&s| s >= played.len() || played[s]).collect();
                let mut flags = keep.iter();
                group.vrs.retain(|_| *flags.next().unwrap_or(&true));
                let mut flags = keep.iter();
                group.slots.retain(|_| *flags.next().unwrap_or(&true));
            }
        }
    }
}

/// The declared start value of an FMU variable as a bus value (Booleans 0/1; 0 if none).
fn start_value(fmu: &Fmu, name: &str) -> f64 {
    match fmu.variable(name).and_then(|v| v.start) {
        Some("true") => 1.0,
        Some("false") => 0.0,
        Some(text) => text.trim().parse().unwrap_or(0.0),
        None => 0.0,
    }
}

/// The value reference of a connector after checking name, causality and type against the FMU.
fn checked_vr(
    component: &Component,
    fmu: &Fmu,
    name: &str,
    kind: Kind,
    line: usize,
) -> Result<(u32, Exchange), String> {
    let file = format!("{}.fmu", fmu.model_identifier());
    let variable = fmu.variable(name).ok_or(format!(
        "component \"{}\" (SSD line {line}): {file} has no variable \"{name}\"",
        component.name
    ))?;
    let expected = match kind {
        Kind::Input => "input",
        Kind::Output => "output",
        Kind::Other => {
            return Err(format!(
                "{}.{name}: only input and output connectors are exchanged",
                component.name
            ));
        }
    };
    if variable.causality != expected {
        return Err(format!(
            "component \"{}\" (SSD line {line}): \"{name}\" is declared {expected} but {file} says causality=\"{}\"",
            component.name, variable.causality
        ));
    }
    let exchange = variable
        .exchange
        .filter(|e| Exchange::ON_THE_BUS.contains(e))
        .ok_or(format!(
            "{}.{name}: {} variables are not supported by this master ({}, {file})",
            component.name,
            variable.kind,
            fmu.standard().name()
        ))?;
    Ok((variable.vr, exchange))
}

pub fn wire(system: &System, fmus: &[Fmu]) -> Result<Wiring, String> {
    let mut wiring = Wiring::default();
    let mut slot_of: BTreeMap<Endpoint, usize> = BTreeMap::new();
    for connector in system.connectors.iter().filter(|c| c.kind == Kind::Input) {
        slot_of.insert(
            Endpoint {
                element: None,
                connector: connector.name.clone(),
            },
            wiring.slot_names.len(),
        );
        wiring.slot_names.push(connector.name.clone());
    }
    wiring.system_inputs = wiring.slot_names.len();

    let mut input_vrs: Vec<BTreeMap<String, (u32, Exchange)>> = Vec::new();
    for (component, fmu) in system.components.iter().zip(fmus) {
        let mut ports = Ports::default();
        let mut inputs = BTreeMap::new();
        for connector in &component.connectors {
            let (vr, value_type) = checked_vr(component, fmu, &connector.name, connector.kind, connector.line)?;
            match connector.kind {
                Kind::Output => {
                    let slot = wiring.slot_names.len();
                    wiring.slot_names.push(format!("{}.{}", component.name, connector.name));
                    slot_of.insert(
                        Endpoint {
                            element: Some(component.name.clone()),
                            connector: connector.name.clone(),
                        },
                        slot,
                    );
                    let group = &mut ports.outputs[group_index(value_type)];
                    group.vrs.push(vr);
                    group.slots.push(slot);
                }
                Kind::Input => {
                    inputs.insert(connector.name.clone(), (vr, value_type));
                }
                Kind::Other => {}
            }
        }
        wiring.ports.push(ports);
        input_vrs.push(inputs);
    }

    wiring.start_values = vec![0.0; wiring.system_inputs];
    let mut started = vec![false; wiring.system_inputs];
    let mut driven: BTreeMap<&Endpoint, usize> = BTreeMap::new();
    for connection in &system.connections {
        let line = connection.line;
        let slot = *slot_of.get(&connection.start).ok_or(format!(
            "SSD line {line}: connection starts at {}, which is neither a system input nor a component output",
            connection.start
        ))?;
        let element = connection.end.element.as_deref().ok_or(format!(
            "SSD line {line}: connection ends at system connector {}; system outputs are not supported",
            connection.end
        ))?;
        let index = system.components.iter().position(|c| c.name == element).ok_or(format!(
            "SSD line {line}: connection ends at unknown component \"{element}\""
        ))?;
        let &(vr, value_type) = input_vrs[index].get(&connection.end.connector).ok_or(format!(
            "SSD line {line}: connection ends at {}, which is not an input connector of \"{element}\"",
            connection.end
        ))?;
        if let Some(previous) = driven.insert(&connection.end, line) {
            return Err(format!(
                "SSD line {line}: {} is already driven by the connection on line {previous}",
                connection.end
            ));
        }
        if slot < wiring.system_inputs && !started[slot] {
            started[slot] = true;
            wiring.start_values[slot] = start_value(&fmus[index], &connection.end.connector);
        }
        let group = &mut wiring.ports[index].inputs[group_index(value_type)];
        group.vrs.push(vr);
        group.slots.push(slot);
    }
    Ok(wiring)
}
