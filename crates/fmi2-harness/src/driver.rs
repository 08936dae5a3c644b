//! A packaged `.fmu` (or a bare `.so` with its XML) driven the way a master drives it:
//! variables found by name in the shipped modelDescription.xml, all inputs set, one
//! fmi2DoStep, all outputs read, with no allocation per step. Used by the benchmarks, the
//! callgrind driver, the memcheck run and the packaged C-ABI suites.

use crate::session::{self, Session};
use fmi2::types::Fmi2Status;
use fmi2_import::{Api, Fmu, Vr};
use std::path::Path;

/// The master-facing variables of one FMU, from its XML.
pub struct Ports {
    pub guid: String,
    pub model_identifier: String,
    pub input_names: Vec<String>,
    pub input_vrs: Vec<Vr>,
    pub output_names: Vec<String>,
    pub output_vrs: Vec<Vr>,
    pub boolean_output_vrs: Vec<Vr>,
}

impl Ports {
    pub fn of(fmu: &Fmu) -> Ports {
        let pick = |causality: &str, kind: &str| -> Vec<(String, Vr)> {
            fmu.description
                .variables
                .iter()
                .filter(|v| v.causality == causality && v.kind == kind)
                .filter_map(|v| Some((v.name.clone(), v.vr()?)))
                .collect()
        };
        let (input_names, input_vrs) = pick("input", "Real").into_iter().unzip();
        let (output_names, output_vrs) = pick("output", "Real").into_iter().unzip();
        let boolean_output_vrs = pick("output", "Boolean").into_iter().map(|(_, vr)| vr).collect();
        Ports {
            guid: fmu.guid.clone(),
            model_identifier: fmu.model_identifier.clone(),
            input_names,
            input_vrs,
            output_names,
            output_vrs,
            boolean_output_vrs,
        }
    }
}

/// A loaded FMU binary with its ports.
pub struct Target {
    pub fmu: Fmu,
    pub ports: Ports,
}

impl Target {
    /// A packaged `.fmu`: unpacked into a temporary directory, its binary for this
    /// platform (linux64 .so, or win64 .dll under Wine) loaded.
    pub fn fmu(path: &Path) -> Result<Target, String> {
        Ok(Target::of(Fmu::open(path)?))
    }

    /// A bare shared library and the XML it was built from (GUID placeholder filled in
    /// from `guid`).
    pub fn so(path: &Path, xml: &str, guid: &str) -> Result<Target, String> {
        Ok(Target::of(Fmu::library(
            path,
            &xml.replace(fmi2_schema::GUID_PLACEHOLDER, guid),
        )?))
    }

    fn of(fmu: Fmu) -> Target {
        Target {
            ports: Ports::of(&fmu),
            fmu,
        }
    }

    pub fn api(&self) -> &Api {
        self.fmu.api()
    }

    /// An initialized instance.
    pub fn session(&self, name: &str) -> Session<'_> {
        session::initialized(self.api(), &self.ports.guid, name)
    }
}

/// Pre-computed input rows (cycled), so the measured step does not evaluate signals.
pub struct Stepper<'a> {
    pub session: Session<'a>,
    target: &'a Target,
    rows: Vec<Vec<f64>>,
    pub outputs: Vec<f64>,
    booleans: Vec<i32>,
    pub t_s: f64,
    pub h_s: f64,
    k: usize,
}

impl<'a> Stepper<'a> {
    pub fn new(target: &'a Target, h_s: f64, drive: fn(&str, f64, usize) -> f64) -> Stepper<'a> {
        let rows = (0..1000)
            .map(|i| {
                let t = i as f64 * h_s;
                target.ports.input_names.iter().map(|n| drive(n, t, 0)).collect()
            })
            .collect();
        Stepper {
            session: target.session("stepper"),
            target,
            rows,
            outputs: vec![0.0; target.ports.output_vrs.len()],
            booleans: vec![0; target.ports.boolean_output_vrs.len()],
            t_s: 0.0,
            h_s,
            k: 0,
        }
    }

    /// fmi2SetReal(all inputs) + fmi2DoStep + fmi2GetReal(all Real outputs) +
    /// fmi2GetBoolean(all Boolean outputs).
    #[inline]
    pub fn step(&mut self) {
        let p = &self.target.ports;
        let row = &self.rows[self.k % self.rows.len()];
        let s = &mut self.session;
        let ok = s.set_real(&p.input_vrs, row) == Fmi2Status::Ok
            && s.do_step(self.t_s, self.h_s) == Fmi2Status::Ok
            && s.get_real(&p.output_vrs, &mut self.outputs) == Fmi2Status::Ok
            && s.get_boolean(&p.boolean_output_vrs, &mut self.booleans) == Fmi2Status::Ok;
        assert!(ok, "a master step failed: {:?}", s.log());
        self.t_s += self.h_s;
        self.k += 1;
    }
}

/// The plant drives the observer for `duration_s` at `h_s`: the plant's outputs that
/// carry observer input names are copied across each step (Jacobi: both step from the
/// same communication point), the plant steers a J-turn-like ramp-and-hold. Returns the
/// last observer outputs (for a checksum).
pub fn coupled_run(plant: &Target, observer: &Target, duration_s: f64, h_s: f64) -> Vec<f64> {
    let mut ps = plant.session("plant");
    let mut os = observer.session("observer");
    let pp = &plant.ports;
    let op = &observer.ports;
    // Each observer input from the plant output of the same name.
    let from: Vec<usize> = op
        .input_names
        .iter()
        .map(|n| {
            pp.output_names
                .iter()
                .position(|m| m == n)
                .unwrap_or_else(|| panic!("the plant has no output {n}"))
        })
        .collect();
    let swa = pp
        .input_names
        .iter()
        .position(|n| n == "steeringWheelAngle")
        .expect("steering input");
    let mut plant_in: Vec<f64> = vec![0.0; pp.input_vrs.len()];
    assert_eq!(ps.get_real(&pp.input_vrs, &mut plant_in), Fmi2Status::Ok);
    let mut plant_out = vec![0.0; pp.output_vrs.len()];
    let mut obs_in = vec![0.0; op.input_vrs.len()];
    let mut obs_out = vec![0.0; op.output_vrs.len()];
    let n = (duration_s / h_s).round() as usize;
    for k in 0..n {
        let t = k as f64 * h_s;
        assert_eq!(ps.get_real(&pp.output_vrs, &mut plant_out), Fmi2Status::Ok);
        for (x, &j) in obs_in.iter_mut().zip(&from) {
            *x = plant_out[j];
        }
        plant_in[swa] = if t < 1.0 { 0.0 } else { 1.5 * ((t - 1.0) / 0.5).min(1.0) };
        let ok = ps.set_real(&pp.input_vrs, &plant_in) == Fmi2Status::Ok
            && os.set_real(&op.input_vrs, &obs_in) == Fmi2Status::Ok
            && ps.do_step(t, h_s) == Fmi2Status::Ok
            && os.do_step(t, h_s) == Fmi2Status::Ok
            && os.get_real(&op.output_vrs, &mut obs_out) == Fmi2Status::Ok;
        assert!(ok, "coupled step at t = {t} failed: {:?} {:?}", ps.log(), os.log());
    }
    obs_out
}

/// `fmu/<name>.fmu` of the workspace, with a hint if it is missing.
pub fn packaged(name: &str) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join("fmu").join(format!("{name}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu` first",
        path.display()
    );
    path
}

/// The Trivial FMU (the layer on a model that does nothing), built as the FMUs ship:
/// `cargo build --profile dist -p fmi2-trivial`. What the layer alone costs per step.
pub fn trivial() -> Target {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let xml = std::fs::read_to_string(dir.join("../fmi2-trivial/Trivial.xml")).expect("Trivial.xml");
    let so = dir.join("../../target/dist/libfmi2_trivial.so");
    assert!(
        so.exists(),
        "{} is missing: build it with `cargo build --profile dist -p fmi2-trivial`",
        so.display()
    );
    Target::so(&so, &xml, &fmi2_schema::guid(&xml)).expect("load the Trivial FMU")
}
