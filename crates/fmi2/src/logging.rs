//! Messages to the importer's logger callback, filtered by the log categories that
//! modelDescription.xml declares and fmi2SetDebugLogging switches.

use crate::types::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use std::ffi::CString;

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
pub(crate) const EVENTS: usize = 1;
pub(crate) const CALLS: usize = 2;

/// One of a model's own log categories: its position in the XML's `<LogCategories>`
/// (after the layer's), as the generated `md::log_category` constants give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory(pub usize);

#[derive(Clone, Debug)]
pub(crate) struct Logger {
    callback: Option<Fmi2CallbackLogger>,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    /// every category of the model's XML, the layer's first
    names: &'static [&'static str],
    enabled: Vec<bool>,
}

// SAFETY: the environment pointer is only handed back to the importer's own callback; FMI
// lets an instance move between threads as long as it is not used concurrently.
unsafe impl Send for Logger {}

impl Logger {
    /// With debug logging off, errors are still reported (as the Reference FMUs do): an
    /// importer that passes loggingOn = false still wants to know why a call failed.
    pub(crate) fn new(
        callbacks: &Fmi2CallbackFunctions,
        instance_name: CString,
        logging_on: bool,
        names: &'static [&'static str],
    ) -> Self {
        let mut enabled = vec![logging_on; names.len().max(CATEGORIES.len())];
        enabled[ERROR] = true;
        Logger {
            callback: callbacks.logger,
            environment: callbacks.component_environment,
            instance_name,
            names,
            enabled,
        }
    }

    pub(crate) fn instance_name(&self) -> &CString {
        &self.instance_name
    }

    pub(crate) fn is_enabled(&self, category: usize) -> bool {
        self.callback.is_some() && self.enabled.get(category).copied().unwrap_or(false)
    }

    fn name(&self, category: usize) -> &'static str {
        match self.names.get(category) {
            Some(name) => name,
            None => CATEGORIES.get(category).map_or("", |(name, _)| name),
        }
    }

    /// fmi2SetDebugLogging. All names are checked before any switch changes.
    pub(crate) fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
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

    pub(crate) fn error(&self, message: &str) {
        self.log(ERROR, Fmi2Status::Error, message);
    }

    /// A step the model could not complete: under the error category, always on, with
    /// the status fmi2Discard.
    pub(crate) fn discard(&self, message: &str) {
        self.log(ERROR, Fmi2Status::Discard, message);
    }

    pub(crate) fn log(&self, category: usize, status: Fmi2Status, message: &str) {
        let Some(callback) = self.callback.filter(|_| self.is_enabled(category)) else {
            return;
        };
        let category = CString::new(self.name(category)).unwrap_or_default();
        let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        // SAFETY: the importer gave us this callback for exactly this use; all strings are
        // NUL-terminated and outlive the call.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
