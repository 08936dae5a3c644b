//! Messages to the importer's logger, filtered by the log categories that
//! modelDescription.xml declares and fmi2SetDebugLogging / fmi3SetDebugLogging switch.
//! Each adapter delivers them through its standard's callback ([`Sink`]).

use crate::status::Status;
use std::ffi::{CStr, CString};

/// The categories this layer logs under. Every model's XML declares these first, in this
/// order (the build step checks it); the categories it declares after them are the
/// model's own ([`LogCategory`]), and a tool lists them all from the XML.
pub const CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Errors and discarded steps: invalid calls, arguments or values, and steps the model could not complete",
    ),
    ("logEvents", "State-machine transitions and FMU state operations"),
    ("logCalls", "Every call of the FMI API (verbose)"),
];
const ERROR: usize = 0;
pub const EVENTS: usize = 1;
pub const CALLS: usize = 2;

/// One of a model's own log categories: its position in the XML's `<LogCategories>`
/// (after the layer's), as the generated `md::log_category` constants give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory(pub usize);

/// The importer's logger callback, as an adapter calls it. The message is formatted and
/// filtered; a sink only hands it over (FMI 2.0 as "%s" to its variadic logger, FMI 3.0 to
/// logMessage).
pub trait Sink: Send {
    fn emit(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

pub struct Logger {
    /// None: the importer gave no callback, so nothing is built or sent.
    sink: Option<Box<dyn Sink>>,
    instance_name: CString,
    /// every category of the model's XML, the layer's first
    names: &'static [&'static str],
    enabled: Vec<bool>,
}

impl Logger {
    /// With debug logging off, errors are still reported (as the Reference FMUs do): an
    /// importer that passes loggingOn = false still wants to know why a call failed.
    pub fn new(
        sink: Option<Box<dyn Sink>>,
        instance_name: CString,
        logging_on: bool,
        names: &'static [&'static str],
    ) -> Self {
        let mut logger = Logger {
            sink,
            instance_name,
            names,
            enabled: vec![false; names.len().max(CATEGORIES.len())],
        };
        logger.switch_all(logging_on);
        logger
    }

    /// Every category on or off as at instantiation (fmi2Reset / fmi3Reset).
    pub fn switch_all(&mut self, logging_on: bool) {
        self.enabled.fill(logging_on);
        self.enabled[ERROR] = true;
    }

    pub fn instance_name(&self) -> &CString {
        &self.instance_name
    }

    pub fn is_enabled(&self, category: usize) -> bool {
        self.sink.is_some() && self.enabled.get(category).copied().unwrap_or(false)
    }

    fn name(&self, category: usize) -> &'static str {
        match self.names.get(category) {
            Some(name) => name,
            None => CATEGORIES.get(category).map_or("", |(name, _)| name),
        }
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging. All names are checked before any switch changes.
    pub fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.fill(on);
            return Ok(());
        }
        let mut positions = vec![false; self.enabled.len()];
        for name in names {
            match (0..self.enabled.len()).position(|i| self.name(i) == *name) {
                Some(i) => positions[i] = true,
                None => {
                    let known: Vec<&str> = (0..self.enabled.len()).map(|i| self.name(i)).collect();
                    return Err(format!(
                        "unknown log category \"{name}\"; this FMU knows {}",
                        known.join(", ")
                    ));
                }
            }
        }
        for (flag, selected) in self.enabled.iter_mut().zip(positions) {
            if selected {
                *flag = on;
            }
        }
        Ok(())
    }

    pub fn error(&self, message: &str) {
        self.log(ERROR, Status::Error, message);
    }

    /// A step the model could not complete: under the error category, always on, with
    /// the status Discard.
    pub fn discard(&self, message: &str) {
        self.log(ERROR, Status::Discard, message);
    }

    pub fn log(&self, category: usize, status: Status, message: &str) {
        let Some(sink) = self.sink.as_deref().filter(|_| self.is_enabled(category)) else {
            return;
        };
        let category = CString::new(self.name(category)).unwrap_or_default();
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        sink.emit(&self.instance_name, status, &category, &message);
    }
}
