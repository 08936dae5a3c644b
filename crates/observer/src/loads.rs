//! Normal loads with longitudinal and lateral load transfer, eq 7-10 of docs/design/observer.md
//! (eq 8 corrected: the rear transfer uses lf g + h ax and br).

use crate::params::Params;

/// Loads are floored at this fraction of the static wheel load: a lifted wheel keeps a
/// small positive load so the tire model never divides by zero.
const FZ_FLOOR_FRACTION: f64 = 0.01;

/// Normal loads Fz_1..4 (fl, fr, rl, rr) in N from the measured body accelerations.
pub fn normal_loads_n(p: &Params, ax_mps2: f64, ay_mps2: f64) -> [f64; 4] {
    let l_m = p.wheelbase_m();
    let front_n = p.m_kg * (p.lr_m * p.g_mps2 - p.h_m * ax_mps2) / l_m;
    let rear_n = p.m_kg * (p.lf_m * p.g_mps2 + p.h_m * ax_mps2) / l_m;
    let dfront_n = p.m_kg * p.h_m * ay_mps2 * (p.lr_m * p.g_mps2 - p.h_m * ax_mps2) / (l_m * p.g_mps2 * p.bf_m);
    let drear_n = p.m_kg * p.h_m * ay_mps2 * (p.lf_m * p.g_mps2 + p.h_m * ax_mps2) / (l_m * p.g_mps2 * p.br_m);
    let floor_n = FZ_FLOOR_FRACTION * p.m_kg * p.g_mps2 / 4.0;
    [
        front_n / 2.0 - dfront_n,
        front_n / 2.0 + dfront_n,
        rear_n / 2.0 - drear_n,
        rear_n / 2.0 + drear_n,
    ]
    .map(|fz| fz.max(floor_n))
}

/// d Fz_i / d delta for a centre of gravity delta metres further back than `p` says
/// (lf + delta, lr - delta, wheelbase fixed), from eq 7-10: the static share moves m g/(2L)
/// per metre to each front wheel, and the lateral transfer, proportional to each axle's
/// static load, moves with it. The consider filter's CG sensitivity (`consider.rs`).
pub fn load_shift_per_cg_npm(p: &Params, ay_mps2: f64) -> [f64; 4] {
    let per_m = p.m_kg / p.wheelbase_m();
    let half_n = 0.5 * per_m * p.g_mps2;
    let transfer_f = per_m * p.h_m * ay_mps2 / p.bf_m;
    let transfer_r = per_m * p.h_m * ay_mps2 / p.br_m;
    [
        -half_n + transfer_f,
        -half_n - transfer_f,
        half_n - transfer_r,
        half_n + transfer_r,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_shift_per_cg_metre_is_the_derivative_of_the_loads() {
        let (ax, ay) = (-2.0, 5.0);
        let p = Params::default();
        let at = |delta: f64| {
            let moved = Params {
                lf_m: p.lf_m + delta,
                lr_m: p.lr_m - delta,
                ..p
            };
            normal_loads_n(&moved, ax, ay)
        };
        let (plus, minus) = (at(1e-4), at(-1e-4));
        let shift = load_shift_per_cg_npm(&p, ay);
        for i in 0..4 {
            let fd = (plus[i] - minus[i]) / 2e-4;
            assert!((fd - shift[i]).abs() < 1e-3 * fd.abs(), "wheel {i}: {fd} {}", shift[i]);
        }
        // moving the CG back unloads the front axle by what it loads the rear with
        assert!(shift[0] + shift[1] < 0.0);
        assert!((shift.iter().sum::<f64>()).abs() < 1e-9);
    }

    #[test]
    fn loads_sum_to_weight_and_shift_the_right_way() {
        let p = Params::default();
        let weight = p.m_kg * p.g_mps2;
        let still = normal_loads_n(&p, 0.0, 0.0);
        assert!((still.iter().sum::<f64>() - weight).abs() < 1e-6);
        let accel = normal_loads_n(&p, 3.0, 2.0);
        assert!((accel.iter().sum::<f64>() - weight).abs() < 1e-6);
        // accelerating loads the rear axle
        assert!(accel[2] + accel[3] > still[2] + still[3]);
        // ay > 0 (left turn) loads the right (outer) wheels
        assert!(accel[1] > accel[0] && accel[3] > accel[2]);
        let braking_right = normal_loads_n(&p, -3.0, -2.0);
        assert!(braking_right[0] + braking_right[1] > still[0] + still[1]);
        assert!(braking_right[0] > braking_right[1]);
    }

    #[test]
    fn lifted_wheel_keeps_positive_load() {
        let p = Params {
            bf_m: 1.0,
            br_m: 1.0,
            ..Params::default()
        };
        let fz = normal_loads_n(&p, 0.0, 12.0);
        assert!(fz.iter().all(|&f| f > 0.0));
    }
}
