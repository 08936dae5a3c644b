//! A fixed workload for callgrind: `n` master steps (set all inputs, fmi2DoStep, get all
//! outputs) of one FMU through its packaged `.so`, after 2000 warm-up steps; or a coupled
//! plant -> observer run. Instructions per step = (Ir(n) - Ir(0)) / n:
//!
//! ```text
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/step_cost observer 0.001 0
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/step_cost observer 0.001 2000
//! target/release/examples/step_cost scenario 0.001 20     # 20 s coupled run, wall time printed
//! ```

use fmi2_harness::driver::{Stepper, Target, coupled_run, packaged, trivial};
use fmi2_harness::signals;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_cost observer|plant|trivial|scenario <h_s> <n_steps | duration_s>";
    let which = args.get(1).expect(usage).as_str();
    let h: f64 = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
    let n: f64 = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
    if which == "scenario" {
        let plant = Target::fmu(&packaged("VehiclePlant")).expect("plant FMU");
        let observer = Target::fmu(&packaged("VelocityFrictionObserver")).expect("observer FMU");
        let start = Instant::now();
        let out = coupled_run(&plant, &observer, n, h);
        println!(
            "{n} s at h = {h}: {:.4} s wall, vx_est = {}",
            start.elapsed().as_secs_f64(),
            out[0]
        );
        return;
    }
    let target = match which {
        "observer" => Target::fmu(&packaged("VelocityFrictionObserver")),
        "plant" => Target::fmu(&packaged("VehiclePlant")),
        "trivial" => Ok(trivial()),
        _ => panic!("{usage}"),
    }
    .expect("load the FMU");
    let drive = match which {
        "observer" => signals::observer,
        "plant" => signals::plant,
        _ => signals::trivial,
    };
    let mut stepper = Stepper::new(&target, h, drive);
    for _ in 0..2000 {
        stepper.step();
    }
    let start = Instant::now();
    for _ in 0..n as usize {
        stepper.step();
    }
    let per = start.elapsed().as_secs_f64() / n.max(1.0);
    println!(
        "{which}: {n} steps of h = {h}: {:.3} us per step, y0 = {}",
        per * 1e6,
        stepper.outputs[0]
    );
}
