//! The wheels' bounds on mu: how far along its longitudinal force curve each wheel works
//! (`saturation.rs` with the longitudinal curve), from its force against a linear tire's at
//! its slip, for the car and for each side's two wheels.

use super::Reading;
use super::doubt::{Doubt, force_floor_n, weight_shift_n};
use crate::kinematics::{Geometry, magnitude};
use crate::lateral::to_axles;
use crate::params::Params;
use crate::saturation::{CurvePoint, SaturationTable, nominal_mu};
use crate::state::State;
use crate::wheel_speed;

/// The smallest slip the wheels resolve (1 sigma): a wheel's effective rolling radius
/// differs from the others' by a few tenths of a percent (load, pressure, wear), and the
/// 5.5 noise (3 % on each wheel speed) leaves about as much after the force filter.
/// Lightly driven or braked wheels slip less than that, and say nothing about mu.
pub const SLIP_RESOLUTION: f64 = 0.005;

/// Inputs of the longitudinal saturation bounds: per wheel, the force observer's Fx and the
/// linear-tire Fx at the estimated slip, C_kappa Fz kappa, both through the filter of the
/// measured channels.
#[derive(Clone, Copy, Debug)]
pub struct LongitudinalEvidence {
    pub fx_n: [f64; 4],
    pub linear_n: [f64; 4],
    /// their rates, N/s, through the same filter: the lags the observer does not model act on
    /// them (`wheel_reading`)
    pub fx_rate_nps: [f64; 4],
    pub linear_rate_nps: [f64; 4],
    pub fz_n: [f64; 4],
    /// each wheel's share of its axle's measured lateral force (by load), N: for the upper
    /// bound a tire's side force uses friction too (friction ellipse)
    pub fy_share_n: [f64; 4],
    /// the estimated vx and how far it may be off for a wheel's slip
    /// (`vx::drift_vx_doubt`): a vx error moves every slip by sigma_vx / vx, which is
    /// large against the slip of a lightly braked wheel
    pub vx_mps: f64,
    pub vx_std_mps: f64,
    /// m (ax + drag) in the observer's mass m, N, through the same filter: what the tires
    /// push the car with, measured without the loads (`longitudinal_bounds`)
    pub body_fx_n: f64,
    /// its rate, N/s, through the same filter
    pub body_fx_rate_nps: f64,
    /// each wheel's slip stiffness factor its reading of mu is taken at: its last ramp's
    /// (`slip_slope.rs`) or 1
    pub reading_factor: [f64; 4],
}

impl LongitudinalEvidence {
    /// The evidence the state holds at the loads `fz_n`; `measured`: the measured (M1, M2)
    /// of the axles' evidence (`LateralEvidence::measured`), whose side forces the wheels
    /// share by load.
    pub fn of(p: &Params, geo: &Geometry, st: &State, fz_n: &[f64; 4], measured: (f64, f64)) -> LongitudinalEvidence {
        let (yf, yr) = to_axles(geo, measured.0, measured.1);
        let share = |y: f64, a: usize| {
            let axle = fz_n[2 * a] + fz_n[2 * a + 1];
            if axle > 0.0 {
                [y * fz_n[2 * a] / axle, y * fz_n[2 * a + 1] / axle]
            } else {
                [0.0; 2]
            }
        };
        let ([f0, f1], [r0, r1]) = (share(yf, 0), share(yr, 1));
        LongitudinalEvidence {
            fx_n: st.channels.filtered_fx_n(),
            linear_n: st.channels.long_linear.map(|f| f.y),
            fx_rate_nps: st.channels.fx.map(|f| f.dy),
            linear_rate_nps: st.channels.long_linear.map(|f| f.dy),
            fz_n: *fz_n,
            fy_share_n: [f0, f1, r0, r1],
            vx_mps: st.filter.vx_mps,
            vx_std_mps: st.filter.vx_doubt_mps,
            body_fx_n: st.channels.body_fx.y,
            body_fx_rate_nps: st.channels.body_fx.dy,
            reading_factor: {
                // the friction the data guarantee, the wheels' own bound included (a stop)
                let mu_floor = wheel_speed::guaranteed_mu(p, st, true).max(st.bounds.longitudinal.lower);
                st.wheels.slip_slopes.map(|s| s.reading_factor(mu_floor))
            },
        }
    }
}

/// How far the force observer's Fx lags the wheel's force while it tracks one, s: 1.5 ms
/// on the brake ramp of the cycling ABS stop (`abs-cycling`, plant Fx against Fx_est_fl at
/// 1.01-1.10 s), rounded up. A faster change than its sliding gain follows (an ABS release,
/// 3,500 N in 10 ms) it takes at its rate limit, further behind: the force's rate is then
/// small against the linear force's, and the doubt below large.
const FORCE_OBSERVER_LAG_S: f64 = 0.002;

/// Wheel i's point on its longitudinal force curve and the relative 1-sigma error of its
/// load, None for a wheel without load. The stiffness factor's doubt combines the declared
/// slip-stiffness error, the tire model's own error (`band_model_error_rel`), the slip a vx
/// error fakes, the force floor and the lag that the force and the linear force do not
/// share: the tire's force follows its slip over the relaxation length (a time
/// `relaxation_length_x_m` / vx, 12 ms at 25 m/s for 0.3 m) and the force observer adds
/// its own (`FORCE_OBSERVER_LAG_S`), while the linear force follows the wheel speed at once.
/// Over a lag tau a signal moving at y' is tau y' behind, so rho = Fx / L is off by
/// tau |Fx'/Fx - L'/L| relative: nothing while the forces hold (a wheel past its peak), all
/// of it on a brake ramp or release, where the unshared lag made the wheels look saturated
/// at the wrong mu (the cycling stop's first release and reapply read 0.61 on a road of
/// 0.85 and held mu_est below 0.80 for 0.3 s). The load does not scale rho here (Fx comes from the
/// wheel torques, not from m a), it scales mu = Fx / (k Fz g) instead, so the mass and CG
/// errors and that of the friction's load sensitivity (k, `grip.rs`) are the load's error.
fn wheel_reading(p: &Params, geo: &Geometry, e: &LongitudinalEvidence, i: usize) -> Option<Reading> {
    let u = &p.uncertainty;
    let (fz, lin) = (e.fz_n[i], e.linear_n[i]);
    if fz <= 0.0 {
        return None;
    }
    // the slip a vx error fakes, and the slip resolution, against this wheel's slip
    // lin / (C_kappa Fz)
    let slip = lin.abs() / (p.slip_stiffness_per_load * fz);
    let fake_slip = magnitude(e.vx_std_mps / e.vx_mps.max(p.vx_min_mps), SLIP_RESOLUTION);
    // rho = Fx / L is off by the lag its two sides do not share, tau |Fx'/Fx - L'/L|
    let lag_s = p.relaxation_time_x_s(e.vx_mps) + FORCE_OBSERVER_LAG_S;
    let rate_gap = (e.fx_rate_nps[i] * lin - e.linear_rate_nps[i] * e.fx_n[i]).abs();
    let doubt = Doubt::NONE
        .rel(u.slip_stiffness_rel)
        .rel(p.band_model_error_rel)
        .share(fake_slip, slip)
        .share(force_floor_n(p), lin.abs())
        .share(lag_s * rate_gap, (e.fx_n[i] * lin).abs());
    let (grip_n, grip_std) = geo
        .grip
        .grip_load_with_std(&e.fz_n, i..i + 1, u.friction_load_sensitivity);
    let load_doubt = Doubt::NONE
        .rel(u.mass_rel)
        .share(weight_shift_n(p, geo), fz)
        .rel(grip_std);
    Some(Reading {
        point: CurvePoint {
            force_n: e.fx_n[i],
            linear_n: lin,
            grip_load_n: grip_n,
            cross_force_n: e.fy_share_n[i].abs(),
            factor_std: doubt.std(),
            tires: None,
        },
        load_std: load_doubt.std(),
    })
}

/// The mass ratio m |a| / sum |Fx_i| compares the accelerometer with the wheel torques,
/// which reach the observer by different paths: bus frames and latencies (10-30 ms on a
/// production car), the torque estimates' own lags, the force observer's. Over an unshared
/// lag tau the ratio is off by tau |B'/B - S'/S| (B the body force, S the sum, both
/// through the same filter), so a sample counts only while that is at most
/// `MASS_RATIO_STEADY_ERROR` for a lag of `MASS_RATIO_LAG_S`: not on a brake ramp, where
/// the ratio read 2.5 with a production car's buses (docs/design/braking.md).
const MASS_RATIO_LAG_S: f64 = 0.05;
const MASS_RATIO_STEADY_ERROR: f64 = 0.01;

/// What the wheels' longitudinal slip and force say about mu (`longitudinal_bounds`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelBounds<const K: usize> {
    /// (lower, upper) per entry of the `sigmas` asked for
    pub bounds: [(f64, f64); K],
    /// mu at the nominal slip stiffness and loads: the load-weighted mean over the wheels
    /// whose slip says something (`saturation::nominal_mu`); None where none does
    pub nominal_mu: Option<f64>,
    /// each wheel's own mu at the nominal slip stiffness and load, its side force's share
    /// counted, 0 where its slip says nothing: what a wheel on another road than the
    /// others shows (split mu)
    pub wheel_mu: [f64; 4],
    /// m |a| / sum |Fx_i|, the declared mass over the true one, where every wheel reads a
    /// mu (and so carries force): what `nominal_mu` is to be scaled by, averaged over time
    pub mass_ratio: Option<f64>,
    /// the same bounds and nominal mu per side of the car, [left, right], from the two
    /// wheels on that side only: each bounds the road under it, which on split mu is not
    /// the other side's
    pub sides: [SideBounds<K>; 2],
}

/// What one side's wheels (fl and rl, or fr and rr) say about the friction under them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideBounds<const K: usize> {
    pub bounds: [(f64, f64); K],
    /// their load-weighted mean of `WheelBounds::wheel_mu`, None where neither reads one
    pub nominal_mu: Option<f64>,
}

impl<const K: usize> SideBounds<K> {
    /// Nothing said: (0, inf) at every sigma.
    pub const OPEN: Self = SideBounds {
        bounds: [(0.0, f64::INFINITY); K],
        nominal_mu: None,
    };
}

/// Largest |Fy| / |Fx| of a wheel whose own mu counts in its side's reading: at 0.25 the
/// side force adds 3 % to it, so a share off by half moves it by 1.5 %. On the nominal
/// split-mu stop the readings without this drifted from 0.85 / 0.30 to 0.71 / 0.44 as the
/// car yawed (`docs/design/braking.md`).
pub const SIDE_READING_FY_SHARE: f64 = 0.25;

/// The wheels on the car's left (fl, rl) and right (fr, rr) side, in wheel order.
pub const SIDE_WHEELS: [[usize; 2]; 2] = [[0, 2], [1, 3]];

/// (lower, upper) on mu from the wheels' longitudinal slip and force (`saturation.rs`, with
/// the longitudinal curve), one pair per entry of `sigmas`: for a wheel as for an axle,
/// rho = Fx / (C_kappa Fz kappa) = g(q) / q with q = C_kappa kappa / mu (`wheel_reading`
/// for the errors). Every wheel bounds the one mu: the bounds intersect.
pub fn longitudinal_bounds<const K: usize>(
    p: &Params,
    geo: &Geometry,
    table: &SaturationTable,
    e: &LongitudinalEvidence,
    sigmas: [f64; K],
) -> WheelBounds<K> {
    let mut bounds = [(0.0f64, f64::INFINITY); K];
    let (mut sum, mut weight) = (0.0, 0.0);
    let mut reading = 0;
    let mut wheel_mu = [0.0; 4];
    let mut wheel_bounds = [[(0.0f64, f64::INFINITY); K]; 4];
    for i in 0..4 {
        let Some(wheel) = wheel_reading(p, geo, e, i) else {
            continue;
        };
        for (k, bounds) in sigmas.iter().zip(&mut wheel_bounds[i]) {
            *bounds = wheel.bounds(table, *k);
        }
        if let Some(mu) = nominal_mu(table, &wheel.point, e.reading_factor[i]) {
            sum += mu * e.fz_n[i];
            weight += e.fz_n[i];
            reading += 1;
            // the friction its side force uses as well: a wheel at its peak carries
            // hypot(Fx, Fy) = mu Fz, and Fx alone would read a turning wheel's mu low
            let fx = e.fx_n[i].abs();
            if fx > 0.0 {
                wheel_mu[i] = mu * magnitude(fx, e.fy_share_n[i]) / fx;
            }
        }
    }
    let intersect = |into: &mut [(f64, f64); K], of: &[(f64, f64); K]| {
        for ((lower, upper), (lo, up)) in into.iter_mut().zip(of) {
            *lower = lower.max(*lo);
            *upper = upper.min(*up);
        }
    };
    for wheel in &wheel_bounds {
        intersect(&mut bounds, wheel);
    }
    let sides = SIDE_WHEELS.map(|[front, rear]| {
        let mut side = SideBounds::OPEN;
        intersect(&mut side.bounds, &wheel_bounds[front]);
        intersect(&mut side.bounds, &wheel_bounds[rear]);
        // Bounds that cross say the two wheels are on different roads (a road change
        // reaches the front wheel first): the side's road is then either's.
        for (k, bounds) in side.bounds.iter_mut().enumerate() {
            let ((lo_f, up_f), (lo_r, up_r)) = (wheel_bounds[front][k], wheel_bounds[rear][k]);
            if bounds.0 > bounds.1 {
                *bounds = (lo_f.min(lo_r), up_f.max(up_r));
            }
        }
        let (mut sum, mut weight) = (0.0, 0.0);
        for i in [front, rear] {
            // the side force in a wheel's own mu is its share of the axle's by load, which
            // on split mu is a guess (the icy wheel, its friction used up by the braking,
            // carries less): its reading counts where that guess can matter little
            let side_force_small = e.fy_share_n[i].abs() <= SIDE_READING_FY_SHARE * e.fx_n[i].abs();
            if wheel_mu[i] > 0.0 && side_force_small {
                sum += wheel_mu[i] * e.fz_n[i];
                weight += e.fz_n[i];
            }
        }
        side.nominal_mu = (weight > 0.0).then(|| sum / weight);
        side
    });
    // Every wheel reads mu = |Fx_i| / (Fz_i g_i) through a load Fz_i that rests on the
    // declared mass: a car 7 % heavier than declared reads 7 % high. The wheels' forces
    // also sum to what the accelerometer measures, m a with the true mass, so where every
    // wheel reads a mu (and carries the force) m |a| / sum |Fx_i| is the declared mass over
    // the true one (and a common scale error of the Fx).
    let fx_sum: f64 = e.fx_n.iter().map(|f| f.abs()).sum();
    let fx_sum_rate: f64 = e
        .fx_n
        .iter()
        .zip(&e.fx_rate_nps)
        .map(|(f, rate)| f.signum() * rate)
        .sum();
    let body_rate = e.body_fx_n.signum() * e.body_fx_rate_nps;
    let steady = fx_sum > 0.0
        && e.body_fx_n != 0.0
        && MASS_RATIO_LAG_S * (body_rate / e.body_fx_n.abs() - fx_sum_rate / fx_sum).abs() <= MASS_RATIO_STEADY_ERROR;
    WheelBounds {
        bounds,
        nominal_mu: (weight > 0.0).then(|| sum / weight),
        wheel_mu,
        mass_ratio: (reading == 4 && steady).then(|| e.body_fx_n.abs() / fx_sum),
        sides,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::BAND_SIGMAS;
    use crate::params::Uncertainty;
    use crate::tire::TireCurve;

    /// The observer with the bench plant's longitudinal tire shape (C = 1.65, E = 0).
    fn bench_plant_longitudinal_curve() -> Params {
        Params {
            tire_curve_x: TireCurve::MagicFormula {
                shape_c: 1.65,
                curvature_e: 0.0,
            },
            ..Params::default()
        }
    }

    /// Four equal wheels of load `fz` braked at slip `kappa` on a road of `mu`, their true
    /// slip stiffness `c` times the observer's, vx known to `vx_std`.
    fn braked(p: &Params, mu: f64, kappa: f64, c: f64, vx_std: f64) -> LongitudinalEvidence {
        let fz = 4000.0;
        let q = c * p.slip_stiffness_per_load * kappa / mu;
        let fx = mu * fz * p.tire_curve_x.eval(q).0;
        LongitudinalEvidence {
            fx_n: [fx; 4],
            linear_n: [p.slip_stiffness_per_load * fz * kappa; 4],
            fx_rate_nps: [0.0; 4],
            linear_rate_nps: [0.0; 4],
            fz_n: [fz; 4],
            fy_share_n: [0.0; 4],
            vx_mps: 20.0,
            vx_std_mps: vx_std,
            // the car the observer was told: m a is the wheels' force
            body_fx_n: 4.0 * fx,
            body_fx_rate_nps: 0.0,
            reading_factor: [1.0; 4],
        }
    }

    /// `braked` with each wheel on its own road, held just past its peak.
    fn braked_on(p: &Params, roads: [f64; 4]) -> LongitudinalEvidence {
        let mut e = braked(p, 0.85, -0.1, 1.0, 0.05);
        for (i, &mu) in roads.iter().enumerate() {
            let kappa = -1.1 * 0.128 * mu;
            e.fx_n[i] = mu * e.fz_n[i] * p.tire_curve_x.eval(p.slip_stiffness_per_load * kappa / mu).0;
            e.linear_n[i] = p.slip_stiffness_per_load * e.fz_n[i] * kappa;
        }
        e
    }

    #[test]
    fn the_wheels_bound_mu_from_both_sides_past_the_peak_and_hold_the_truth() {
        let p = bench_plant_longitudinal_curve();
        let geo = Geometry::new(&p);
        let table = SaturationTable::new(&p.tire_curve_x);
        // an ABS just past the peak (the plant's kappa_peak = 0.128 mu): on every road and
        // for every slip stiffness within the declared 2 sigma, the band's bounds hold mu;
        // a stiffer tire than the observer's looks less saturated and may leave it open above
        for mu in [0.3, 0.85, 1.0] {
            for c in [0.7, 1.0, 1.3] {
                let kappa = -1.1 * 0.128 * mu / c;
                let [(lo, up)] =
                    longitudinal_bounds(&p, &geo, &table, &braked(&p, mu, kappa, c, 0.05), [BAND_SIGMAS]).bounds;
                assert!(lo <= mu && mu <= up, "mu {mu} c {c}: [{lo}, {up}]");
                assert!(c > 1.0 || up < 2.0 * mu, "mu {mu} c {c}: [{lo}, {up}]");
            }
            let kappa = -1.1 * 0.128 * mu;
            let nominal = longitudinal_bounds(&p, &geo, &table, &braked(&p, mu, kappa, 1.0, 0.05), [BAND_SIGMAS])
                .nominal_mu
                .unwrap();
            assert!((nominal - mu).abs() < 0.01 * mu, "{nominal} vs {mu}");
        }
        // gentle braking (slip 1 %, linear): a lower bound only
        let [(lo, up)] =
            longitudinal_bounds(&p, &geo, &table, &braked(&p, 0.85, -0.01, 1.0, 0.05), [BAND_SIGMAS]).bounds;
        assert!(up.is_infinite() && lo < 0.85, "[{lo}, {up}]");
        // the same ABS slip with vx known only to 2 m/s: it could be fake, no upper bound
        let [(_, up)] = longitudinal_bounds(&p, &geo, &table, &braked(&p, 0.3, -0.042, 1.0, 2.0), [BAND_SIGMAS]).bounds;
        assert!(up.is_infinite(), "{up}");
    }

    /// A tire 30 % softer than declared, held just past its own peak: at the declared slip
    /// stiffness it reads as one far past it, where a lower g means a higher mu; at the
    /// stiffness its brake ramp showed (`slip_slope.rs`) it reads its road. The bounds are
    /// the declared doubt's either way.
    #[test]
    fn a_soft_tire_reads_its_road_at_the_stiffness_its_ramp_showed() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let (mu, c) = (0.85, 0.7);
        let mut e = braked(&p, mu, -1.1 * 0.128 * mu / c, c, 0.05);
        let declared = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        assert!(declared.nominal_mu.unwrap() > mu + 0.03, "{:?}", declared.nominal_mu);
        e.reading_factor = [c; 4];
        let ramp = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let read = ramp.nominal_mu.unwrap();
        assert!((read - mu).abs() < 0.01 * mu, "{read}");
        assert_eq!(ramp.bounds, declared.bounds);
    }

    /// An ABS release: the wheel speed recovers faster than the force follows it (tire
    /// relaxation, the force observer), and for those milliseconds the force stands high
    /// against a falling linear force, which reads as saturation at the wrong mu. The
    /// bounds doubt it in proportion to the rates' gap, and not a lag both sides share.
    #[test]
    fn a_force_that_lags_its_slip_widens_the_wheels_bounds() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let mu = 0.85;
        let holding = braked(&p, mu, -1.1 * 0.128 * mu, 1.0, 0.05);
        let bounds = |e: &LongitudinalEvidence| {
            let [b] = longitudinal_bounds(&p, &geo, &table, e, [BAND_SIGMAS]).bounds;
            b
        };
        let steady = bounds(&holding);
        // the linear force falling at 20 /s relative (the slip halves in 35 ms), the force not yet
        let mut releasing = holding;
        releasing.linear_rate_nps = holding.linear_n.map(|l| -20.0 * l);
        let doubted = bounds(&releasing);
        // (past the peak the lower end is the peak's, which no stiffness moves)
        assert!(
            doubted.0 <= steady.0 && doubted.1 > steady.1,
            "{doubted:?} vs {steady:?}"
        );
        // both falling alike: a lag they share, no doubt
        releasing.fx_rate_nps = holding.fx_n.map(|f| -20.0 * f);
        assert_eq!(bounds(&releasing), steady);
        // no lag declared: only the force observer's own
        let p0 = Params {
            relaxation_length_x_m: 0.0,
            ..p
        };
        releasing.fx_rate_nps = [0.0; 4];
        let [small] = longitudinal_bounds(&p0, &geo, &table, &releasing, [BAND_SIGMAS]).bounds;
        assert!(small.1 < doubted.1, "{small:?} vs {doubted:?}");
    }

    /// A car 10 % heavier than declared: its wheels' loads are 10 % above the observer's,
    /// each reads mu 10 % high, and the accelerometer's m a (in the declared mass, 10 %
    /// below the wheels' summed force) gives the ratio that takes it off.
    #[test]
    fn the_wheels_mean_is_free_of_a_mass_error() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let (mu, heavier) = (0.85, 1.1);
        let kappa = -1.1 * 0.128 * mu;
        let mut e = braked(&p, mu, kappa, 1.0, 0.05);
        e.fx_n = e.fx_n.map(|fx| heavier * fx);
        let wheels_sum: f64 = e.fx_n.iter().sum();
        e.body_fx_n = wheels_sum / heavier;
        let read = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let corrected = read.nominal_mu.unwrap() * read.mass_ratio.unwrap();
        assert!((corrected - mu).abs() < 0.01 * mu, "{corrected}");
        // each wheel alone still reads the heavier car's 10 % more
        assert!(
            read.wheel_mu.iter().all(|&m| (m / mu - heavier).abs() < 0.01),
            "{:?}",
            read.wheel_mu
        );
        // with a wheel that reads nothing the forces cannot tell the mass
        e.linear_n[3] = 0.0;
        assert_eq!(
            longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).mass_ratio,
            None
        );
    }

    /// Split mu: each wheel's own mu is its road's, and a side force (the car yawing on
    /// split mu) counts in it, where Fx alone would read the wheel's friction low.
    #[test]
    fn each_wheel_reads_its_own_road_on_split_mu() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let roads = [0.85, 0.3, 0.85, 0.3];
        let mut e = braked_on(&p, roads);
        let bounds = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        let read = bounds.wheel_mu;
        for (i, (&got, &mu)) in read.iter().zip(&roads).enumerate() {
            assert!((got - mu).abs() < 0.01 * mu, "wheel {i}: {got} vs {mu}");
        }
        // each side's bounds hold its own road, and the dry side's lower bound is above the
        // icy side's upper: one band for both would have to exclude one of them
        let [left, right] = bounds.sides;
        let [(lo_l, up_l)] = left.bounds;
        let [(lo_r, up_r)] = right.bounds;
        assert!(lo_l <= 0.85 && 0.85 <= up_l, "left [{lo_l}, {up_l}]");
        assert!(lo_r <= 0.3 && 0.3 <= up_r, "right [{lo_r}, {up_r}]");
        assert!(lo_l > up_r, "left [{lo_l}, {up_l}], right [{lo_r}, {up_r}]");
        for (side, mu) in [(left, 0.85), (right, 0.3)] {
            let got = side.nominal_mu.unwrap();
            assert!((got - mu).abs() < 0.01 * mu, "{got} vs {mu}");
        }
        // the same wheels with a side force of half their Fx each read sqrt(1.25) more,
        // and their sides read nothing: the side force's split is a guess there
        e.fy_share_n = e.fx_n.map(|fx| 0.5 * fx);
        let turning = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]);
        for (got, flat) in turning.wheel_mu.iter().zip(&read) {
            assert!((got / flat - 1.25f64.sqrt()).abs() < 1e-12, "{got} vs {flat}");
        }
        assert!(turning.sides.iter().all(|side| side.nominal_mu.is_none()));
        // a side force of a fifth of Fx: read, 2 % above the road
        e.fy_share_n = e.fx_n.map(|fx| 0.2 * fx);
        let sides = longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).sides;
        for (side, mu) in sides.iter().zip([0.85, 0.3]) {
            let got = side.nominal_mu.unwrap();
            assert!((got / mu - 1.04f64.sqrt()).abs() < 0.01, "{got} vs {mu}");
        }
        // a wheel rolling freely says nothing
        e.linear_n[0] = 0.0;
        assert_eq!(
            longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).wheel_mu[0],
            0.0
        );
    }

    /// A road change reaches a side's front wheel first: its two wheels' bounds cross, and
    /// the side's band is then the hull of both, which holds either road.
    #[test]
    fn a_side_on_two_roads_bounds_either() {
        let p = bench_plant_longitudinal_curve();
        let (geo, table) = (Geometry::new(&p), SaturationTable::new(&p.tire_curve_x));
        let e = braked_on(&p, [0.3, 0.3, 0.85, 0.85]);
        for side in longitudinal_bounds(&p, &geo, &table, &e, [BAND_SIGMAS]).sides {
            let [(lo, up)] = side.bounds;
            assert!(lo <= 0.3 && 0.85 <= up, "[{lo}, {up}]");
        }
    }

    /// Braking at 0.85 g moves load forwards; tires whose peak friction falls with the load
    /// (the truth's p_D -0.2, two declared sigmas from the observer's -0.1 +- 0.05) grip
    /// less per newton on the loaded front wheels: the bounds hold the road's mu there only
    /// when the observer knows the law.
    #[test]
    fn the_wheels_bounds_hold_mu_under_load_transfer_with_the_grip_law_declared() {
        let observer_with = |sensitivity: f64, std: f64| Params {
            friction_load_sensitivity: sensitivity,
            // the other errors at 0: the grip law alone
            uncertainty: Uncertainty {
                friction_load_sensitivity: std,
                ..Uncertainty::NONE
            },
            ..Params::default()
        };
        let (mu, true_sensitivity) = (0.85, -0.2);
        let l = Params::default().lf_m + Params::default().lr_m;
        let p0 = Params::default();
        let static_n = [p0.lr_m, p0.lr_m, p0.lf_m, p0.lf_m].map(|arm| 0.5 * p0.m_kg * p0.g_mps2 * arm / l);
        // 0.85 g with h = 0.46 m moves 2 x 1,230 N onto the front wheels
        let shift_n = 0.5 * p0.m_kg * 0.85 * p0.g_mps2 * p0.h_m / l;
        let fz: [f64; 4] = std::array::from_fn(|i| static_n[i] + if i < 2 { shift_n } else { -shift_n });
        let evidence = |p: &Params| {
            // each wheel just past its peak
            let (mut fx, mut linear) = ([0.0; 4], [0.0; 4]);
            for i in 0..4 {
                let mu_tire = mu * (1.0 + true_sensitivity * (fz[i] / static_n[i] - 1.0));
                let kappa = -1.1 * 0.128 * mu_tire;
                fx[i] = mu_tire * fz[i] * p.tire_curve_x.eval(p.slip_stiffness_per_load * kappa / mu_tire).0;
                linear[i] = p.slip_stiffness_per_load * fz[i] * kappa;
            }
            LongitudinalEvidence {
                fx_n: fx,
                linear_n: linear,
                fx_rate_nps: [0.0; 4],
                linear_rate_nps: [0.0; 4],
                fz_n: fz,
                fy_share_n: [0.0; 4],
                vx_mps: 20.0,
                vx_std_mps: 0.05,
                body_fx_n: fx.iter().sum(),
                body_fx_rate_nps: 0.0,
                reading_factor: [1.0; 4],
            }
        };
        let bounds = |p: &Params| {
            let table = SaturationTable::new(&p.tire_curve_x);
            let [(lo, up)] = longitudinal_bounds(p, &Geometry::new(p), &table, &evidence(p), [BAND_SIGMAS]).bounds;
            (lo, up)
        };
        let (lo, up) = bounds(&observer_with(-0.1, 0.05));
        assert!(lo <= mu && mu <= up, "[{lo}, {up}]");
        assert!(up - lo < 0.5, "past the peak the wheels bound mu: [{lo}, {up}]");
        // friction in proportion to the load, and sure of it: the loaded front wheels read
        // a lower road mu than the rear ones, and the bounds miss the truth (they cross:
        // 0.90 from below, 0.81 from above)
        let (lo, up) = bounds(&observer_with(0.0, 0.0));
        assert!(!(lo <= mu && mu <= up), "[{lo}, {up}]");
    }
}
