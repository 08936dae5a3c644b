//! A fixed workload for profilers: `n` 1 ms steps of the plant in a steady corner (after a
//! 2 s entry), e.g. `valgrind --tool=callgrind target/release/examples/plant_steps 1000`.
//! Prints a checksum of the outputs so the work cannot be optimized away.

use plant::model::{Plant, PlantInputs, PlantParams};

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let mut plant = Plant::new(PlantParams::default()).expect("default parameters are valid");
    let u = PlantInputs {
        steering_wheel_angle_rad: 1.0,
        ..PlantInputs::default()
    };
    let mut sum = 0.0;
    for _ in 0..2000 + n {
        plant.step(&u, 1e-3).expect("the corner is a valid manoeuvre");
        sum += plant.outputs().ay_mps2;
    }
    println!("{n} steps, sum ay = {sum:.12e}");
}
