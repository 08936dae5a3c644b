//! FMI 3.0's side of logging and status: the importer's logMessage callback, and the
//! neutral [`Status`] as an fmi3Status.

use crate::types::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status};
use fmi_core::logging::Sink;
use fmi_core::{Standard, Status};
use std::ffi::CStr;

/// FMI 3.0's names (section 4.2, Co-Simulation without event mode) and the tag of its
/// serialized FMU states, which an FMI 2.0 instance of the same model refuses.
pub static STANDARD: Standard = Standard {
    prefix: "fmi3",
    setup_call: "fmi3EnterInitializationMode",
    instantiate_call: "fmi3InstantiateCoSimulation",
    token_argument: "instantiationToken",
    token_name: "instantiationToken",
    state_names: [
        "Instantiated",
        "InitializationMode",
        "StepMode",
        // never entered by FMI 3.0 (a discarded step stays in step mode; no asynchronous
        // step to cancel): left out of the messages
        "",
        "",
        "Terminated",
        "Error",
        "Fatal",
    ],
    get_when_instantiated: true,
    discard_keeps_step_mode: true,
    state_magic: b"RSFMI3ST",
};

struct LogMessage {
    callback: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
}

// SAFETY: the environment pointer is only handed back to the importer's own callback; FMI
// lets an instance move between threads as long as it is not used concurrently.
unsafe impl Send for LogMessage {}

impl Sink for LogMessage {
    fn emit(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the importer gave us this callback for exactly this use; both strings
        // are NUL-terminated and outlive the call. FMI 3.0's callback takes no instance
        // name: the environment identifies the instance to the importer.
        unsafe { (self.callback)(self.environment, status.code(), category.as_ptr(), message.as_ptr()) }
    }
}

/// The importer's logMessage, if it gave one.
pub(crate) fn sink(
    callback: Option<Fmi3LogMessageCallback>,
    environment: Fmi3InstanceEnvironment,
) -> Option<Box<dyn Sink>> {
    callback.map(|callback| Box::new(LogMessage { callback, environment }) as Box<dyn Sink>)
}

pub(crate) fn fmi3_status(status: Status) -> Fmi3Status {
    status.code()
}
