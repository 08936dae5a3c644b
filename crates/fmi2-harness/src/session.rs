//! Instances of the FMU under test ([`Session`], the importer's one safe `Instance`) set up
//! the way the checks need them, and the variable list of its model description.

use fmi2::{BaseType, Causality, ModelInfo, Variable};
use fmi2_import::{Api, Instantiation, LoggerKind, Vr};

/// An instance of the FMU under test. Dropping it calls fmi2FreeInstance.
pub type Session<'a> = fmi2_import::Instance<'a>;

/// fmi2Instantiate as a Co-Simulation FMU with a resource location that does not exist
/// (the FMUs need no resources); `None` when it returns NULL.
pub fn instantiate<'a>(
    api: &'a Api,
    guid: &str,
    name: &str,
    logger: LoggerKind,
    logging_on: bool,
) -> Option<Session<'a>> {
    instantiate_with(
        api,
        guid,
        name,
        logger,
        logging_on,
        Some("file:///nonexistent/resources"),
    )
}

pub fn instantiate_with<'a>(
    api: &'a Api,
    guid: &str,
    name: &str,
    logger: LoggerKind,
    logging_on: bool,
    resource_location: Option<&str>,
) -> Option<Session<'a>> {
    let args = Instantiation {
        logger,
        logging_on,
        ..Instantiation::co_simulation(name, guid, resource_location)
    };
    // SAFETY: the harness's tables are the linked-in FMU's (`linked_api!`) or those of a
    // `driver::Target` whose library stays loaded while its sessions live (they borrow it).
    unsafe { Session::instantiate(api, &args) }.ok()
}

/// Instantiated, set up at t = 0 and initialized.
pub fn initialized<'a>(api: &'a Api, guid: &str, name: &str) -> Session<'a> {
    initialized_as(api, guid, name, |_| {})
}

/// Instantiated, set up at t = 0, `configure`d (parameters) and initialized.
pub fn initialized_as<'a>(
    api: &'a Api,
    guid: &str,
    name: &str,
    configure: impl FnOnce(&mut Session<'a>),
) -> Session<'a> {
    let mut s = instantiate(api, guid, name, LoggerKind::Recording, false).expect("fmi2Instantiate");
    let st = s.setup_experiment(0.0, None);
    s.expect_ok(st, "fmi2SetupExperiment");
    configure(&mut s);
    let st = s.enter_initialization_mode();
    s.expect_ok(st, "fmi2EnterInitializationMode");
    let st = s.exit_initialization_mode();
    s.expect_ok(st, "fmi2ExitInitializationMode");
    s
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
