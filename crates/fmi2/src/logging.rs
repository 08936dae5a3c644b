//! Messages to the importer's logger callback, filtered by the log categories that
//! modelDescription.xml declares and fmi2SetDebugLogging switches.

use crate::types::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use std::ffi::CString;

/// The categories this layer logs under. Every model's XML must declare exactly these
/// (the build step checks it), so a tool can list them from the XML.
pub const CATEGORIES: [(&str, &str); 3] = [
    ("logStatusError", "Errors: invalid calls, arguments or values"),
    ("logEvents", "State-machine transitions and FMU state operations"),
    ("logCalls", "Every call of the FMI API (verbose)"),
];
const ERROR: usize = 0;
pub(crate) const EVENTS: usize = 1;
pub(crate) const CALLS: usize = 2;

#[derive(Clone, Debug)]
pub(crate) struct Logger {
    callback: Option<Fmi2CallbackLogger>,
    environment: Fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; CATEGORIES.len()],
}

// SAFETY: the environment pointer is only handed back to the importer's own callback; FMI
// lets an instance move between threads as long as it is not used concurrently.
unsafe impl Send for Logger {}

impl Logger {
    /// With debug logging off, errors are still reported (as the Reference FMUs do): an
    /// importer that passes loggingOn = false still wants to know why a call failed.
    pub(crate) fn new(callbacks: &Fmi2CallbackFunctions, instance_name: CString, logging_on: bool) -> Self {
        let mut enabled = [logging_on; CATEGORIES.len()];
        enabled[ERROR] = true;
        Logger {
            callback: callbacks.logger,
            environment: callbacks.component_environment,
            instance_name,
            enabled,
        }
    }

    pub(crate) fn instance_name(&self) -> &CString {
        &self.instance_name
    }

    pub(crate) fn is_enabled(&self, category: usize) -> bool {
        self.callback.is_some() && self.enabled[category]
    }

    /// fmi2SetDebugLogging. All names are checked before any switch changes.
    pub(crate) fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled = [on; CATEGORIES.len()];
            return Ok(());
        }
        let mut positions = [false; CATEGORIES.len()];
        for name in names {
            match CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => positions[i] = true,
                None => {
                    let known: Vec<&str> = CATEGORIES.iter().map(|(c, _)| *c).collect();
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

    pub(crate) fn log(&self, category: usize, status: Fmi2Status, message: &str) {
        let Some(callback) = self.callback.filter(|_| self.enabled[category]) else {
            return;
        };
        let category = CString::new(CATEGORIES[category].0).unwrap_or_default();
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
