//! One FMU instance: the Co-Simulation state machine around a [`Model`], in safe Rust,
//! as FMI 2.0 (section 4.2.4) and FMI 3.0 (section 4.2) define it for an FMU without
//! events, clocks or early return. The two standards differ here only in names and in
//! what may be read right after instantiation ([`Standard`]); each adapter's `ffi.rs`
//! turns its C arguments into the slices used here.

use crate::description::{BaseType, Causality, Variability, Variable};
use crate::logging::{CALLS, EVENTS, Logger, Sink};
use crate::model::{Model, StepContext, StepFailure};
use crate::snapshot::{Snapshot, guid_tag};
use crate::status::Status;
use crate::values::Values;
use std::ffi::CString;

/// What differs between the standards in the state machine: the names a message uses,
/// and the tag of the serialized FMU state.
#[derive(Debug)]
pub struct Standard {
    /// "fmi2" or "fmi3", before a function's name in a message.
    pub prefix: &'static str,
    /// The call that sets the start and stop time (fmi2SetupExperiment,
    /// fmi3EnterInitializationMode).
    pub setup_call: &'static str,
    /// The call that instantiates (fmi2Instantiate, fmi3InstantiateCoSimulation), its
    /// argument that names the build (fmuGUID, instantiationToken) and what a message
    /// calls that value (GUID, instantiationToken).
    pub instantiate_call: &'static str,
    pub token_argument: &'static str,
    pub token_name: &'static str,
    /// The standard's name of each [`MachineState`], in its order; empty for one it never
    /// enters, which messages then leave out.
    pub state_names: [&'static str; 8],
    /// FMI 3.0 lets the importer read values in the instantiated state (the start values).
    pub get_when_instantiated: bool,
    /// After a discarded step, FMI 3.0 stays in step mode at the time the model reached
    /// (`lastSuccessfulTime`); FMI 2.0 enters stepFailed.
    pub discard_keeps_step_mode: bool,
    /// The first bytes of a serialized FMU state.
    pub state_magic: &'static [u8; 8],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    fn name(self, standard: &Standard) -> &'static str {
        standard.state_names[usize::from(self.code())]
    }

    pub(crate) fn code(self) -> u8 {
        self as u8
    }

    pub(crate) fn from_code(code: u8) -> Option<Self> {
        use MachineState::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
            Fatal,
        ]
        .get(usize::from(code))
        .copied()
    }
}

use MachineState as S;

/// The states in which the standards' CS tables allow each group of calls.
pub mod allowed {
    use super::S;
    pub const SETUP: &[S] = &[S::Instantiated];
    pub const EXIT_INIT: &[S] = &[S::InitializationMode];
    pub const GET: &[S] = &[
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ];
    pub const SET: &[S] = &[S::Instantiated, S::InitializationMode, S::StepComplete];
    pub const DO_STEP: &[S] = &[S::StepComplete];
    pub const TERMINATE: &[S] = &[S::StepComplete, S::StepFailed, S::StepCanceled];
    pub const ANY_BUT_FATAL: &[S] = &[
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::StepCanceled,
        S::Terminated,
        S::Error,
    ];
    pub const STATUS: &[S] = &[S::StepComplete, S::StepFailed, S::StepCanceled, S::Terminated];
}

pub struct Instance<M: Model> {
    standard: &'static Standard,
    logger: Logger,
    logging_on_at_instantiate: bool,
    machine: MachineState,
    time_s: f64,
    stop_time_s: Option<f64>,
    values: Values,
    model: M,
    /// The Reals before the running fmi2DoStep, to roll back to if the model fails or
    /// hands back a non-finite value (allocated once, so stepping allocates nothing).
    reals_before_step: Vec<f64>,
    /// Per base type, value reference -> position in `M::INFO.variables` (`u32::MAX`:
    /// none), so that fmi2Get/Set find a variable in O(1) instead of a binary search per
    /// value. Empty when the value references are too sparse; then the search is used.
    vr_index: [Vec<u32>; 4],
    /// In initialization mode: the values a trial initialization computes from what the
    /// importer has set so far, so that fmi2Get* returns real initial outputs (FMI 2.0:
    /// the initial unknowns) and a master can propagate them before exiting.
    init_preview: Option<Values>,
    /// After a discarded step (state stepFailed): where the model stopped, and whether it
    /// asks the master to end the simulation.
    discarded: Option<Discarded>,
}

#[derive(Clone, Copy, Debug)]
struct Discarded {
    reached_s: f64,
    terminate: bool,
}

/// The largest value reference for which [`dense_index`] builds a direct table.
const DENSE_VR_LIMIT: u32 = 1 << 16;

fn dense_index(info: &crate::description::ModelInfo, base_type: BaseType) -> Vec<u32> {
    let table = info.table(base_type);
    let Some(&max) = table.value_references.last() else {
        return Vec::new();
    };
    if max >= DENSE_VR_LIMIT {
        return Vec::new();
    }
    let mut index = vec![u32::MAX; max as usize + 1];
    for (&vr, &position) in table.value_references.iter().zip(table.variables) {
        index[vr as usize] = u32::try_from(position).unwrap_or(u32::MAX);
    }
    index
}

fn base_slot(base_type: BaseType) -> usize {
    match base_type {
        BaseType::Real => 0,
        BaseType::Integer => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

/// What a failed call says. The layer logs it with the function's name in front.
pub type CallResult<T = ()> = Result<T, String>;

/// Two times are one communication point if they differ by rounding only: a master that
/// accumulates t += h must not be refused, one that skips or repeats a step must be.
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

impl<M: Model> Instance<M> {
    /// Instantiation after the adapter checked the C arguments. `token` is the GUID
    /// (FMI 2.0) or instantiationToken (FMI 3.0) the importer read from the XML.
    pub fn new(
        standard: &'static Standard,
        name: CString,
        token: &str,
        sink: Option<Box<dyn Sink>>,
        logging_on: bool,
    ) -> Result<Self, (Logger, String)> {
        let logger = Logger::new(sink, name, logging_on, M::INFO.log_categories);
        if token != M::INFO.guid {
            return Err((
                logger,
                format!(
                    "\"{token}\" does not match this binary's \"{}\": the modelDescription.xml and the binary come from different builds",
                    M::INFO.guid
                ),
            ));
        }
        let instance = Instance {
            standard,
            logger,
            logging_on_at_instantiate: logging_on,
            machine: S::Instantiated,
            time_s: 0.0,
            stop_time_s: None,
            values: Values::from_starts(M::INFO),
            model: M::instantiate(),
            reals_before_step: vec![0.0; M::INFO.n_reals],
            vr_index: [BaseType::Real, BaseType::Integer, BaseType::Boolean, BaseType::String]
                .map(|t| dense_index(M::INFO, t)),
            init_preview: None,
            discarded: None,
        };
        instance.event("instantiated");
        Ok(instance)
    }

    pub fn machine_state(&self) -> MachineState {
        self.machine
    }

    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The values fmi2Get* reads: in initialization mode those of the last trial
    /// initialization ([`Instance::require_get`]), else the store.
    pub fn values(&self) -> &Values {
        match (&self.init_preview, self.machine) {
            (Some(preview), S::InitializationMode) => preview,
            _ => &self.values,
        }
    }

    pub fn standard(&self) -> &'static Standard {
        self.standard
    }

    pub fn log_error(&self, function: &str, message: &str) {
        self.logger.error(&format!("{function}: {message}"));
    }

    pub fn log_call(&self, function: &str) {
        if self.logger.is_enabled(CALLS) {
            self.logger.log(
                CALLS,
                Status::Ok,
                &format!("{function} (state {})", self.machine.name(self.standard)),
            );
        }
    }

    fn event(&self, message: &str) {
        if self.logger.is_enabled(EVENTS) {
            self.logger.log(EVENTS, Status::Ok, message);
        }
    }

    /// After a panic inside the model nothing about its state can be trusted.
    pub fn poison(&mut self) {
        self.machine = S::Fatal;
    }

    pub fn require(&self, allowed: &[MachineState]) -> CallResult {
        if allowed.contains(&self.machine) {
            Ok(())
        } else {
            let names: Vec<&str> = allowed
                .iter()
                .map(|s| s.name(self.standard))
                .filter(|name| !name.is_empty())
                .collect();
            Err(format!(
                "not allowed in state {} (allowed in: {})",
                self.machine.name(self.standard),
                names.join(", ")
            ))
        }
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.require(allowed::ANY_BUT_FATAL)?;
        self.logger.set(on, categories)
    }

    pub fn setup_experiment(&mut self, start_time_s: f64, stop_time_s: Option<f64>) -> CallResult {
        self.require(allowed::SETUP)?;
        if !start_time_s.is_finite() {
            return Err(format!("startTime = {start_time_s} is not finite"));
        }
        if let Some(stop) = stop_time_s.filter(|&stop| stop.is_nan() || stop < start_time_s) {
            return Err(format!("stopTime = {stop} is not a time >= startTime = {start_time_s}"));
        }
        self.time_s = start_time_s;
        self.stop_time_s = stop_time_s;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.require(allowed::SETUP)?;
        self.machine = S::InitializationMode;
        self.event("entered initialization mode");
        Ok(())
    }

    /// The model initialized from what has been set so far, on copies: nothing changes.
    /// Never hands back a non-finite computed value.
    fn trial_initialization(&self) -> CallResult<(Values, M)> {
        let mut values = self.values.clone();
        let mut model = self.model.clone();
        model.exit_initialization(&mut values, self.time_s)?;
        if let Some(i) = first_non_finite_produced::<M>(&values) {
            return Err(format!(
                "with these parameters the model's initial {} is {}: check the parameters",
                real_name::<M>(i),
                values.real[i]
            ));
        }
        Ok((values, model))
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.require(allowed::EXIT_INIT)?;
        // A model that rejects its parameters leaves the instance in initialization mode,
        // so the importer can correct them and try again.
        let (values, model) = self.trial_initialization()?;
        self.values = values;
        self.model = model;
        self.machine = S::StepComplete;
        self.event("exited initialization mode");
        Ok(())
    }

    pub fn terminate(&mut self) -> CallResult {
        self.require(allowed::TERMINATE)?;
        self.machine = S::Terminated;
        self.event("terminated");
        Ok(())
    }

    pub fn reset(&mut self) -> CallResult {
        self.require(allowed::ANY_BUT_FATAL)?;
        self.logger.switch_all(self.logging_on_at_instantiate);
        self.discarded = None;
        self.machine = S::Instantiated;
        self.time_s = 0.0;
        self.stop_time_s = None;
        self.values = Values::from_starts(M::INFO);
        self.model = M::instantiate();
        self.event("reset to instantiated");
        Ok(())
    }

    /// OK, Warning (the model warned) or Discard ([`StepFailure::Discard`]).
    pub fn do_step(&mut self, current_time_s: f64, h_s: f64) -> CallResult<Status> {
        self.require(allowed::DO_STEP)?;
        if !(h_s > 0.0 && h_s.is_finite()) {
            return Err(format!("communicationStepSize = {h_s} must be positive and finite"));
        }
        if !current_time_s.is_finite() || !same_time(current_time_s, self.time_s) {
            return Err(format!(
                "currentCommunicationPoint = {current_time_s} does not match the FMU's time {}",
                self.time_s
            ));
        }
        let max_step_s = self.model.max_step_s();
        if h_s > max_step_s {
            return Err(format!(
                "communicationStepSize = {h_s} is longer than this model's longest step {max_step_s} s"
            ));
        }
        let end_s = current_time_s + h_s;
        if let Some(stop) = self.stop_time_s.filter(|&stop| end_s > stop && !same_time(end_s, stop)) {
            return Err(format!(
                "a step to {end_s} passes stopTime = {stop} given in {}",
                self.standard.setup_call
            ));
        }
        self.reals_before_step.clone_from(&self.values.real);
        let mut ctx = StepContext::new(&self.logger);
        let outcome = self.model.do_step(&mut ctx, &mut self.values, current_time_s, h_s);
        let status = ctx.status();
        // Never hand back garbage silently: a model that produced a non-finite value has
        // failed, whatever it said.
        let outcome = outcome.and_then(|()| match first_non_finite_produced::<M>(&self.values) {
            None => Ok(()),
            Some(i) => Err(StepFailure::Error(format!(
                "the model produced the non-finite value {} for {}; values rolled back to before the step",
                self.values.real[i],
                real_name::<M>(i)
            ))),
        });
        match outcome {
            Ok(()) => {
                self.time_s = end_s;
                // a discarded step's report belongs to the step that had it
                self.discarded = None;
                Ok(status)
            }
            Err(StepFailure::Discard {
                reached_s,
                terminate,
                why,
            }) if first_non_finite_produced::<M>(&self.values).is_none() => {
                let reached_s = if reached_s.is_finite() {
                    reached_s.clamp(current_time_s, end_s)
                } else {
                    current_time_s
                };
                // FMI 2.0: only status queries, state restore, terminate or reset may follow.
                // FMI 3.0: the importer may go on from where the model stopped.
                if self.standard.discard_keeps_step_mode {
                    self.time_s = reached_s;
                } else {
                    self.machine = S::StepFailed;
                }
                self.discarded = Some(Discarded { reached_s, terminate });
                self.logger.discard(&format!(
                    "{}DoStep: the step from {current_time_s} to {end_s} s stopped at {reached_s} s{}: {why}",
                    self.standard.prefix,
                    if terminate { "; the model cannot go on" } else { "" }
                ));
                Ok(Status::Discard)
            }
            Err(failure) => {
                // reading stays allowed in the error state: it must read the last good values.
                self.values.real.clone_from(&self.reals_before_step);
                self.machine = S::Error;
                Err(match failure {
                    StepFailure::Error(message) => message,
                    StepFailure::Discard { why, .. } => {
                        format!("{why}; the model discarded the step but left a non-finite value, rolled back")
                    }
                })
            }
        }
    }

    /// Where a discarded step stopped, else the FMU's time (fmi2GetRealStatus with
    /// fmi2LastSuccessfulTime, fmi3DoStep's lastSuccessfulTime).
    pub fn last_successful_time_s(&self) -> f64 {
        self.discarded.map_or(self.time_s, |d| d.reached_s)
    }

    /// Whether the model asked to end the simulation (fmi2GetBooleanStatus with
    /// fmi2Terminated, fmi3DoStep's terminateSimulation).
    pub fn terminated(&self) -> bool {
        self.discarded.is_some_and(|d| d.terminate)
    }

    /// The variable of `vr` among those of `base_type`. Every get and set of a step passes
    /// here, so the error text is built apart (`no_variable`), only when there is one.
    #[inline]
    pub fn variable(&self, base_type: BaseType, vr: u32) -> CallResult<&'static Variable> {
        self.find(base_type, vr).ok_or_else(|| no_variable(base_type, vr))
    }

    /// The variable of `vr` among those of `base_type`, if there is one (no error built).
    #[inline]
    pub fn find(&self, base_type: BaseType, vr: u32) -> Option<&'static Variable> {
        let index = &self.vr_index[base_slot(base_type)];
        if index.is_empty() {
            M::INFO.find(base_type, vr)
        } else {
            let variables = M::INFO.variables;
            index
                .get(vr as usize)
                .and_then(|&position| variables.get(position as usize))
        }
    }

    /// Index into the value store of `vr`, for reading.
    #[inline]
    pub fn get_index(&self, base_type: BaseType, vr: u32) -> CallResult<usize> {
        self.variable(base_type, vr).map(|v| v.index)
    }

    /// Whether the standard lets `v` be set now.
    #[inline]
    fn may_set(&self, v: &Variable) -> bool {
        match (v.causality, v.variability) {
            (Causality::Input, _) => true,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Parameter, Variability::Fixed) => {
                matches!(self.machine, S::Instantiated | S::InitializationMode)
            }
            _ => false,
        }
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&self, v: &Variable) -> String {
        if v.causality == Causality::Parameter {
            format!(
                "{} is a fixed parameter and cannot be set after initialization (state {})",
                v.name,
                self.machine.name(self.standard)
            )
        } else {
            format!("{} has causality {} and cannot be set", v.name, v.causality.name())
        }
    }

    /// Checks every pair before it writes any, so a rejected call changes nothing. `valid`
    /// says whether a value may be stored, `invalid` why not (built only for a rejected one).
    #[inline]
    fn set<T>(
        &mut self,
        base_type: BaseType,
        vrs: &[u32],
        values: &[T],
        valid: impl Fn(&Variable, &T) -> bool,
        invalid: impl Fn(&Variable, &T) -> String,
        store: impl Fn(&mut Values, usize, &T),
    ) -> CallResult {
        self.require(allowed::SET)?;
        for (&vr, x) in vrs.iter().zip(values) {
            let v = self.variable(base_type, vr)?;
            if !self.may_set(v) {
                return Err(self.not_settable(v));
            }
            if !valid(v, x) {
                return Err(invalid(v, x));
            }
        }
        for (&vr, x) in vrs.iter().zip(values) {
            let index = self.get_index(base_type, vr)?;
            store(&mut self.values, index, x);
        }
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let lenient = M::accepts_invalid_inputs(&self.values);
        let valid =
            |v: &Variable, &x: &f64| (lenient && v.causality == Causality::Input) || (x.is_finite() && in_range(v, x));
        let invalid = |v: &Variable, &x: &f64| {
            if x.is_finite() {
                out_of_range(v, x)
            } else {
                format!("{} = {x}: the value is not finite", v.name)
            }
        };
        self.set(BaseType::Real, vrs, values, valid, invalid, |s, i, &x| s.real[i] = x)
    }

    /// FMI 2.0's fmi2SetInteger: Integers and Enumerations alike.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_integer_as(vrs, values, None)
    }

    /// Integers with `enumerations` = None, else only Enumerations (Some(true), FMI 3.0's
    /// Int64 calls) or only the others (Some(false), its Int32 calls). A value is stored
    /// as an i32, so a wider one must fit.
    pub fn set_integer_as<T: Copy + Into<i64>>(
        &mut self,
        vrs: &[u32],
        values: &[T],
        enumerations: Option<bool>,
    ) -> CallResult {
        let narrow = |x: T| i32::try_from(x.into()).ok();
        let valid = |v: &Variable, &x: &T| {
            integer_kind_matches(v, enumerations).is_ok() && narrow(x).is_some_and(|x| in_range(v, f64::from(x)))
        };
        let invalid = |v: &Variable, &x: &T| match (integer_kind_matches(v, enumerations), narrow(x)) {
            (Err(message), _) => message,
            (Ok(()), Some(x)) => out_of_range(v, f64::from(x)),
            (Ok(()), None) => format!("{} = {}: the value does not fit a 32-bit integer", v.name, x.into()),
        };
        self.set(BaseType::Integer, vrs, values, valid, invalid, |s, i, &x| {
            s.integer[i] = narrow(x).unwrap_or_default()
        })
    }

    /// Takes the C booleans as they are (`fmi2Boolean` an int, `fmi3Boolean` a byte; any
    /// non-zero value is true) to need no conversion buffer.
    pub fn set_boolean<B: Copy + Default + PartialEq>(&mut self, vrs: &[u32], values: &[B]) -> CallResult {
        self.set(
            BaseType::Boolean,
            vrs,
            values,
            |_, _| true,
            |_, _| String::new(),
            |s, i, &x| s.boolean[i] = x != B::default(),
        )
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[CString]) -> CallResult {
        self.set(
            BaseType::String,
            vrs,
            values,
            |_, _| true,
            |_, _| String::new(),
            |s, i, x| s.string[i] = x.clone(),
        )
    }

    /// Checks that fmi2Get* is allowed now; in initialization mode it also computes the
    /// initial outputs from the parameters and inputs set so far, on copies, so nothing
    /// changes. If the model cannot initialize yet (parameters not yet consistent), the
    /// start values are read, as before (likewise if it would compute a non-finite value).
    pub fn require_get(&mut self) -> CallResult {
        if !(self.standard.get_when_instantiated && self.machine == S::Instantiated) {
            self.require(allowed::GET)?;
        }
        self.init_preview = None;
        if self.machine == S::InitializationMode {
            self.init_preview = self.trial_initialization().ok().map(|(values, _)| values);
        }
        Ok(())
    }

    pub fn snapshot(&self) -> CallResult<Snapshot<M>> {
        self.require(allowed::ANY_BUT_FATAL)?;
        Ok(Snapshot {
            tag: guid_tag::<M>(),
            machine: self.machine,
            time_s: self.time_s,
            stop_time_s: self.stop_time_s,
            values: self.values.clone(),
            model: self.model.clone(),
        })
    }

    /// fmi2GetFMUstate into an existing snapshot: reuses its buffers.
    pub fn snapshot_into(&self, target: &mut Snapshot<M>) -> CallResult {
        self.require(allowed::ANY_BUT_FATAL)?;
        target.tag = guid_tag::<M>();
        target.machine = self.machine;
        target.time_s = self.time_s;
        target.stop_time_s = self.stop_time_s;
        target.values.clone_from(&self.values);
        target.model.clone_from(&self.model);
        Ok(())
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> CallResult {
        self.require(allowed::ANY_BUT_FATAL)?;
        if snapshot.tag != guid_tag::<M>() {
            return Err("the FMU state was not created by this FMU".into());
        }
        self.machine = snapshot.machine;
        self.time_s = snapshot.time_s;
        self.stop_time_s = snapshot.stop_time_s;
        self.values.clone_from(&snapshot.values);
        self.model.clone_from(&snapshot.model);
        // a discarded step's report belongs to the run that had it
        self.discarded = None;
        self.event(&format!("FMU state restored (t = {})", self.time_s));
        Ok(())
    }

    pub fn event_log(&self, message: &str) {
        self.event(message);
    }
}

/// The first Real the model computes (anything but an input, which holds what the
/// importer set and which a lenient model, see `Model::accepts_invalid_inputs`, may
/// allow to be non-finite) that is not finite.
fn first_non_finite_produced<M: Model>(values: &Values) -> Option<usize> {
    // Fast path for every step: one branch-free pass over all Reals (x * 0 is 0 for a
    // finite x, NaN otherwise), in four lanes so that it vectorizes (a single f64 sum may
    // not be reordered). Only if something is not finite are the variables walked to find
    // a computed one.
    let mut lanes = [0.0f64; 4];
    let chunks = values.real.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().map(|&x| x * 0.0).sum();
    for chunk in chunks {
        for (lane, &x) in lanes.iter_mut().zip(chunk) {
            *lane += x * 0.0;
        }
    }
    let probe = lanes.iter().sum::<f64>() + rest;
    if probe == 0.0 {
        return None;
    }
    M::INFO
        .variables
        .iter()
        .filter(|v| v.base_type == BaseType::Real && v.causality != Causality::Input)
        .map(|v| v.index)
        .find(|&i| !values.real[i].is_finite())
}

/// The name of the Real at store position `index`.
fn real_name<M: Model>(index: usize) -> &'static str {
    M::INFO
        .variables
        .iter()
        .find(|v| v.base_type == BaseType::Real && v.index == index)
        .map_or("an unnamed Real", |v| v.name)
}

/// Whether `v`, an Integer, may be read or written by a call that takes only
/// Enumerations (Some(true)) or only the other Integers (Some(false)); None takes both.
pub fn integer_kind_matches(v: &Variable, enumerations: Option<bool>) -> CallResult {
    match enumerations {
        Some(only) if only != v.enumeration => Err(wrong_integer_kind(v)),
        _ => Ok(()),
    }
}

#[cold]
#[inline(never)]
fn wrong_integer_kind(v: &Variable) -> String {
    if v.enumeration {
        format!("{} is an Enumeration: it is read and written as Int64", v.name)
    } else {
        format!("{} is an Int32: it is read and written as Int32", v.name)
    }
}

pub fn check_range(v: &Variable, x: f64) -> CallResult {
    if in_range(v, x) {
        Ok(())
    } else {
        Err(out_of_range(v, x))
    }
}

#[inline]
fn in_range(v: &Variable, x: f64) -> bool {
    !(v.min.is_some_and(|min| x < min) || v.max.is_some_and(|max| x > max))
}

#[cold]
#[inline(never)]
fn out_of_range(v: &Variable, x: f64) -> String {
    let unit = v.unit_suffix();
    format!(
        "{} = {x}{unit} is outside its range [{}, {}]{unit} in modelDescription.xml",
        v.name,
        v.min.map_or("-inf".into(), |m| m.to_string()),
        v.max.map_or("inf".into(), |m| m.to_string())
    )
}

#[cold]
#[inline(never)]
fn no_variable(base_type: BaseType, vr: u32) -> String {
    format!("no {} variable has value reference {vr}", base_type.name())
}
