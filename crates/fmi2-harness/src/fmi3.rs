//! The FMI 3.0 contract suite through our own importer (`fmi3-import`), on the binary that
//! ships in `fmu/fmi3/<ModelIdentifier>.fmu` for the platform the test runs on (x86-64
//! natively, x86_64-windows under Wine, aarch64-linux under qemu). The same [`Spec`] as
//! the FMI 2.0 suite: FMI 3.0's description is generated from the same source, so names
//! and value references agree. fmpy's `FMU3Slave` runs the same contract from Python
//! (tests/python/test_fmi3.py); this suite runs it on every platform we ship.

use crate::session::Spec;
use fmi3_import::{Fmu, Instance, Instantiation, Status, StepResult, Vr};
use fmi3_sys::*;
use std::path::PathBuf;

/// `fmu/fmi3/<ModelIdentifier>.fmu`, which `cargo xtask fmu` writes.
pub fn packaged(model_identifier: &str) -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fmu/fmi3")
        .join(format!("{model_identifier}.fmu"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu` first",
        path.display()
    );
    path
}

pub fn open(model_identifier: &str) -> Fmu {
    Fmu::open(&packaged(model_identifier)).unwrap_or_else(|e| panic!("{e}"))
}

const H_S: f64 = 1e-3;

/// Instance `k` of the spec, initialized with its inputs at t = 0 and in step mode.
pub fn initialized(fmu: &Fmu, spec: &Spec, k: usize) -> Instance {
    let mut i = fmu
        .instantiate(&format!("contract{k}"), false)
        .unwrap_or_else(|e| panic!("{e}"));
    initialize(&mut i, spec, k);
    i
}

/// From Instantiated to step mode, with instance `k`'s inputs at t = 0.
fn initialize(i: &mut Instance, spec: &Spec, k: usize) {
    let st = i.enter_initialization_mode(0.0, None);
    i.expect_ok(st, "fmi3EnterInitializationMode");
    let mut u = vec![0.0; spec.inputs.len()];
    spec.input_values(0.0, k, &mut u);
    let st = i.set_float64(&spec.input_vrs, &u);
    i.expect_ok(st, "fmi3SetFloat64 of the inputs");
    let st = i.exit_initialization_mode();
    i.expect_ok(st, "fmi3ExitInitializationMode");
}

/// `n` master steps of instance `k` from `t_s`: set the inputs, fmi3DoStep (whose
/// out-arguments must say: no event, no termination, no early return, the step's end
/// reached), get the outputs. Returns the end time and every output as bits. The steps
/// keep the right to restore an earlier state (noSetFMUStatePriorToCurrentPoint = false),
/// which the round-trip check uses.
pub fn run(i: &mut Instance, spec: &Spec, k: usize, mut t_s: f64, n: usize) -> (f64, Vec<u64>) {
    let mut u = vec![0.0; spec.inputs.len()];
    let mut y = vec![0.0; spec.outputs.len()];
    let mut trace = Vec::with_capacity(n * y.len());
    for _ in 0..n {
        spec.input_values(t_s, k, &mut u);
        let st = i.set_float64(&spec.input_vrs, &u);
        i.expect_ok(st, "fmi3SetFloat64");
        let (st, out) = i.do_step_as(t_s, H_S, false);
        i.expect_ok(st, "fmi3DoStep");
        let reached = StepResult {
            last_successful_time_s: t_s + H_S,
            ..StepResult::default()
        };
        assert_eq!(out, reached, "fmi3DoStep's out-arguments at t = {t_s} s");
        t_s += H_S;
        let st = i.get_float64(&spec.output_vrs, &mut y);
        i.expect_ok(st, "fmi3GetFloat64");
        trace.extend(y.iter().map(|v| v.to_bits()));
    }
    (t_s, trace)
}

/// The error messages the FMU logged since `from`.
fn errors_since(i: &Instance, from: usize) -> Vec<String> {
    i.log().records()[from..]
        .iter()
        .filter(|r| r.status == FMI3_ERROR)
        .map(|r| r.message.clone())
        .collect()
}

#[track_caller]
fn assert_refused(i: &Instance, status: Status, from: usize, says: &str) {
    assert_eq!(status, Status::ERROR, "expected fmi3Error ({says})");
    let errors = errors_since(i, from);
    assert!(
        errors.iter().any(|m| m.contains(says)),
        "no logged error says \"{says}\": {errors:?}"
    );
}

/// FMI 3.0's Co-Simulation state machine (section 4.2.1) as the FMU must keep it: values
/// readable right after instantiation, a step refused before initialization and after
/// termination, event mode refused (not declared), fmi3Reset back to the start so that a
/// second run repeats the first bit for bit.
pub fn state_machine(fmu: &Fmu, spec: &Spec) {
    let mut i = fmu.instantiate("machine", false).unwrap();
    let mut y = vec![0.0; spec.outputs.len()];
    let st = i.get_float64(&spec.output_vrs, &mut y);
    i.expect_ok(st, "FMI 3.0 lets an importer get values in Instantiated");
    let from = i.log().len();
    let (st, _) = i.do_step(0.0, H_S);
    assert_refused(&i, st, from, "fmi3DoStep: not allowed in state Instantiated");
    let from = i.log().len();
    let st = i.exit_initialization_mode();
    assert_refused(&i, st, from, "not allowed in state Instantiated");
    drop(i);

    let mut i = initialized(fmu, spec, 0);
    let (_, first) = run(&mut i, spec, 0, 0.0, 200);
    let from = i.log().len();
    let st = i.enter_event_mode();
    assert_refused(&i, st, from, "fmi3EnterEventMode: not supported");
    let st = i.terminate();
    i.expect_ok(st, "fmi3Terminate");
    let from = i.log().len();
    let (st, _) = i.do_step(0.2, H_S);
    assert_refused(&i, st, from, "fmi3DoStep: not allowed in state Terminated");
    let st = i.reset();
    i.expect_ok(st, "fmi3Reset");
    initialize(&mut i, spec, 0);
    let (_, again) = run(&mut i, spec, 0, 0.0, 200);
    assert!(first == again, "a run after fmi3Reset differs from the first");
}

/// Bad arguments are fmi3Error with a logged sentence, never a crash, and change nothing:
/// the run goes on exactly as one without them. NULL instance, unknown value reference,
/// a value count that is not the reference count, the wrong type, time (value reference
/// 0) set, NULL out-arguments of fmi3DoStep, a negative step.
pub fn bad_arguments_change_nothing(fmu: &Fmu, spec: &Spec) {
    let api = *fmu.api();
    let mut i = initialized(fmu, spec, 0);
    let (t, _) = run(&mut i, spec, 0, 0.0, 100);
    let mut reference = initialized(fmu, spec, 0);
    let (_, _) = run(&mut reference, spec, 0, 0.0, 100);

    let null = std::ptr::null_mut();
    // two slots, though one is asked for: an FMU that believed nValues would write the
    // second, not past the buffer
    let mut x = [0.0f64; 2];
    let vr: [Vr; 1] = [spec.output_vrs[0]];
    // SAFETY: NULL instances with valid arrays: the FMU must check the instance first.
    unsafe {
        assert_eq!(
            (api.get_float64)(null, vr.as_ptr(), 1, x.as_mut_ptr(), 1),
            Status::ERROR
        );
        assert_eq!((api.set_float64)(null, vr.as_ptr(), 1, x.as_ptr(), 1), Status::ERROR);
        assert_eq!((api.terminate)(null), Status::ERROR);
        assert_eq!((api.exit_initialization_mode)(null), Status::ERROR);
        (api.free_instance)(null);
    }
    let from = i.log().len();
    let st = i.get_float64(&[999_999], &mut x[..1]);
    assert_refused(&i, st, from, "999999");
    let from = i.log().len();
    // SAFETY: `vr` holds one element, `x` the two the FMU is told of.
    let st = unsafe { (api.get_float64)(i.raw(), vr.as_ptr(), 1, x.as_mut_ptr(), 2) };
    assert_eq!(st, Status::ERROR, "nValues 2 for one scalar reference");
    assert!(!errors_since(&i, from).is_empty(), "a count mismatch is logged");
    let from = i.log().len();
    let mut n = [0i32; 1];
    let st = i.get_int32(&vr, &mut n);
    assert_eq!(st, Status::ERROR, "fmi3GetInt32 of a Float64 output");
    assert!(!errors_since(&i, from).is_empty(), "a type mismatch is logged");
    let from = i.log().len();
    let st = i.set_float64(&[0], &[1.0]);
    assert_refused(&i, st, from, "is the independent variable");
    let mut time = [f64::NAN];
    let st = i.get_float64(&[0], &mut time);
    i.expect_ok(st, "fmi3GetFloat64 of time");
    assert_eq!(time[0], t, "value reference 0 reads the instance's time");
    let from = i.log().len();
    // SAFETY: NULL out-arguments: the FMU must refuse rather than write through them.
    let st = unsafe {
        (api.do_step)(
            i.raw(),
            t,
            H_S,
            FMI3_TRUE,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(st, Status::ERROR, "NULL out-arguments of fmi3DoStep");
    assert!(!errors_since(&i, from).is_empty(), "NULL out-arguments are logged");
    let from = i.log().len();
    let (st, _) = i.do_step(t, -H_S);
    assert_eq!(st, Status::ERROR, "a negative step");
    assert!(!errors_since(&i, from).is_empty(), "a negative step is logged");

    let (_, after) = run(&mut i, spec, 0, t, 100);
    let (_, expected) = run(&mut reference, spec, 0, t, 100);
    assert!(after == expected, "the refused calls changed the run");
}

/// Instantiation refusals: a wrong instantiation token, a NULL instance name, Model
/// Exchange (a Co-Simulation FMU only): NULL and a logged sentence, through the callback.
pub fn instantiation_refusals(fmu: &Fmu) {
    let path = fmu.resource_path().to_string();
    let refused = |args: &Instantiation| fmu.instantiate_as(args).err().expect("NULL expected");
    let log = refused(&Instantiation::co_simulation("x", "{not-the-token}", Some(&path)));
    assert!(log.iter().any(|m| m.contains("{not-the-token}")), "{log:?}");
    let quiet = Instantiation {
        log_message: false,
        ..Instantiation::co_simulation("x", "{not-the-token}", Some(&path))
    };
    assert!(refused(&quiet).is_empty(), "no callback, no message, no crash");
    let log = fmi_import::Log::default();
    let environment = (&log as *const fmi_import::Log).cast_mut().cast();
    let token = std::ffi::CString::new(fmu.instantiation_token.as_str()).unwrap();
    // SAFETY: a NULL name, valid other arguments; the log outlives the call.
    let instance = unsafe {
        (fmu.api().instantiate_co_simulation)(
            std::ptr::null(),
            token.as_ptr(),
            std::ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            FMI3_FALSE,
            std::ptr::null(),
            0,
            environment,
            Some(fmi3_import::log_message),
            None,
        )
    };
    assert!(instance.is_null(), "a NULL instance name was accepted");
    let messages = log.last_messages(usize::MAX);
    assert!(messages.iter().any(|m| m.contains("instanceName")), "{messages:?}");
    let name = c"me";
    // SAFETY: valid strings; the log outlives the call, and the FMU returns NULL.
    let instance = unsafe {
        (fmu.api().instantiate_model_exchange)(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            FMI3_FALSE,
            FMI3_FALSE,
            environment,
            Some(fmi3_import::log_message),
        )
    };
    assert!(instance.is_null(), "Model Exchange instantiated");
    let messages = log.last_messages(usize::MAX);
    assert!(messages.iter().any(|m| m.contains("Co-Simulation")), "{messages:?}");
}

/// An FMU state taken, serialized, restored in the same instance and in a new one: the
/// run from there repeats bit for bit. Bytes from FMI 2.0's interface (its envelope, of
/// a state of this very model) and truncated bytes are refused and change nothing.
pub fn state_round_trip(fmu: &Fmu, spec: &Spec) {
    let mut i = initialized(fmu, spec, 0);
    let (t, _) = run(&mut i, spec, 0, 0.0, 300);
    let bytes = i.serialize_state().expect("fmi3GetFMUState + fmi3SerializeFMUState");
    let (t_end, first) = run(&mut i, spec, 0, t, 300);
    let st = i.restore_state(&bytes);
    i.expect_ok(st, "fmi3DeserializeFMUState + fmi3SetFMUState");
    assert_eq!(
        run(&mut i, spec, 0, t, 300),
        (t_end, first.clone()),
        "restored in the same instance"
    );
    let mut other = initialized(fmu, spec, 0);
    let st = other.restore_state(&bytes);
    other.expect_ok(st, "a state restored in another instance");
    assert_eq!(
        run(&mut other, spec, 0, t, 300),
        (t_end, first),
        "restored in another instance"
    );

    // Refused restores leave the instance where it was: on at t_end, as `other` is.
    let from = i.log().len();
    let fmi2_bytes = crate::checks::forge_state(spec.guid(), &bytes[8..]);
    let st = i.restore_state(&fmi2_bytes);
    assert_refused(&i, st, from, "not a serialized fmi3 FMU state");
    let from = i.log().len();
    let st = i.restore_state(&bytes[..bytes.len() / 2]);
    assert_eq!(st, Status::ERROR, "half a state");
    assert!(!errors_since(&i, from).is_empty(), "half a state is logged");
    assert_eq!(
        run(&mut i, spec, 0, t_end, 50),
        run(&mut other, spec, 0, t_end, 50),
        "a refused restore changed the instance"
    );
}

/// Instances on four threads at once, each with its own inputs, give what each gives
/// alone: no state shared between instances.
pub fn threads_equal_sequential(fmu: &Fmu, spec: &Spec, steps: usize) {
    let alone: Vec<Vec<u64>> = (0..4)
        .map(|k| run(&mut initialized(fmu, spec, k), spec, k, 0.0, steps).1)
        .collect();
    let mut instances: Vec<Instance> = (0..4).map(|k| initialized(fmu, spec, k)).collect();
    let together: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = instances
            .iter_mut()
            .enumerate()
            .map(|(k, i)| scope.spawn(move || run(i, spec, k, 0.0, steps).1))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a thread panicked"))
            .collect()
    });
    for (k, (a, b)) in alone.iter().zip(&together).enumerate() {
        assert!(a == b, "instance {k} on a thread differs from its run alone");
    }
}

/// The FMI 3.0 interface of the binary gives the FMI 2.0 interface's outputs bit for bit
/// (the FMI 2.0 archive's binary for this platform, loaded beside it).
pub fn same_bits_as_fmi2(fmu: &Fmu, spec: &Spec, fmi2: &crate::driver::Target, steps: usize) {
    let mut s = crate::session::initialized_as(fmi2.api(), spec.guid(), "fmi2", |s| {
        let mut u = vec![0.0; spec.inputs.len()];
        spec.input_values(0.0, 0, &mut u);
        let st = s.set_real(&spec.input_vrs, &u);
        s.expect_ok(st, "fmi2SetReal");
    });
    let (mut u, mut y) = (vec![0.0; spec.inputs.len()], vec![0.0; spec.outputs.len()]);
    let mut fmi2_trace = Vec::new();
    for k in 0..steps {
        crate::checks::master_step(&mut s, spec, k as f64 * H_S, H_S, 0, &mut u, &mut y);
        fmi2_trace.extend(y.iter().map(|v| v.to_bits()));
    }
    let mut i = initialized(fmu, spec, 0);
    let mut fmi3_trace = Vec::new();
    for k in 0..steps {
        fmi3_trace.extend(run(&mut i, spec, 0, k as f64 * H_S, 1).1);
    }
    assert!(fmi2_trace == fmi3_trace, "FMI 3.0 and FMI 2.0 outputs differ");
}

/// Expands to the FMI 3.0 suite's tests for the packaged archive of `$model_identifier`.
#[macro_export]
macro_rules! fmi3_suite {
    ($model_identifier:expr, $spec:expr, $concurrent_steps:expr) => {
        use $crate::fmi3;

        fn fmu() -> &'static $crate::fmi3_import::Fmu {
            static PACKAGED: std::sync::OnceLock<$crate::fmi3_import::Fmu> = std::sync::OnceLock::new();
            PACKAGED.get_or_init(|| fmi3::open($model_identifier))
        }

        fn spec() -> $crate::Spec {
            $spec
        }

        /// The folders `cargo xtask fmu` writes, named here and not by the importer's rule.
        #[test]
        fn the_packaged_binary_is_the_one_for_this_platform() {
            let folder = if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
                "binaries/x86_64-linux"
            } else if cfg!(all(target_arch = "aarch64", target_os = "linux")) {
                "binaries/aarch64-linux"
            } else if cfg!(all(target_arch = "x86_64", windows)) {
                "binaries/x86_64-windows"
            } else {
                panic!("cargo xtask fmu builds no binary for this platform")
            };
            let extension = if cfg!(windows) { "dll" } else { "so" };
            let expected = std::path::Path::new(folder).join(format!("{}.{extension}", $model_identifier));
            assert!(fmu().binary.ends_with(&expected), "{}", fmu().binary.display());
        }

        #[test]
        fn the_state_machine_is_fmi3s() {
            fmi3::state_machine(fmu(), &spec());
        }

        #[test]
        fn bad_arguments_are_logged_errors_that_change_nothing() {
            fmi3::bad_arguments_change_nothing(fmu(), &spec());
        }

        #[test]
        fn instantiation_refusals_are_logged() {
            fmi3::instantiation_refusals(fmu());
        }

        #[test]
        fn fmu_state_round_trips_bit_for_bit() {
            fmi3::state_round_trip(fmu(), &spec());
        }

        #[test]
        fn four_threads_give_the_sequential_bits() {
            fmi3::threads_equal_sequential(fmu(), &spec(), $concurrent_steps);
        }

        /// Needs the FMI 2.0 archive's binary for this platform: none for aarch64-linux.
        #[test]
        fn the_fmi2_archive_gives_the_same_bits() {
            let fmi2 = $crate::driver::Target::fmu(&$crate::driver::packaged($model_identifier))
                .unwrap_or_else(|e| panic!("{e}"));
            fmi3::same_bits_as_fmi2(fmu(), &spec(), &fmi2, $concurrent_steps);
        }
    };
}
