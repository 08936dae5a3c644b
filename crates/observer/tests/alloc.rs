//! `step` and `estimate` allocate no heap memory: a counting global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use observer::{Estimator, Inputs, Observer, Params};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the test's own thread counts: the harness's threads allocate when they please
    /// (output capture, timers), which made the count flaky on a loaded machine.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_and_estimate_do_not_allocate() {
    COUNTING.with(|c| c.set(true));
    for mode in [Estimator::Paper, Estimator::Ekf] {
        let mut obs = Observer::new(Params {
            estimator: mode,
            ..Params::default()
        })
        .unwrap();
        let mut inp = Inputs {
            ax_mps2: 0.2,
            ay_mps2: 4.0,
            yaw_rate_radps: 0.18,
            delta_rad: [0.04, 0.04, 0.0, 0.0],
            omega_radps: [63.0; 4],
            torque_nm: [0.0, 0.0, 150.0, 150.0],
        };
        obs.step(&inp, 0.01).unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut sum = 0.0;
        for k in 0..2000 {
            inp.ay_mps2 = 4.0 + 1e-3 * k as f64;
            obs.step(&inp, 0.0105).unwrap();
            sum += obs.estimate().mu;
            let _ = obs.state();
        }
        // an invalid step must not allocate either
        inp.ax_mps2 = f64::NAN;
        assert!(obs.step(&inp, 0.01).is_err());
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert!(sum.is_finite());
        assert_eq!(after - before, 0, "{mode:?}: step allocated {} times", after - before);
    }
}
