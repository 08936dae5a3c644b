//! FMI 2.0's side of logging and status: the importer's variadic logger callback, and
//! the neutral [`Status`] as an fmi2Status.

use crate::types::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use fmi_core::logging::Sink;
use fmi_core::{Standard, Status};
use std::ffi::CStr;

/// FMI 2.0's names and the tag of its serialized FMU states.
pub static STANDARD: Standard = Standard {
    prefix: "fmi2",
    setup_call: "fmi2SetupExperiment",
    instantiate_call: "fmi2Instantiate",
    token_argument: "fmuGUID",
    token_name: "GUID",
    state_names: [
        "instantiated",
        "initializationMode",
        "stepComplete",
        "stepFailed",
        "stepCanceled",
        "terminated",
        "error",
        "fatal",
    ],
    get_when_instantiated: false,
    discard_keeps_step_mode: false,
    state_magic: b"RSFMI2ST",
};

struct Logger2 {
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
}

// SAFETY: the environment pointer is only handed back to the importer's own callback; FMI
// lets an instance move between threads as long as it is not used concurrently.
unsafe impl Send for Logger2 {}

impl Sink for Logger2 {
    fn emit(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the importer gave us this callback for exactly this use; all strings are
        // NUL-terminated and outlive the call, and "%s" takes the one string passed.
        unsafe {
            (self.callback)(
                self.environment,
                instance_name.as_ptr(),
                fmi2_status(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The importer's logger, if it gave one.
pub(crate) fn sink(callbacks: &Fmi2CallbackFunctions) -> Option<Box<dyn Sink>> {
    callbacks.logger.map(|callback| {
        Box::new(Logger2 {
            callback,
            environment: callbacks.component_environment,
        }) as Box<dyn Sink>
    })
}

pub(crate) fn fmi2_status(status: Status) -> Fmi2Status {
    match status {
        Status::Ok => Fmi2Status::Ok,
        Status::Warning => Fmi2Status::Warning,
        Status::Discard => Fmi2Status::Discard,
        Status::Error => Fmi2Status::Error,
        Status::Fatal => Fmi2Status::Fatal,
    }
}
