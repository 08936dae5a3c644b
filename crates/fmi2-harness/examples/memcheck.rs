//! A Rust importer run for valgrind memcheck and for the memory-growth check: loads each
//! packaged `.fmu` (dlopen of its `.so`), runs the full life cycle with the error paths
//! (bad value references, non-finite values, calls in the wrong state), FMU state get /
//! set / serialize / deserialize (valid and damaged bytes), then `cycles`
//! instantiate / initialize / step / free cycles, and checks that the resident set did
//! not grow by more than 1 MiB over the cycles after the first 10%.
//!
//! ```text
//! target/release/examples/memcheck 10000 --check-growth   # growth check
//! valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=99 \
//!     target/release/examples/memcheck 200                # what `cargo xtask test` runs
//! ```

use fmi2::types::Fmi2Status;
use fmi2_harness::driver::{Stepper, Target, packaged};
use fmi2_harness::{LoggerKind, session, signals};

fn resident_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    pages * 4
}

fn exercise(target: &Target, drive: fn(&str, f64, usize) -> f64) {
    let api = target.api();
    let p = &target.ports;
    // Life cycle with error paths.
    let mut s = session::instantiate(api, &p.guid, "memcheck", LoggerKind::Recording, true).expect("instantiate");
    assert_eq!(s.do_step(0.0, 1e-3), Fmi2Status::Error);
    assert_eq!(s.set_real(&[0x7fff_ffff], &[1.0]), Fmi2Status::Error);
    assert_eq!(s.set_real(&p.input_vrs[..1], &[f64::NAN]), Fmi2Status::Error);
    assert_eq!(s.set_debug_logging(true, &["noSuchCategory"]), Fmi2Status::Error);
    assert_eq!(s.setup_experiment(0.0, Some(100.0)), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    drop(s);
    let mut stepper = Stepper::new(target, 1e-3, drive);
    for _ in 0..300 {
        stepper.step();
    }
    let s = &mut stepper.session;
    let bytes = s.serialize_state().expect("serialize");
    assert_eq!(s.restore_state(&bytes), Fmi2Status::Ok);
    let mut damaged = bytes.clone();
    damaged[bytes.len() / 2] ^= 0x55;
    assert_eq!(s.restore_state(&damaged), Fmi2Status::Error);
    assert_eq!(s.restore_state(&bytes[..bytes.len() - 3]), Fmi2Status::Error);
    assert_eq!(s.restore_state(b"garbage"), Fmi2Status::Error);
    assert_eq!(s.terminate(), Fmi2Status::Ok);
    assert_eq!(s.do_step(0.3, 1e-3), Fmi2Status::Error);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    let mut none = session::instantiate_with(api, &p.guid, "noresources", LoggerKind::Null, false, None);
    assert!(none.is_some());
    none.take();
    assert!(session::instantiate(api, "{wrong}", "wrong", LoggerKind::Recording, true).is_none());
    // SAFETY: fmi2FreeInstance(NULL) must be a no-op; nothing is freed.
    unsafe { (api.free_instance)(std::ptr::null_mut()) };
}

fn main() {
    let cycles: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    // Under valgrind the resident set is valgrind's; the growth check is for native runs.
    let check_growth = std::env::args().nth(2).as_deref() == Some("--check-growth");
    let targets = [
        (
            Target::fmu(&packaged("VelocityFrictionObserver")).expect("observer FMU"),
            signals::observer as fn(&str, f64, usize) -> f64,
        ),
        (
            Target::fmu(&packaged("VehiclePlant")).expect("plant FMU"),
            signals::plant,
        ),
    ];
    for (target, drive) in &targets {
        exercise(target, *drive);
        let spec_cycle = |n: usize| {
            for i in 0..n {
                let mut s = target.session("cycle");
                let mut y = vec![0.0; target.ports.output_vrs.len()];
                let u: Vec<f64> = target
                    .ports
                    .input_names
                    .iter()
                    .map(|name| drive(name, 0.0, i % 8))
                    .collect();
                for k in 0..3 {
                    assert_eq!(s.set_real(&target.ports.input_vrs, &u), Fmi2Status::Ok);
                    assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
                    assert_eq!(s.get_real(&target.ports.output_vrs, &mut y), Fmi2Status::Ok);
                }
                let bytes = s.serialize_state().expect("serialize");
                assert_eq!(s.restore_state(&bytes), Fmi2Status::Ok);
            }
        };
        let warm = (cycles / 10).max(1);
        spec_cycle(warm);
        let before = resident_kib();
        spec_cycle(cycles - warm.min(cycles));
        let after = resident_kib();
        let growth = after.saturating_sub(before);
        println!(
            "{}: {cycles} instantiate/free cycles, resident {before} KiB -> {after} KiB (+{growth} KiB)",
            target.ports.guid
        );
        if check_growth {
            assert!(
                growth < 1024,
                "resident memory grew by {growth} KiB over {cycles} cycles"
            );
        }
    }
    println!("memcheck workload done");
}
