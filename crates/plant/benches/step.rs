//! Cost of one 1 ms communication step (two RK4 sub-steps at the default 0.5 ms) in a
//! steady corner. `cargo bench -p plant`.

use criterion::{Criterion, criterion_group, criterion_main};
use plant::model::{Plant, PlantInputs, PlantParams};
use std::hint::black_box;

fn step_1ms(c: &mut Criterion) {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let u = PlantInputs {
        steering_wheel_angle_rad: 1.0,
        ..PlantInputs::default()
    };
    // Into the corner first, so the bench measures a loaded, slipping car.
    for _ in 0..2000 {
        plant.step(&u, 1e-3).unwrap();
    }
    c.bench_function("step_1ms_corner", |b| {
        b.iter(|| {
            plant.step(black_box(&u), black_box(1e-3)).unwrap();
            black_box(plant.outputs().ay_mps2)
        })
    });
}

criterion_group!(benches, step_1ms);
criterion_main!(benches);
