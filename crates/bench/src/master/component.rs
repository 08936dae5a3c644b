//! A component's FMU as the master sees it, whichever standard the archive follows: the
//! master reads `fmiVersion` from each archive and drives an FMI 2.0 FMU through
//! `fmi2-import` and an FMI 3.0 FMU through `fmi3-import`, so that one system may mix
//! them. The master's algorithm (`super`) is written once against this view; the two
//! standards differ here only in the names and arguments of their calls.

use fmi_import::{Standard, Unpacked};
use std::ffi::CStr;
use std::path::Path;

pub enum Fmu {
    Fmi2(fmi2_import::Fmu),
    Fmi3(fmi3_import::Fmu),
}

/// How a variable's values travel: the call that gets and sets them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exchange {
    /// fmi2GetReal / fmi3GetFloat64
    Real,
    /// fmi2GetInteger / fmi3GetInt32
    Integer,
    /// fmi2GetInteger / fmi3GetInt64 (FMI 3.0 enumerations are Int64)
    Enumeration,
    /// fmi2GetBoolean / fmi3GetBoolean
    Boolean,
    /// fmi2SetString / fmi3SetString: parameters only
    String,
}

impl Exchange {
    /// Every kind the bus carries, in the order of `Ports`' groups.
    pub const ON_THE_BUS: [Exchange; 4] = [
        Exchange::Real,
        Exchange::Integer,
        Exchange::Enumeration,
        Exchange::Boolean,
    ];
}

/// A variable of the FMU's description, in the terms the master needs.
pub struct Declared<'a> {
    pub vr: u32,
    /// The type as the description names it ("Real", "Float64", "Enumeration", ...).
    pub kind: &'a str,
    /// None for a type this master cannot exchange (FMI 3.0 Float32, UInt8, Binary,
    /// Clock, arrays, ...).
    pub exchange: Option<Exchange>,
    pub causality: &'a str,
    pub start: Option<&'a str>,
}

impl Fmu {
    /// A packaged `.fmu` of either standard.
    pub fn open(path: &Path) -> Result<Fmu, String> {
        let unpacked = Unpacked::new(path)?;
        match unpacked.standard {
            Standard::Fmi2 => fmi2_import::Fmu::unpacked(unpacked, path).map(Fmu::Fmi2),
            Standard::Fmi3 => fmi3_import::Fmu::unpacked(unpacked, path).map(Fmu::Fmi3),
        }
    }

    pub fn standard(&self) -> Standard {
        match self {
            Fmu::Fmi2(_) => Standard::Fmi2,
            Fmu::Fmi3(_) => Standard::Fmi3,
        }
    }

    pub fn model_identifier(&self) -> &str {
        match self {
            Fmu::Fmi2(fmu) => &fmu.model_identifier,
            Fmu::Fmi3(fmu) => &fmu.model_identifier,
        }
    }

    pub fn variable(&self, name: &str) -> Option<Declared<'_>> {
        match self {
            Fmu::Fmi2(fmu) => {
                let v = fmu.description.variable(name)?;
                let exchange = match v.kind.as_str() {
                    "Real" => Some(Exchange::Real),
                    "Integer" => Some(Exchange::Integer),
                    "Enumeration" => Some(Exchange::Enumeration),
                    "Boolean" => Some(Exchange::Boolean),
                    "String" => Some(Exchange::String),
                    _ => None,
                };
                Some(Declared {
                    vr: v.vr()?,
                    kind: &v.kind,
                    exchange,
                    causality: &v.causality,
                    start: v.attr("start"),
                })
            }
            Fmu::Fmi3(fmu) => {
                let v = fmu.description.variable(name)?;
                let exchange = match v.kind.as_str() {
                    _ if v.dimensions > 0 => None,
                    "Float64" => Some(Exchange::Real),
                    "Int32" => Some(Exchange::Integer),
                    "Enumeration" => Some(Exchange::Enumeration),
                    "Boolean" => Some(Exchange::Boolean),
                    "String" => Some(Exchange::String),
                    _ => None,
                };
                Some(Declared {
                    vr: v.value_reference,
                    kind: &v.kind,
                    exchange,
                    causality: &v.causality,
                    start: v.start.as_deref(),
                })
            }
        }
    }

    pub fn instantiate(&self, name: &str) -> Result<Instance, String> {
        match self {
            Fmu::Fmi2(fmu) => fmu.instantiate(name, false).map(Instance::Fmi2),
            Fmu::Fmi3(fmu) => fmu.instantiate(name, false).map(Instance::Fmi3),
        }
    }
}

/// An instance that keeps its FMU's library loaded.
pub enum Instance {
    Fmi2(fmi2_import::Instance<'static>),
    Fmi3(fmi3_import::Instance),
}

/// Runs the same call on either standard's instance; `$name2`/`$name3` name it in errors.
macro_rules! call {
    ($self:expr, $name2:literal, |$i2:ident| $call2:expr, $name3:literal, |$i3:ident| $call3:expr) => {
        match $self {
            Instance::Fmi2(instance) => instance.checked($name2, |$i2| $call2).map_err(|e| e.to_string()),
            Instance::Fmi3(instance) => instance.checked($name3, |$i3| $call3).map_err(|e| e.to_string()),
        }
    };
}

impl Instance {
    /// Into initialization mode for an experiment from 0 to `stop_s`: FMI 2.0's
    /// fmi2SetupExperiment and fmi2EnterInitializationMode are FMI 3.0's one call.
    pub fn enter_initialization(&mut self, stop_s: f64) -> Result<(), String> {
        if let Instance::Fmi2(instance) = self {
            instance
                .checked("fmi2SetupExperiment", |i| i.setup_experiment(0.0, Some(stop_s)))
                .map_err(|e| e.to_string())?;
        }
        call!(
            self,
            "fmi2EnterInitializationMode",
            |i| i.enter_initialization_mode(),
            "fmi3EnterInitializationMode",
            |i| i.enter_initialization_mode(0.0, Some(stop_s))
        )
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        call!(
            self,
            "fmi2ExitInitializationMode",
            |i| i.exit_initialization_mode(),
            "fmi3ExitInitializationMode",
            |i| i.exit_initialization_mode()
        )
    }

    /// One communication step. An FMI 3.0 FMU that asks to end the simulation
    /// (terminateSimulation), or that stops short of the step's end though the master
    /// allowed no early return, fails the run as an FMI 2.0 FMU's fmi2Discard would.
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), String> {
        match self {
            Instance::Fmi2(instance) => instance
                .checked("fmi2DoStep", |i| i.do_step(t_s, h_s))
                .map_err(|e| e.to_string()),
            Instance::Fmi3(instance) => {
                let mut result = fmi3_import::StepResult::default();
                instance
                    .checked("fmi3DoStep", |i| {
                        let (status, out) = i.do_step(t_s, h_s);
                        result = out;
                        status
                    })
                    .map_err(|e| e.to_string())?;
                if result.terminate_simulation {
                    return Err(format!(
                        "fmi3DoStep asked to terminate the simulation at t = {} s",
                        result.last_successful_time_s
                    ));
                }
                // Only the flag: an FMU that accumulates its time may report the step's end
                // a rounding off t + h.
                if result.early_return {
                    return Err(format!(
                        "fmi3DoStep returned early, at t = {} s of a step to {} s, though the master allowed no early return",
                        result.last_successful_time_s,
                        t_s + h_s
                    ));
                }
                Ok(())
            }
        }
    }

    pub fn terminate(&mut self) -> Result<(), String> {
        call!(self, "fmi2Terminate", |i| i.terminate(), "fmi3Terminate", |i| i
            .terminate())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        call!(
            self,
            "fmi2GetReal",
            |i| i.get_real(vrs, values),
            "fmi3GetFloat64",
            |i| i.get_float64(vrs, values)
        )
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        call!(
            self,
            "fmi2SetReal",
            |i| i.set_real(vrs, values),
            "fmi3SetFloat64",
            |i| i.set_float64(vrs, values)
        )
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), String> {
        call!(
            self,
            "fmi2GetInteger",
            |i| i.get_integer(vrs, values),
            "fmi3GetInt32",
            |i| i.get_int32(vrs, values)
        )
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        call!(
            self,
            "fmi2SetInteger",
            |i| i.set_integer(vrs, values),
            "fmi3SetInt32",
            |i| i.set_int32(vrs, values)
        )
    }

    /// FMI 2.0 enumerations travel as Integer, FMI 3.0's as Int64.
    pub fn get_enumeration(&mut self, vrs: &[u32], values: &mut [i64]) -> Result<(), String> {
        match self {
            Instance::Fmi2(_) => {
                let mut narrow = vec![0; vrs.len()];
                self.get_integer(vrs, &mut narrow)?;
                values.iter_mut().zip(narrow).for_each(|(v, n)| *v = i64::from(n));
                Ok(())
            }
            Instance::Fmi3(instance) => instance
                .checked("fmi3GetInt64", |i| i.get_int64(vrs, values))
                .map_err(|e| e.to_string()),
        }
    }

    pub fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), String> {
        match self {
            Instance::Fmi2(_) => {
                let narrow = values
                    .iter()
                    .map(|&v| {
                        i32::try_from(v).map_err(|_| format!("enumeration value {v} does not fit an FMI 2.0 Integer"))
                    })
                    .collect::<Result<Vec<i32>, _>>()?;
                self.set_integer(vrs, &narrow)
            }
            Instance::Fmi3(instance) => instance
                .checked("fmi3SetInt64", |i| i.set_int64(vrs, values))
                .map_err(|e| e.to_string()),
        }
    }

    /// fmi2Boolean is a C int, fmi3Boolean a byte: each standard's call fills a buffer of
    /// its own type.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), String> {
        match self {
            Instance::Fmi2(instance) => read_booleans(values, |raw| {
                instance.checked("fmi2GetBoolean", |i| i.get_boolean(vrs, raw))
            }),
            Instance::Fmi3(instance) => read_booleans(values, |raw| {
                instance.checked("fmi3GetBoolean", |i| i.get_boolean(vrs, raw))
            }),
        }
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), String> {
        match self {
            Instance::Fmi2(instance) => write_booleans(values, |raw: &[std::ffi::c_int]| {
                instance.checked("fmi2SetBoolean", |i| i.set_boolean(vrs, raw))
            }),
            Instance::Fmi3(instance) => write_booleans(values, |raw: &[u8]| {
                instance.checked("fmi3SetBoolean", |i| i.set_boolean(vrs, raw))
            }),
        }
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&CStr]) -> Result<(), String> {
        call!(
            self,
            "fmi2SetString",
            |i| i.set_string(vrs, values),
            "fmi3SetString",
            |i| i.set_string(vrs, values)
        )
    }
}

/// Booleans through a call that fills C booleans of type `B` (non-zero is true).
fn read_booleans<B: Copy + Default + PartialEq, E: std::fmt::Display>(
    values: &mut [bool],
    get: impl FnOnce(&mut [B]) -> Result<(), E>,
) -> Result<(), String> {
    let mut raw = vec![B::default(); values.len()];
    get(&mut raw).map_err(|e| e.to_string())?;
    for (v, r) in values.iter_mut().zip(raw) {
        *v = r != B::default();
    }
    Ok(())
}

/// Booleans through a call that takes C booleans of type `B` (0 or 1).
fn write_booleans<B: From<bool>, E: std::fmt::Display>(
    values: &[bool],
    set: impl FnOnce(&[B]) -> Result<(), E>,
) -> Result<(), String> {
    let raw: Vec<B> = values.iter().map(|&b| B::from(b)).collect();
    set(&raw).map_err(|e| e.to_string())
}
