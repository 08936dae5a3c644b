//! What a model provides to the layer. A model sees its variables only through [`Values`]
//! and reports failures as sentences; it never sees a C pointer, a status code or a rule of
//! the FMI state machine.

use crate::description::ModelInfo;
use crate::values::Values;

pub trait Model: Clone + Send + Sized + 'static {
    /// Generated from modelDescription.xml by the `fmi2-build` crate.
    const INFO: &'static ModelInfo;

    /// The model right after fmi2Instantiate (and after fmi2Reset), before any parameter is
    /// read: it must not fail.
    fn instantiate() -> Self;

    /// fmi2ExitInitializationMode: read and validate parameters and initial inputs from
    /// `values`, then write the initial outputs.
    fn exit_initialization(&mut self, values: &mut Values, start_time_s: f64) -> Result<(), String>;

    /// fmi2DoStep: advance from the communication point `t_s` by `h_s` (> 0, finite,
    /// checked by the layer) with the inputs held as they are in `values`, then write the
    /// outputs. `t_s` is the master's, so a model that plays a function of time meets the
    /// master's clock exactly. Must not allocate.
    fn do_step(&mut self, values: &mut Values, t_s: f64, h_s: f64) -> Result<(), String>;

    /// The longest communication step `do_step` accepts. The layer refuses a longer one
    /// as a bad argument, before the model sees it, so the instance stays usable.
    fn max_step_s(&self) -> f64 {
        f64::INFINITY
    }

    /// Whether fmi2SetReal may store a non-finite or out-of-range value into an *input*,
    /// leaving it to `do_step` to deal with (e.g. hold the last valid value), instead of
    /// refusing the call. Parameters are always checked. Default: refuse.
    fn accepts_invalid_inputs(_values: &Values) -> bool {
        false
    }

    /// Appends the model's evolving state (not the values, which the layer saves itself).
    fn serialize(&self, out: &mut Vec<u8>);

    /// The inverse of [`Model::serialize`], given the values saved beside it. Bytes that did
    /// not come from `serialize` of this model must give an error, never a panic.
    fn deserialize(values: &Values, bytes: &[u8]) -> Result<Self, String>;
}
