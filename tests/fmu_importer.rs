//! The packaged VelocityFrictionObserver.fmu through a C-API importer (dlopen via
//! libloading and the standard's call sequence), against the observer core called
//! directly, across threads and across a serialized FMU state.

use fmi2_import::fmi2_types::{FMI2_CO_SIMULATION, FMI2_MODEL_EXCHANGE, Fmi2Status};
use fmi2_import::{Fmu, Instance, Instantiation};
use observer::{Inputs, Observer, Params};
// INPUTS below is in the order of this flattening (the XML's input order).
use std::path::Path;
use velocity_friction_observer::input_guard::flatten;

const H_S: f64 = 0.001;
const INPUTS: [&str; 15] = [
    "ax",
    "ay",
    "yawRate",
    "delta_fl",
    "delta_fr",
    "delta_rl",
    "delta_rr",
    "omega_fl",
    "omega_fr",
    "omega_rl",
    "omega_rr",
    "torque_fl",
    "torque_fr",
    "torque_rl",
    "torque_rr",
];
const OUTPUTS: [&str; 21] = [
    "vx_est",
    "vy_est",
    "mu_est",
    "sideslip_est",
    "Fx_est_fl",
    "Fx_est_fr",
    "Fx_est_rl",
    "Fx_est_rr",
    "Fy_est_fl",
    "Fy_est_fr",
    "Fy_est_rl",
    "Fy_est_rr",
    "mu_lower",
    "mu_upper",
    "excitation",
    "mu_est_left",
    "mu_lower_left",
    "mu_upper_left",
    "mu_est_right",
    "mu_lower_right",
    "mu_upper_right",
];

fn fmu() -> Fmu {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu/VelocityFrictionObserver.fmu");
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu` first",
        path.display()
    );
    Fmu::open(&path).expect("the packaged FMU loads")
}

/// Sensor signals of a steady left turn at 80 km/h with ay = 5 m/s^2 from rigid-body
/// kinematics: rolling wheels, a small rear drive torque.
fn turn(t_s: f64) -> Inputs {
    let ramp = (t_s / 0.5).min(1.0);
    let (vx, vy, r) = (22.22, -0.3, 5.0 / 22.22 * ramp);
    let (lf, lr, b, reff) = (1.232, 1.468, 1.5, 0.353);
    let delta = 0.06 * ramp;
    let mut inputs = Inputs {
        ay_mps2: 5.0 * ramp,
        yaw_rate_radps: r,
        ..Inputs::default()
    };
    for (i, (side, front)) in [(1.0, true), (-1.0, true), (1.0, false), (-1.0, false)]
        .into_iter()
        .enumerate()
    {
        let d = if front { delta } else { 0.0 };
        let vxw = vx - side * b / 2.0 * r;
        let vyw = vy + if front { lf * r } else { -lr * r };
        inputs.delta_rad[i] = d;
        inputs.omega_radps[i] = (vxw * d.cos() + vyw * d.sin()) / reff;
        inputs.torque_nm[i] = if front { 0.0 } else { 60.0 };
    }
    inputs
}

struct Run {
    instance: Instance<'static>,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
}

impl Run {
    fn start(fmu: &Fmu, name: &str) -> Run {
        let mut instance = fmu.instantiate(name, false).unwrap();
        instance
            .checked("fmi2SetupExperiment", |i| i.setup_experiment(0.0, None))
            .unwrap();
        instance
            .checked("fmi2EnterInitializationMode", Instance::enter_initialization_mode)
            .unwrap();
        instance
            .checked("fmi2ExitInitializationMode", Instance::exit_initialization_mode)
            .unwrap();
        let vrs = |names: &[&str]| names.iter().map(|n| fmu.real_vr(n).unwrap()).collect::<Vec<_>>();
        Run {
            instance,
            inputs: vrs(&INPUTS),
            outputs: vrs(&OUTPUTS),
        }
    }

    /// Steps [k0, k1) and returns the outputs after each step.
    fn steps(&mut self, k0: usize, k1: usize) -> Vec<[f64; OUTPUTS.len()]> {
        (k0..k1)
            .map(|k| {
                let t = k as f64 * H_S;
                let i = &mut self.instance;
                let mut out = [0.0; OUTPUTS.len()];
                i.checked("fmi2SetReal", |i| i.set_real(&self.inputs, &flatten(&turn(t))))
                    .unwrap();
                i.checked("fmi2DoStep", |i| i.do_step(t, H_S)).unwrap();
                i.checked("fmi2GetReal", |i| i.get_real(&self.outputs, &mut out))
                    .unwrap();
                out
            })
            .collect()
    }
}

#[test]
fn fmu_matches_the_core_called_directly() {
    let fmu = fmu();
    let through_fmu = Run::start(&fmu, "a").steps(0, 3000);
    let mut core = Observer::new(Params::default()).unwrap();
    for (k, out) in through_fmu.iter().enumerate() {
        core.step(&turn(k as f64 * H_S), H_S).unwrap();
        let e = core.estimate();
        let direct = [
            e.vx_mps,
            e.vy_mps,
            e.mu,
            e.sideslip_rad,
            e.fx_n[0],
            e.fx_n[1],
            e.fx_n[2],
            e.fx_n[3],
            e.fy_n[0],
            e.fy_n[1],
            e.fy_n[2],
            e.fy_n[3],
            e.mu_lower,
            e.mu_upper,
            e.excitation,
            e.sides[0].mu,
            e.sides[0].mu_lower,
            e.sides[0].mu_upper,
            e.sides[1].mu,
            e.sides[1].mu_lower,
            e.sides[1].mu_upper,
        ];
        for (i, (a, b)) in out.iter().zip(direct).enumerate() {
            assert!(a.is_finite(), "{} not finite at step {k}", OUTPUTS[i]);
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{} differs at step {k}: {a} vs {b}",
                OUTPUTS[i]
            );
        }
    }
    // The turn is sensed: vx near the true 22.22 m/s.
    assert!((through_fmu.last().unwrap()[0] - 22.22).abs() < 0.3);
}

#[test]
fn an_instance_in_another_thread_gives_bit_identical_results() {
    let fmu = fmu();
    let here = Run::start(&fmu, "main").steps(0, 2000);
    let there = std::thread::scope(|s| s.spawn(|| Run::start(&fmu, "thread").steps(0, 2000)).join().unwrap());
    let bits = |rows: &[[f64; OUTPUTS.len()]]| rows.iter().flat_map(|r| r.map(f64::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&here), bits(&there));
}

#[test]
fn serialized_state_continues_bit_for_bit_in_a_new_instance() {
    let fmu = fmu();
    let mut first = Run::start(&fmu, "first");
    first.steps(0, 2000);
    let saved = first.instance.serialize_state().unwrap();
    let reference = first.steps(2000, 3000);
    let mut second = Run::start(&fmu, "second");
    assert_eq!(second.instance.restore_state(&saved), Fmi2Status::Ok);
    let continued = second.steps(2000, 3000);
    assert_eq!(
        reference.iter().flat_map(|r| r.map(f64::to_bits)).collect::<Vec<_>>(),
        continued.iter().flat_map(|r| r.map(f64::to_bits)).collect::<Vec<_>>()
    );
}

#[test]
fn wrong_guid_and_model_exchange_are_refused_with_a_message() {
    let fmu = fmu();
    let args = Instantiation::co_simulation("x", "{not-the-guid}", None);
    assert_eq!(args.fmu_type, FMI2_CO_SIMULATION);
    let log = fmu.instantiate_as(&args).err().expect("refused");
    assert!(log.iter().any(|m| m.contains("GUID")), "{log:?}");
    let args = Instantiation {
        fmu_type: FMI2_MODEL_EXCHANGE,
        ..Instantiation::co_simulation("x", &fmu.guid, None)
    };
    let log = fmu.instantiate_as(&args).err().expect("refused");
    assert!(log.iter().any(|m| m.contains("ModelExchange")), "{log:?}");
}

#[test]
fn errors_are_logged_through_the_callback_and_the_instance_stays_usable() {
    let fmu = fmu();
    let mut run = Run::start(&fmu, "errors");
    let err = run
        .instance
        .checked("fmi2DoStep", |i| i.do_step(0.0, -1.0))
        .unwrap_err();
    assert_eq!(err.status, Fmi2Status::Error);
    assert!(
        err.log
            .iter()
            .any(|m| m.contains("fmi2DoStep") && m.contains("communicationStepSize")),
        "{err}"
    );
    let nan = [run.inputs[0]];
    let err = run
        .instance
        .checked("fmi2SetReal", |i| i.set_real(&nan, &[f64::NAN]))
        .unwrap_err();
    assert!(err.to_string().contains("not finite"), "{err}");
    run.steps(0, 10);
    assert!(run.instance.log().iter().all(|r| r.category == "logStatusError"));
}
