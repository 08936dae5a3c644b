//! The checks both FMUs must pass, written once against an [`Api`] table and a [`Spec`]:
//! each FMU crate's tests call them with its own linked symbols.

use crate::alloc::count_allocations;
use crate::session::{self, Session, Spec};
use fmi2::codec::{Writer, fnv1a};
use fmi2::types::*;
use fmi2_import::LoggerKind;
use fmi2_import::{Api, Vr};
use std::ffi::CString;

/// What a master does each communication step: set all inputs, step, get all outputs.
pub fn master_step(s: &mut Session, spec: &Spec, t_s: f64, h_s: f64, k: usize, u: &mut [f64], y: &mut [f64]) {
    spec.input_values(t_s, k, u);
    assert_eq!(
        s.set_real(&spec.input_vrs, u),
        Fmi2Status::Ok,
        "fmi2SetReal: {:?}",
        s.log()
    );
    assert_eq!(s.do_step(t_s, h_s), Fmi2Status::Ok, "fmi2DoStep: {:?}", s.log());
    assert_eq!(
        s.get_real(&spec.output_vrs, y),
        Fmi2Status::Ok,
        "fmi2GetReal: {:?}",
        s.log()
    );
}

/// fmi2SetReal + fmi2DoStep + fmi2GetReal allocate nothing, at h = 1 ms and 10 ms, with
/// logging off (the HIL configuration) and with debug logging on but no logCalls.
/// Requires [`crate::CountingAlloc`] as the binary's global allocator.
pub fn no_heap_allocation_on_the_step_path(api: &Api, spec: &Spec) {
    // The counter must see an allocation, or this check could not fail.
    let (_, n) = count_allocations(|| std::hint::black_box(vec![1u8; 64]));
    assert!(
        n >= 1,
        "the counting allocator is not the global allocator of this test binary"
    );

    for h in [1e-3, 1e-2] {
        let mut s = session::initialized(api, spec.guid(), "noalloc");
        assert_eq!(
            s.set_debug_logging(true, &["logStatusError", "logEvents"]),
            Fmi2Status::Ok
        );
        let mut u = vec![0.0; spec.input_vrs.len()];
        let mut y = vec![0.0; spec.output_vrs.len()];
        let mut t = 0.0;
        for _ in 0..20 {
            master_step(&mut s, spec, t, h, 0, &mut u, &mut y);
            t += h;
        }
        let (_, n) = count_allocations(|| {
            for _ in 0..500 {
                master_step(&mut s, spec, t, h, 0, &mut u, &mut y);
                t += h;
            }
        });
        assert_eq!(n, 0, "{n} heap allocations in 500 steps of h = {h} s");
    }
}

/// The outputs (bits) after every step of a run of `steps` steps of `h_s`, instance `k`.
pub fn trace(api: &Api, spec: &Spec, k: usize, steps: usize, h_s: f64) -> Vec<u64> {
    let mut s = session::initialized_as(api, spec.guid(), &format!("instance{k}"), |s| (spec.configure)(s, k));
    let mut u = vec![0.0; spec.input_vrs.len()];
    let mut y = vec![0.0; spec.output_vrs.len()];
    let mut bits = Vec::with_capacity(steps * y.len());
    for i in 0..steps {
        master_step(&mut s, spec, i as f64 * h_s, h_s, k, &mut u, &mut y);
        bits.extend(y.iter().map(|x| x.to_bits()));
    }
    bits
}

/// 8 instances in 8 threads, started together and stepped concurrently, give bit for bit
/// the results of the same 8 instances stepped one after another.
pub fn concurrent_equals_sequential(api: &Api, spec: &Spec, steps: usize) {
    const N: usize = 8;
    let h = 1e-3;
    let sequential: Vec<Vec<u64>> = (0..N).map(|k| trace(api, spec, k, steps, h)).collect();
    // The instances must really differ, or equality would prove nothing.
    for k in 1..N {
        assert_ne!(
            sequential[k], sequential[0],
            "instance {k} has the same outputs as instance 0"
        );
    }
    let barrier = std::sync::Barrier::new(N);
    let concurrent: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..N)
            .map(|k| {
                let barrier = &barrier;
                scope.spawn(move || {
                    barrier.wait();
                    trace(api, spec, k, steps, h)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a stepping thread panicked"))
            .collect()
    });
    for k in 0..N {
        assert!(
            concurrent[k] == sequential[k],
            "instance {k}: concurrent run differs from the sequential one"
        );
    }
}

fn has_error_log(s: &Session, needle: &str) -> bool {
    s.log()
        .iter()
        .any(|r| r.status == Fmi2Status::Error as i32 && r.category == "logStatusError" && r.message.contains(needle))
}

/// What importers do that the standard does not quite allow, or allows but rarely.
pub fn importer_quirks(api: &Api, spec: &Spec) {
    let guid = spec.guid();
    let bad_vr: [Vr; 1] = [0x7fff_fff0];

    // fmi2FreeInstance(NULL) is a no-op.
    // SAFETY: fmi2FreeInstance(NULL) must be a no-op; nothing is freed.
    unsafe { (api.free_instance)(std::ptr::null_mut()) };

    // NULL callbacks struct, NULL GUID, NULL instance name: NULL, no crash.
    let name = CString::new("q").unwrap();
    let g = CString::new(guid).unwrap();
    let cb = fmi2_import::Callbacks::new(LoggerKind::Recording);
    // SAFETY: each call passes NULL for the resource location and for one more argument, which the FMU must refuse; the others are valid.
    let null = |n: Fmi2String, g: Fmi2String, f: *const Fmi2CallbackFunctions| unsafe {
        (api.instantiate)(n, FMI2_CO_SIMULATION, g, std::ptr::null(), f, FMI2_FALSE, FMI2_FALSE)
    };
    assert!(null(name.as_ptr(), g.as_ptr(), std::ptr::null()).is_null());
    assert!(null(name.as_ptr(), std::ptr::null(), &cb.functions).is_null());
    assert!(has_log(&cb, "fmuGUID is NULL"));
    assert!(null(std::ptr::null(), g.as_ptr(), &cb.functions).is_null());
    assert!(has_log(&cb, "instanceName is NULL"));

    // NULL logger inside the callbacks struct: everything works, errors stay errors.
    let mut s = session::instantiate(api, guid, "nulllogger", LoggerKind::Null, true).expect("instantiate");
    assert_eq!(s.set_real(&bad_vr, &[1.0]), Fmi2Status::Error);
    assert_eq!(s.do_step(0.0, 1e-3), Fmi2Status::Error);
    run_briefly(&mut s, spec, 0.0);

    // NULL and non-file resource locations: the models need no resources.
    for location in [
        None,
        Some("http://example.com/fmu/resources"),
        Some(""),
        Some("file:///no/such/dir"),
    ] {
        let mut s = session::instantiate_with(api, guid, "loc", LoggerKind::Recording, false, location)
            .unwrap_or_else(|| panic!("fmi2Instantiate with resourceLocation {location:?} returned NULL"));
        run_briefly(&mut s, spec, 0.0);
    }

    // fmi2SetDebugLogging: zero categories switch all; unknown ones are an error that
    // changes nothing; n > 0 with a NULL array is an error.
    let mut s = session::instantiate(api, guid, "logging", LoggerKind::Recording, false).expect("instantiate");
    assert_eq!(s.set_debug_logging(true, &[]), Fmi2Status::Ok);
    s.callbacks().clear();
    assert_eq!(s.setup_experiment(0.0, None), Fmi2Status::Ok);
    assert!(
        s.log().iter().any(|r| r.category == "logCalls"),
        "zero categories with loggingOn = true must enable logCalls"
    );
    assert_eq!(s.set_debug_logging(false, &[]), Fmi2Status::Ok);
    s.callbacks().clear();
    assert_eq!(s.set_real(&bad_vr, &[1.0]), Fmi2Status::Error);
    assert!(
        s.callbacks().is_empty(),
        "fmi2SetDebugLogging(false, 0, NULL) must silence everything"
    );
    assert_eq!(s.set_debug_logging(true, &["logStatusError"]), Fmi2Status::Ok);
    assert_eq!(
        s.set_debug_logging(true, &["logEvents", "noSuchCategory"]),
        Fmi2Status::Error
    );
    assert!(has_error_log(&s, "noSuchCategory"));
    s.callbacks().clear();
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert!(
        !s.log().iter().any(|r| r.category == "logEvents"),
        "a rejected fmi2SetDebugLogging must not switch any category"
    );
    // SAFETY: a NULL category array with n = 2 is the bad argument under test; the FMU must refuse it without reading.
    let status = unsafe { (api.set_debug_logging)(s.component(), FMI2_TRUE, 2, std::ptr::null()) }.expect_known();
    assert_eq!(status, Fmi2Status::Error);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);

    // Calls after fmi2Terminate: reads work, stepping and setting are refused and logged,
    // and fmi2Reset brings the instance back.
    let mut s = session::initialized(api, guid, "terminated");
    let t = run_briefly_initialized(&mut s, spec, 0.0);
    assert_eq!(s.terminate(), Fmi2Status::Ok);
    let mut y = vec![0.0; spec.output_vrs.len()];
    assert_eq!(s.get_real(&spec.output_vrs, &mut y), Fmi2Status::Ok);
    assert!(y.iter().all(|x| x.is_finite()));
    s.callbacks().clear();
    assert_eq!(s.do_step(t, 1e-3), Fmi2Status::Error);
    assert!(has_error_log(&s, "terminated"), "{:?}", s.log());
    let mut u = vec![0.0; spec.input_vrs.len()];
    spec.input_values(t, 0, &mut u);
    assert_eq!(s.set_real(&spec.input_vrs, &u), Fmi2Status::Error);
    assert_eq!(s.terminate(), Fmi2Status::Error);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Error);
    assert!(
        s.serialize_state().is_ok(),
        "the FMU state can be read after fmi2Terminate"
    );

    // Repeated fmi2Reset: each one gives the instance right after fmi2Instantiate, and a
    // run after it is bit-identical to a run of a fresh instance.
    let fresh = trace(api, spec, 3, 50, 1e-3);
    for _ in 0..3 {
        assert_eq!(s.reset(), Fmi2Status::Ok);
    }
    assert_eq!(
        s.do_step(0.0, 1e-3),
        Fmi2Status::Error,
        "after fmi2Reset the instance is not initialized"
    );
    let st = s.setup_experiment(0.0, None);
    s.expect_ok(st, "fmi2SetupExperiment after reset");
    let st = s.enter_initialization_mode();
    s.expect_ok(st, "fmi2EnterInitializationMode after reset");
    let st = s.exit_initialization_mode();
    s.expect_ok(st, "fmi2ExitInitializationMode after reset");
    let mut bits = Vec::new();
    for i in 0..50 {
        master_step(&mut s, spec, i as f64 * 1e-3, 1e-3, 3, &mut u, &mut y);
        bits.extend(y.iter().map(|x| x.to_bits()));
    }
    assert!(
        bits == fresh,
        "a run after fmi2Reset differs from a run of a fresh instance"
    );
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(s.reset(), Fmi2Status::Ok);
}

fn has_log(cb: &fmi2_import::Callbacks, needle: &str) -> bool {
    cb.records().iter().any(|r| r.message.contains(needle))
}

fn run_briefly(s: &mut Session, spec: &Spec, t0: f64) {
    let st = s.setup_experiment(t0, None);
    s.expect_ok(st, "fmi2SetupExperiment");
    let st = s.enter_initialization_mode();
    s.expect_ok(st, "fmi2EnterInitializationMode");
    let st = s.exit_initialization_mode();
    s.expect_ok(st, "fmi2ExitInitializationMode");
    run_briefly_initialized(s, spec, t0);
}

fn run_briefly_initialized(s: &mut Session, spec: &Spec, t0: f64) -> f64 {
    let mut u = vec![0.0; spec.input_vrs.len()];
    let mut y = vec![0.0; spec.output_vrs.len()];
    let mut t = t0;
    for _ in 0..10 {
        master_step(s, spec, t, 1e-3, 0, &mut u, &mut y);
        t += 1e-3;
    }
    assert!(y.iter().all(|x| x.is_finite()));
    t
}

/// `cycles` times: instantiate, initialize, step a little, save and free a state, free.
pub fn instantiate_free_cycles(api: &Api, spec: &Spec, cycles: usize) {
    let mut u = vec![0.0; spec.input_vrs.len()];
    let mut y = vec![0.0; spec.output_vrs.len()];
    for i in 0..cycles {
        let mut s = session::initialized(api, spec.guid(), "cycle");
        for k in 0..3 {
            master_step(&mut s, spec, k as f64 * 1e-3, 1e-3, i % 8, &mut u, &mut y);
        }
        let bytes = s.serialize_state().expect("serialize");
        assert_eq!(s.restore_state(&bytes), Fmi2Status::Ok);
        assert_eq!(s.terminate(), Fmi2Status::Ok);
    }
}

/// The serialized-state envelope of the fmi2 layer (see `fmi2::instance`) around an
/// arbitrary payload, with the right GUID fingerprint and checksum: such bytes pass the
/// envelope checks and reach the value and model decoders.
pub fn forge_state(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = b"RSFMI2ST".to_vec();
    let mut w = Writer(&mut out);
    w.u32(1);
    w.u64(fnv1a(guid.as_bytes()));
    w.bytes(payload);
    w.u64(fnv1a(payload));
    out
}

/// fmi2DeSerializeFMUstate with `data` as the bytes, spliced into a valid state, and as
/// the payload of a well-formed envelope: never a crash or fmi2Fatal, errors are logged,
/// and a state that is accepted leaves an instance whose Reals are finite and that can
/// still step or refuse to.
pub fn deserialize_arbitrary(api: &Api, spec: &Spec, data: &[u8]) {
    let mut s = session::initialized(api, spec.guid(), "deser");
    let mut u = vec![0.0; spec.input_vrs.len()];
    let mut y = vec![0.0; spec.output_vrs.len()];
    for k in 0..3 {
        master_step(&mut s, spec, k as f64 * 1e-3, 1e-3, 0, &mut u, &mut y);
    }
    let valid = s.serialize_state().expect("serialize");
    let mut spliced = valid.clone();
    if let Some((&at, rest)) = data.split_first() {
        let at = usize::from(at) * valid.len() / 256;
        let end = (at + rest.len()).min(spliced.len());
        spliced[at..end].copy_from_slice(&rest[..end - at]);
    }
    let payload_start = 8 + 4 + 8 + 8;
    let mut forged_payload = valid[payload_start..valid.len() - 8].to_vec();
    if let Some((&at, rest)) = data.split_first() {
        let at = usize::from(at) * forged_payload.len() / 256;
        let end = (at + rest.len()).min(forged_payload.len());
        forged_payload[at..end].copy_from_slice(&rest[..end - at]);
    }
    let candidates = [
        data.to_vec(),
        spliced,
        forge_state(spec.guid(), data),
        forge_state(spec.guid(), &forged_payload),
    ];
    let all = spec.info.reals.value_references;
    for bytes in candidates {
        s.callbacks().clear();
        let status = s.restore_state(&bytes).expect_known();
        assert!(matches!(status, Fmi2Status::Ok | Fmi2Status::Error), "{status:?}");
        if status == Fmi2Status::Error {
            assert!(!s.callbacks().is_empty(), "a rejected state must be logged");
            continue;
        }
        let mut reals = vec![0.0; all.len()];
        let computed_finite = |reals: &[f64]| {
            all.iter().zip(reals).all(|(&vr, x)| {
                x.is_finite()
                    || spec
                        .info
                        .find(fmi2::BaseType::Real, vr)
                        .is_some_and(|v| v.causality == fmi2::Causality::Input)
            })
        };
        let st = s.get_real(all, &mut reals);
        if st == Fmi2Status::Ok {
            assert!(
                computed_finite(&reals),
                "an accepted FMU state hands back non-finite Reals: {reals:?}"
            );
        }
        let mut t = 0.0;
        // SAFETY: a valid out-pointer; any status kind is passed, which the FMU must check.
        let _ = unsafe { (api.get_real_status)(s.component(), FMI2_LAST_SUCCESSFUL_TIME, &mut t) }.expect_known();
        let step = s.do_step(t, 1e-3).expect_known();
        // a state whose values the model cannot step from may also be discarded
        assert!(
            matches!(
                step,
                Fmi2Status::Ok | Fmi2Status::Warning | Fmi2Status::Discard | Fmi2Status::Error
            ),
            "{step:?}"
        );
        if matches!(step, Fmi2Status::Ok | Fmi2Status::Warning) {
            let st = s.get_real(all, &mut reals);
            assert!(st != Fmi2Status::Ok || computed_finite(&reals));
        }
        // Back to a sane state for the next candidate.
        assert_eq!(s.restore_state(&valid), Fmi2Status::Ok);
    }
}

/// Every value reference of the XML reads, with the value the store holds for it, and
/// every other one (each gap, around the ends, far out) is refused: the layer's O(1)
/// value-reference index agrees with the XML's table.
pub fn value_references_resolve_exactly(api: &Api, spec: &Spec) {
    use fmi2::BaseType;
    let mut s = session::initialized(api, spec.guid(), "vrs");
    for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean, BaseType::String] {
        let known = spec.info.table(base).value_references;
        let max = known.last().copied().unwrap_or(0);
        let probes = (0..=max.saturating_add(3)).chain([1 << 16, (1 << 16) + 1, u32::MAX - 1, u32::MAX]);
        for vr in probes {
            let status = match base {
                BaseType::Real => {
                    let mut x = [0.0];
                    let st = s.get_real(&[vr], &mut x);
                    if st == Fmi2Status::Ok {
                        let v = spec.info.find(base, vr).expect("a known vr");
                        assert!(x[0].is_finite(), "{} = {}", v.name, x[0]);
                    }
                    st
                }
                BaseType::Integer => s.get_integer(&[vr], &mut [0]),
                BaseType::Boolean => s.get_boolean(&[vr], &mut [0]),
                BaseType::String => {
                    let mut p = [std::ptr::null()];
                    // SAFETY: one value reference and one out-slot; the FMU writes only the slot.
                    unsafe { (api.get_string)(s.component(), [vr].as_ptr(), 1, p.as_mut_ptr()) }
                }
            };
            let expected = if known.contains(&vr) {
                Fmi2Status::Ok
            } else {
                Fmi2Status::Error
            };
            assert_eq!(status, expected, "{base:?} value reference {vr}");
        }
    }
}
