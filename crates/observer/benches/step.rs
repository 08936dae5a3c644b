//! Cost of one internal step and of a 10 ms step (10 sub-steps), both modes, in a steady
//! turn so that every branch of the update runs (excited, above vx_min).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use observer::{Estimator, Inputs, Observer, Params};

fn turning() -> Inputs {
    Inputs {
        ax_mps2: -0.3,
        ay_mps2: 5.0,
        yaw_rate_radps: 0.22,
        delta_rad: [0.06, 0.06, 0.0, 0.0],
        omega_radps: [62.0, 64.0, 62.5, 63.5],
        torque_nm: [0.0, 0.0, 180.0, 180.0],
    }
}

fn bench(c: &mut Criterion) {
    for (name, mode) in [("extended", Estimator::Ekf), ("paper", Estimator::Paper)] {
        let p = Params {
            estimator: mode,
            ..Params::default()
        };
        let mut obs = Observer::new(p).unwrap();
        let inp = turning();
        obs.step(&inp, 1.0).unwrap();
        let h = p.internal_step_s;
        c.bench_function(&format!("{name}/one internal step"), |b| {
            b.iter(|| obs.step(black_box(&inp), black_box(h)).unwrap())
        });
        c.bench_function(&format!("{name}/10 ms step"), |b| {
            b.iter(|| obs.step(black_box(&inp), black_box(0.01)).unwrap())
        });
        c.bench_function(&format!("{name}/estimate"), |b| b.iter(|| black_box(obs.estimate())));
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
