//! One FMU instance driven through an [`Api`] table, with a logger that records what the
//! FMU says, and the variable list of its model description.

use fmi2::types::*;
use fmi2::{BaseType, Causality, ModelInfo, Variable};
use fmi2_import::{Api, Callbacks, LoggerKind, Vr};
use std::ffi::{CString, c_int};

/// An instance of an FMU. Dropping it calls fmi2FreeInstance.
pub struct Session<'a> {
    pub api: &'a Api,
    pub c: Fmi2Component,
    pub callbacks: Box<Callbacks>,
}

// SAFETY: FMI lets an instance be used from any one thread at a time; `&mut self` on
// every call enforces that, and the callbacks' log is behind a mutex.
unsafe impl Send for Session<'_> {}

impl<'a> Session<'a> {
    /// fmi2Instantiate as a Co-Simulation FMU; `None` when it returns NULL.
    pub fn instantiate(api: &'a Api, guid: &str, name: &str, logger: LoggerKind, logging_on: bool) -> Option<Self> {
        Self::instantiate_with(
            api,
            guid,
            name,
            logger,
            logging_on,
            Some("file:///nonexistent/resources"),
        )
    }

    pub fn instantiate_with(
        api: &'a Api,
        guid: &str,
        name: &str,
        logger: LoggerKind,
        logging_on: bool,
        resource_location: Option<&str>,
    ) -> Option<Self> {
        let callbacks = Callbacks::new(logger);
        let name = CString::new(name).ok()?;
        let guid = CString::new(guid).ok()?;
        let location = resource_location.map(|l| CString::new(l).unwrap_or_default());
        // SAFETY: all pointers are valid for the call; the callbacks outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                location.as_ref().map_or(std::ptr::null(), |l| l.as_ptr()),
                &callbacks.functions,
                FMI2_FALSE,
                c_int::from(logging_on),
            )
        };
        (!c.is_null()).then_some(Session { api, c, callbacks })
    }

    /// Instantiated, set up at t = 0 and initialized.
    pub fn initialized(api: &'a Api, guid: &str, name: &str) -> Self {
        Self::initialized_as(api, guid, name, |_| {})
    }

    /// Instantiated, set up at t = 0, `configure`d (parameters) and initialized.
    pub fn initialized_as(api: &'a Api, guid: &str, name: &str, configure: impl FnOnce(&mut Self)) -> Self {
        let mut s = Self::instantiate(api, guid, name, LoggerKind::Recording, false).expect("fmi2Instantiate");
        let st = s.setup_experiment(0.0, None);
        s.expect_ok(st, "fmi2SetupExperiment");
        configure(&mut s);
        let st = s.enter_initialization_mode();
        s.expect_ok(st, "fmi2EnterInitializationMode");
        let st = s.exit_initialization_mode();
        s.expect_ok(st, "fmi2ExitInitializationMode");
        s
    }

    pub fn expect_ok(&self, status: Fmi2Status, what: &str) {
        assert_eq!(status, Fmi2Status::Ok, "{what}: {:?}", self.callbacks.records());
    }

    pub fn setup_experiment(&mut self, start_s: f64, stop_s: Option<f64>) -> Fmi2Status {
        let defined = c_int::from(stop_s.is_some());
        unsafe { (self.api.setup_experiment)(self.c, FMI2_FALSE, 0.0, start_s, defined, stop_s.unwrap_or(0.0)) }
            .expect_known()
    }
    pub fn enter_initialization_mode(&mut self) -> Fmi2Status {
        unsafe { (self.api.enter_initialization_mode)(self.c) }.expect_known()
    }
    pub fn exit_initialization_mode(&mut self) -> Fmi2Status {
        unsafe { (self.api.exit_initialization_mode)(self.c) }.expect_known()
    }
    pub fn terminate(&mut self) -> Fmi2Status {
        unsafe { (self.api.terminate)(self.c) }.expect_known()
    }
    pub fn reset(&mut self) -> Fmi2Status {
        unsafe { (self.api.reset)(self.c) }.expect_known()
    }
    pub fn do_step(&mut self, t_s: f64, h_s: f64) -> Fmi2Status {
        unsafe { (self.api.do_step)(self.c, t_s, h_s, FMI2_TRUE) }.expect_known()
    }
    pub fn set_real(&mut self, vrs: &[Vr], values: &[f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }.expect_known()
    }
    pub fn get_real(&mut self, vrs: &[Vr], values: &mut [f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }.expect_known()
    }
    pub fn set_integer(&mut self, vrs: &[Vr], values: &[i32]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.set_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }.expect_known()
    }
    pub fn get_integer(&mut self, vrs: &[Vr], values: &mut [i32]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }.expect_known()
    }
    pub fn set_boolean(&mut self, vrs: &[Vr], values: &[i32]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.set_boolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }.expect_known()
    }
    pub fn get_boolean(&mut self, vrs: &[Vr], values: &mut [i32]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }.expect_known()
    }
    pub fn set_string(&mut self, vrs: &[Vr], values: &[&str]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        let owned: Vec<CString> = values.iter().map(|v| CString::new(*v).expect("no NUL byte")).collect();
        let pointers: Vec<*const std::ffi::c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe { (self.api.set_string)(self.c, vrs.as_ptr(), vrs.len(), pointers.as_ptr()) }.expect_known()
    }
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap_or_default())
            .collect();
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let p = if ptrs.is_empty() {
            std::ptr::null()
        } else {
            ptrs.as_ptr()
        };
        unsafe { (self.api.set_debug_logging)(self.c, c_int::from(on), ptrs.len(), p) }.expect_known()
    }

    /// fmi2GetFMUstate + size + serialize + free.
    pub fn serialize_state(&mut self) -> Result<Vec<u8>, Fmi2Status> {
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        let s = unsafe { (self.api.get_fmu_state)(self.c, &mut state) }.expect_known();
        if s != Fmi2Status::Ok {
            return Err(s);
        }
        let mut size = 0;
        let mut result = Err(unsafe { (self.api.serialized_fmu_state_size)(self.c, state, &mut size) }.expect_known());
        if result == Err(Fmi2Status::Ok) {
            let mut bytes = vec![0u8; size];
            let s = unsafe { (self.api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr().cast(), size) }
                .expect_known();
            result = if s == Fmi2Status::Ok { Ok(bytes) } else { Err(s) };
        }
        unsafe { (self.api.free_fmu_state)(self.c, &mut state) }.expect_known();
        result
    }

    /// fmi2DeSerializeFMUstate + set + free.
    pub fn restore_state(&mut self, bytes: &[u8]) -> Fmi2Status {
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        let s = unsafe { (self.api.de_serialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state) }
            .expect_known();
        if s != Fmi2Status::Ok {
            return s;
        }
        let s = unsafe { (self.api.set_fmu_state)(self.c, state) }.expect_known();
        unsafe { (self.api.free_fmu_state)(self.c, &mut state) }.expect_known();
        s
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from this table's fmi2Instantiate and is freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}

/// The variables of a model description that a master wires: Real inputs and outputs.
pub struct Spec {
    pub info: &'static ModelInfo,
    pub inputs: Vec<&'static Variable>,
    pub outputs: Vec<&'static Variable>,
    pub input_vrs: Vec<Vr>,
    pub output_vrs: Vec<Vr>,
    /// Input value for (variable name, time, instance number): a signal that keeps the
    /// model busy (a turn for the vehicle models), so that results can differ.
    pub drive: fn(&str, f64, usize) -> f64,
    /// Sets instance `k`'s parameters before initialization, for a model whose instances
    /// differ by parameters rather than inputs (a driver with no inputs).
    pub configure: fn(&mut Session, usize),
}

impl Spec {
    pub fn new(info: &'static ModelInfo, drive: fn(&str, f64, usize) -> f64) -> Spec {
        let reals = |c: Causality| -> Vec<&'static Variable> {
            info.variables
                .iter()
                .filter(|v| v.base_type == BaseType::Real && v.causality == c)
                .collect()
        };
        let inputs = reals(Causality::Input);
        let outputs = reals(Causality::Output);
        Spec {
            input_vrs: inputs.iter().map(|v| v.value_reference).collect(),
            output_vrs: outputs.iter().map(|v| v.value_reference).collect(),
            inputs,
            outputs,
            info,
            drive,
            configure: |_, _| {},
        }
    }

    /// The same spec, with `configure` setting instance `k`'s parameters.
    pub fn configured(self, configure: fn(&mut Session, usize)) -> Spec {
        Spec { configure, ..self }
    }

    /// The input vector at time `t_s` for instance `k`, clamped into the XML's bounds.
    pub fn input_values(&self, t_s: f64, k: usize, out: &mut [f64]) {
        for (v, slot) in self.inputs.iter().zip(out.iter_mut()) {
            let x = (self.drive)(v.name, t_s, k);
            *slot = x.clamp(v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
        }
    }

    pub fn guid(&self) -> &'static str {
        self.info.guid
    }
}
