//! What a master pays per communication step, through the C ABI of the packaged `.so`
//! files: fmi2SetReal(all inputs) + fmi2DoStep + fmi2GetReal(all Real outputs) +
//! fmi2GetBoolean(all Boolean outputs), for the observer and the plant at h = 1 ms and
//! 10 ms; the same call pattern on the test-only Trivial FMU (the generic layer alone);
//! and a whole 20 s plant -> observer co-simulation through both `.fmu` files.
//!
//! `cargo xtask fmu && cargo bench -p fmi2-harness` (see docs/performance.md).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use fmi2_harness::driver::{Stepper, Target, coupled_run, packaged, trivial};
use fmi2_harness::signals;
use std::hint::black_box;
use std::time::Duration;

/// An input signal by variable name, time and instance.
type Drive = fn(&str, f64, usize) -> f64;

fn steps(c: &mut Criterion) {
    let observer = Target::fmu(&packaged("VelocityFrictionObserver")).expect("observer FMU");
    let plant = Target::fmu(&packaged("VehiclePlant")).expect("plant FMU");
    let trivial = trivial();
    let cases: [(&str, &Target, Drive); 3] = [
        ("observer", &observer, signals::observer),
        ("plant", &plant, signals::plant),
        ("trivial", &trivial, signals::trivial),
    ];
    for (name, target, drive) in cases {
        for (label, h) in [("1ms", 1e-3), ("10ms", 1e-2)] {
            let mut stepper = Stepper::new(target, h, drive);
            // Past the start-up transients.
            for _ in 0..2000 {
                stepper.step();
            }
            c.bench_function(&format!("{name}_step_io_h{label}"), |b| {
                b.iter(|| {
                    stepper.step();
                    black_box(stepper.outputs[0])
                })
            });
        }
    }
}

fn scenario(c: &mut Criterion) {
    let observer = Target::fmu(&packaged("VelocityFrictionObserver")).expect("observer FMU");
    let plant = Target::fmu(&packaged("VehiclePlant")).expect("plant FMU");
    let mut group = c.benchmark_group("scenario");
    group.sample_size(10).measurement_time(Duration::from_secs(20));
    group.bench_function("jturn_20s_h1ms_plant_observer", |b| {
        b.iter_batched(
            || (),
            |()| black_box(coupled_run(&plant, &observer, 20.0, 1e-3)),
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, steps, scenario);
criterion_main!(benches);
