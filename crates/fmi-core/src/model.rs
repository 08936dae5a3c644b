//! What a model provides to the layer. A model sees its variables only through [`Values`],
//! logs through a [`StepContext`] and reports failures as sentences; it never sees a C
//! pointer, a status code or a rule of the FMI state machine.

use crate::description::ModelInfo;
use crate::logging::{LogCategory, Logger};
use crate::status::Status;
use crate::values::Values;

/// What a step may tell the importer besides its outputs: messages under the model's own
/// log categories, and warnings. The step's status is the worst that its context saw
/// (OK, or Warning once the model warned), as the Reference FMUs' `CALL` macro
/// escalates it; a failure ([`StepFailure`]) overrides it.
pub struct StepContext<'a> {
    logger: &'a Logger,
    status: Status,
}

impl<'a> StepContext<'a> {
    /// For an adapter: the context of one step, logging through the instance's logger.
    pub fn new(logger: &'a Logger) -> Self {
        StepContext {
            logger,
            status: Status::Ok,
        }
    }

    /// The status the step returns unless it fails.
    pub fn status(&self) -> Status {
        self.status
    }

    /// Whether messages under `category` reach the importer now (a logger, and the
    /// category switched on by SetDebugLogging or at instantiation).
    pub fn logs(&self, category: LogCategory) -> bool {
        self.logger.is_enabled(category.0)
    }

    /// The step returns Warning, and the message, built only if `category` is on,
    /// goes to the importer with that status.
    pub fn warn(&mut self, category: LogCategory, message: impl FnOnce() -> String) {
        self.status = Status::Warning;
        if self.logs(category) {
            self.logger.log(category.0, Status::Warning, &message());
        }
    }

    /// The step returns Warning without a message: the repeat of a warning whose
    /// message a rate limit holds back.
    pub fn warn_quietly(&mut self) {
        self.status = Status::Warning;
    }

    /// An informative message under `category` (status OK), built only if it is on.
    pub fn info(&self, category: LogCategory, message: impl FnOnce() -> String) {
        if self.logs(category) {
            self.logger.log(category.0, Status::Ok, &message());
        }
    }
}

/// Why `Model::do_step` did not complete its step.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// The call or the model is broken: Error, and the instance is unusable until a
    /// Reset (or a restored FMU state).
    Error(String),
    /// The step could not be completed, but the model is intact: Discard. The model
    /// has left its state and its outputs as they were at `reached_s` (between the step's
    /// start and end), which the importer reads as the last successful time; with
    /// `terminate` the model cannot go on at all and the adapter (fmi2Terminated,
    /// fmi3DoStep's terminateSimulation) asks the master to end the simulation. The master may restore an earlier FMU state
    /// and try again (e.g. with a shorter step).
    Discard {
        reached_s: f64,
        terminate: bool,
        why: String,
    },
}

impl From<String> for StepFailure {
    fn from(message: String) -> Self {
        StepFailure::Error(message)
    }
}

impl From<&str> for StepFailure {
    fn from(message: &str) -> Self {
        StepFailure::Error(message.into())
    }
}

pub trait Model: Clone + Send + Sized + 'static {
    /// Generated from modelDescription.xml by the `fmi2-build` crate.
    const INFO: &'static ModelInfo;

    /// The model right after instantiation (and after a reset), before any parameter is
    /// read: it must not fail.
    fn instantiate() -> Self;

    /// ExitInitializationMode: read and validate parameters and initial inputs from
    /// `values`, then write the initial outputs.
    fn exit_initialization(&mut self, values: &mut Values, start_time_s: f64) -> Result<(), String>;

    /// DoStep: advance from the communication point `t_s` by `h_s` (> 0, finite,
    /// checked by the layer) with the inputs held as they are in `values`, then write the
    /// outputs. `t_s` is the master's, so a model that plays a function of time meets the
    /// master's clock exactly. Must not allocate, except to log or to fail.
    fn do_step(&mut self, ctx: &mut StepContext, values: &mut Values, t_s: f64, h_s: f64) -> Result<(), StepFailure>;

    /// The longest communication step `do_step` accepts. The layer refuses a longer one
    /// as a bad argument, before the model sees it, so the instance stays usable.
    fn max_step_s(&self) -> f64 {
        f64::INFINITY
    }

    /// Whether SetReal / SetFloat64 may store a non-finite or out-of-range value into an *input*,
    /// leaving it to `do_step` to deal with (e.g. hold the last valid value), instead of
    /// refusing the call. Parameters are always checked. Default: refuse.
    fn accepts_invalid_inputs(_values: &Values) -> bool {
        false
    }

    /// The version of the layout of the bytes [`Model::serialize`] writes: raise it whenever
    /// that layout changes. The layer stores it in the FMU state and refuses a state of
    /// another layout with a sentence, so the model's bytes need no version header of their
    /// own (the GUID, which the layer also checks, follows the XML, not this layout).
    const STATE_LAYOUT: u32;

    /// Appends the model's evolving state (not the values, which the layer saves itself).
    fn serialize(&self, out: &mut Vec<u8>);

    /// The inverse of [`Model::serialize`], given the values saved beside it. Bytes that did
    /// not come from `serialize` of this model must give an error, never a panic.
    fn deserialize(values: &Values, bytes: &[u8]) -> Result<Self, String>;
}
