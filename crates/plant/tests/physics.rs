// the standard library's functions check the models here, not run them
#![allow(clippy::disallowed_methods)]
//! Physics checks of the plant (docs/plant.md): steady-state cornering, signs and energy.
//! Run with `cargo test -p plant --release -- --nocapture` to see the measured figures.

mod common;

use common::{all_finite, inputs, plant_with, run};
use plant::model::tire::TireParams;
use plant::model::{Plant, PlantInputs, PlantParams};

const V80: f64 = 80.0 / 3.6;

/// Steady-state yaw-rate gain r/delta of the linear single-track model with axle
/// cornering stiffnesses `cf`, `cr` (N/rad per axle).
fn linear_yaw_gain(p: &PlantParams, cf: f64, cr: f64, v: f64) -> f64 {
    let l = p.wheelbase_m();
    let k = p.mass_kg / (l * l) * (p.lr_m / cf - p.lf_m / cr);
    (v / l) / (1.0 + k * v * v)
}

fn yaw_gain_case(cy_f: f64, cy_r: f64) {
    let mut plant = plant_with(|p| {
        p.cornering_stiffness_f_n_per_rad = cy_f;
        p.cornering_stiffness_r_n_per_rad = cy_r;
    });
    let delta = 0.004; // road-wheel angle: ay about 0.2-0.5 m/s^2
    let swa = delta * plant.params().steering_ratio;
    run(&mut plant, 15.0, 0.01, |_| inputs(swa, 0.85, V80), |_, _| {});
    let o = plant.outputs();
    let gain = o.yaw_rate_radps / delta;
    let expected = linear_yaw_gain(plant.params(), 2.0 * cy_f, 2.0 * cy_r, o.vx_mps);
    println!(
        "yaw gain Cy {cy_f}/{cy_r}: plant {gain:.4} 1/s, linear single-track {expected:.4} 1/s \
         ({:+.2} %), ay {:.3} m/s^2",
        100.0 * (gain / expected - 1.0),
        o.ay_mps2
    );
    assert!(o.ay_mps2.abs() < 1.0, "not small: {}", o.ay_mps2);
    assert!((gain / expected - 1.0).abs() < 0.05, "{gain} vs {expected}");
}

#[test]
fn yaw_rate_gain_matches_linear_single_track_at_default_stiffness() {
    yaw_gain_case(19350.0, 19350.0);
}

#[test]
fn yaw_rate_gain_follows_the_stiffness_parameters() {
    // More rear stiffness: stronger understeer, a gain about half the default one.
    yaw_gain_case(15000.0, 25000.0);
}

/// Constant-speed skid pad (ISO 4138 steering-ramp method): the steering ramps slowly
/// at constant set speed; the result is the largest 1 s mean of the body lateral
/// acceleration before the car breaks away. Returns (ay_max, path acceleration at that
/// instant, |side slip| there in deg).
fn skid_pad(mu: f64, cy: f64, lock_ratio: f64, road_deg_per_s: f64, t_s: f64) -> (f64, f64, f64) {
    let v = 15.0;
    let mut plant = plant_with(|p| {
        p.differential_lock_ratio = lock_ratio;
        p.initial_speed_mps = v;
        p.cornering_stiffness_f_n_per_rad = cy;
        p.cornering_stiffness_r_n_per_rad = cy;
        // The skid pad measures the tires, not the engine: enough torque to hold speed
        // against the cornering drag, and a coarser internal step to save test time.
        p.max_drive_torque_nm = 1500.0;
        p.internal_step_s = 1e-3;
    });
    let rate = road_deg_per_s.to_radians() * plant.params().steering_ratio;
    let mut window = std::collections::VecDeque::new();
    let mut best = (0.0, 0.0, 0.0);
    let mut sum = 0.0;
    run(
        &mut plant,
        t_s,
        0.01,
        |t| inputs(rate * t, mu, v),
        |_, o| {
            assert!(all_finite(o));
            window.push_back(o.ay_mps2);
            sum += o.ay_mps2;
            if window.len() > 100 {
                sum -= window.pop_front().unwrap();
                let mean = sum / 100.0;
                if mean > best.0 {
                    best = (mean, o.ax_mps2.hypot(o.ay_mps2), o.sideslip_rad.abs().to_degrees());
                }
            }
        },
    );
    println!(
        "skid pad mu {mu} Cy {cy} lock {lock_ratio}: max steady ay {:.3} m/s^2 = {:.3} mu g, path accel {:.3} \
         = {:.3} mu g, side slip {:.1} deg",
        best.0,
        best.0 / (mu * 9.81),
        best.1,
        best.1 / (mu * 9.81),
        best.2
    );
    best
}

/// The skid pad of `skid_pad` with an open differential reaches at least 90 % of mu g and
/// never more than mu g (2 % for the 1 s averaging).
fn assert_reaches_mu_g(mu: f64, cy: f64, road_deg_per_s: f64, t_s: f64) {
    let (ay, a, _) = skid_pad(mu, cy, 0.0, road_deg_per_s, t_s);
    let mu_g = mu * 9.81;
    assert!(ay > 0.9 * mu_g && a < 1.02 * mu_g, "mu {mu} Cy {cy}: {ay} {a}");
}

#[test]
fn skid_pad_low_mu_reaches_mu_g() {
    assert_reaches_mu_g(0.3, 19350.0, 0.1, 45.0);
}

#[test]
fn skid_pad_high_mu_with_ordinary_tire_stiffness_reaches_mu_g() {
    // 60000 N/rad is about 13 per rad normalized by the wheel load, an ordinary tire.
    assert_reaches_mu_g(0.85, 60000.0, 0.15, 60.0);
    assert_reaches_mu_g(0.3, 60000.0, 0.05, 60.0);
}

#[test]
fn skid_pad_high_mu_with_the_soft_default_tire_is_limited_by_cornering_drag() {
    // The paper's Cy (4.5 per rad normalized) puts the lateral peak near 28 deg: at the
    // limit the tire forces tilt back by the slip angle, and the rear axle must spend
    // part of its grip on the drive force that replaces this drag. The plant therefore
    // stays below mu g here (see docs/plant.md), but must still get close and never
    // exceed it.
    let (ay, a, _) = skid_pad(0.85, 19350.0, 0.0, 0.25, 40.0);
    let mu_g = 0.85 * 9.81;
    assert!(ay > 0.8 * mu_g && a < 1.0 * mu_g, "{ay} {a}");
    // A limited-slip differential keeps the inner rear wheel from spinning up and gains
    // some of the gap, not all: the undriven front axle caps the car (next test).
    let (ay_lsd, a_lsd, _) = skid_pad(0.85, 19350.0, 0.4, 0.25, 40.0);
    assert!(
        ay_lsd > ay + 0.015 * mu_g && a_lsd < 1.0 * mu_g,
        "{ay_lsd} vs open {ay}"
    );
}

/// The largest force an undriven tire can put across its own direction of travel,
/// `max over alpha of Fy(alpha) cos(alpha)`, as a fraction of its peak `mu Fz`: the
/// force tilts back by the slip angle, and the drive of another axle must replace the
/// drag `Fy sin(alpha)`. At static load on mu 0.85.
fn path_normal_share_of_an_undriven_tire(cy: f64) -> f64 {
    let p = PlantParams::default();
    let tire = TireParams::new(p.static_load_f_n(), cy, &p);
    let fz = p.static_load_f_n();
    let peak = tire.peak_mu(fz, 0.85) * fz;
    (1..=900)
        .map(|k| {
            let alpha = (k as f64 * 0.05).to_radians();
            tire.forces(0.0, alpha, fz, 0.85).fy_n * alpha.cos() / peak
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_soft_default_tire_cannot_hold_mu_g_across_the_path_on_an_undriven_axle() {
    // Why the skid pad above stays near 0.85 mu g with the paper's Cy even with a locked
    // differential: the front tires peak at slip angles around 20 deg, where their force
    // points back by that much. An ordinary tire peaks at a few degrees and loses almost
    // nothing.
    let soft = path_normal_share_of_an_undriven_tire(19350.0);
    let ordinary = path_normal_share_of_an_undriven_tire(60000.0);
    println!("undriven tire, largest path-normal force / peak force: Cy 19350 {soft:.3}, Cy 60000 {ordinary:.3}");
    assert!(soft < 0.95 && ordinary > 0.98, "{soft} {ordinary}");
}

#[test]
fn straight_driving_keeps_lateral_motion_zero_and_holds_speed() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    run(
        &mut plant,
        20.0,
        0.01,
        |_| PlantInputs::default(),
        |_, o| {
            assert_eq!(o.vy_mps, 0.0);
            assert_eq!(o.yaw_rate_radps, 0.0);
            assert_eq!(o.ay_mps2, 0.0);
        },
    );
    let o = plant.outputs();
    assert!((o.vx_mps - V80).abs() < 0.02, "{}", o.vx_mps);
    // The driver holds speed against drag: traction at the rear, a small positive slip.
    assert!(o.fx_n[2] > 0.0 && o.kappa[2] > 0.0 && o.torque_nm[2] > 0.0);
    // New set speed: the driver follows it.
    run(&mut plant, 30.0, 0.01, |_| inputs(0.0, 0.85, 25.0), |_, _| {});
    assert!((plant.outputs().vx_mps - 25.0).abs() < 0.1);
}

#[test]
fn coast_down_loses_speed_monotonically() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let mut last = plant.outputs().vx_mps;
    run(
        &mut plant,
        60.0,
        0.1,
        |_| inputs(0.0, 0.85, 0.0),
        |_, o| {
            assert!(o.vx_mps < last, "speed rose: {} -> {}", last, o.vx_mps);
            assert!(o.ax_mps2 < 0.0 && o.torque_nm == [0.0; 4]);
            last = o.vx_mps;
        },
    );
    assert!(last > 5.0 && last < 20.0, "{last}");
}

#[test]
fn braking_stops_the_car_and_holds_it() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let brake = PlantInputs {
        speed_setpoint_mps: 0.0,
        brake_torque_command_nm: 500.0,
        ..PlantInputs::default()
    };
    let mut min_vx = f64::INFINITY;
    run(
        &mut plant,
        15.0,
        0.01,
        |_| brake,
        |t, o| {
            assert!(all_finite(o));
            min_vx = min_vx.min(o.vx_mps);
            if t > 0.5 && t < 5.0 {
                // 4 x 500 N m / Reff / m = 3.3 m/s^2 of deceleration, front loaded.
                assert!((o.ax_mps2 + 3.3).abs() < 0.3, "{}", o.ax_mps2);
                assert!(o.torque_nm.iter().all(|&t| (t + 500.0).abs() < 1e-9));
                assert!(o.fx_n.iter().all(|&f| f < 0.0));
                assert!(o.fz_n[0] > o.fz_n[2]);
            }
        },
    );
    let o = plant.outputs();
    assert!(o.vx_mps.abs() < 0.01 && min_vx > -0.05, "{} {}", o.vx_mps, min_vx);
    assert!(o.omega_radps.iter().all(|w| w.abs() < 0.05));
}

#[test]
fn locked_wheels_slide_to_a_stop_on_ice() {
    let mut plant = plant_with(|p| p.initial_mu_road = 0.3);
    let brake = PlantInputs {
        mu_road: 0.3,
        speed_setpoint_mps: 0.0,
        brake_torque_command_nm: 3000.0,
        ..PlantInputs::default()
    };
    let mut stopped_at = None;
    run(
        &mut plant,
        15.0,
        0.01,
        |_| brake,
        |t, o| {
            assert!(all_finite(o));
            if t > 1.0 && o.vx_mps > 2.0 {
                assert!(o.kappa.iter().all(|&k| k < -0.9), "{:?}", o.kappa);
            }
            if stopped_at.is_none() && o.vx_mps < 0.01 {
                stopped_at = Some(t);
            }
        },
    );
    // All four wheels slide at kappa = -1, so the deceleration is the sliding friction of
    // the Magic Formula there (the asymptote sin(C pi/2) of the curve, about 0.57 mu on
    // ice) times g; load transfer and drag change it by a few percent only.
    let p = *plant.params();
    let tire = TireParams::new(p.static_load_f_n(), p.cornering_stiffness_f_n_per_rad, &p);
    let fz = p.static_load_f_n();
    let sliding = -tire.forces(-1.0, 0.0, fz, 0.3).fx_n / (0.3 * fz);
    let expected = V80 / (sliding * 0.3 * p.gravity_mps2);
    let t = stopped_at.expect("stops");
    println!("locked-wheel stop on mu 0.3: {t:.2} s, sliding friction {sliding:.3} mu, expected {expected:.2} s");
    assert!(sliding > 0.5 && sliding < 0.8, "{sliding}");
    assert!((t / expected - 1.0).abs() < 0.1, "{t} vs {expected}");
}

/// ABS stop from 100 km/h with a brake command that locks every wheel without it
/// (`locked_wheels_slide_to_a_stop_on_ice`): each wheel's braking slip stays just past its
/// peak (the target 1.1 kappa_peak plus the controller's band), the car decelerates at
/// the peak friction (within load transfer and drag), and it comes to rest.
fn abs_stop(mu: f64) {
    let mut plant = plant_with(|p| {
        p.initial_mu_road = mu;
        p.initial_speed_mps = 100.0 / 3.6;
        p.abs_slip_over_peak = 1.1;
    });
    let p = *plant.params();
    let tire = TireParams::new(p.static_load_f_n(), p.cornering_stiffness_f_n_per_rad, &p);
    let peak = tire.peak_slip_ratio(mu);
    let brake = PlantInputs {
        mu_road: mu,
        speed_setpoint_mps: 0.0,
        brake_torque_command_nm: 3000.0,
        ..PlantInputs::default()
    };
    let (mut v_at_1s, mut v_at_2s) = (None, None);
    let mut worst_slip = (f64::INFINITY, 0.0f64);
    run(
        &mut plant,
        20.0,
        0.01,
        |_| brake,
        |t, o| {
            assert!(all_finite(o));
            if t > 0.5 && o.vx_mps > 5.0 {
                for &k in &o.kappa {
                    worst_slip = (worst_slip.0.min(-k), worst_slip.1.max(-k));
                }
            }
            if (t - 1.0).abs() < 1e-9 {
                v_at_1s = Some(o.vx_mps);
            }
            if (t - 2.0).abs() < 1e-9 {
                v_at_2s = Some(o.vx_mps);
            }
        },
    );
    let decel = (v_at_1s.unwrap() - v_at_2s.unwrap()) / (mu * p.gravity_mps2);
    println!(
        "ABS stop on mu {mu}: peak slip {peak:.3}, held in [{:.3}, {:.3}], deceleration {decel:.3} mu g",
        worst_slip.0, worst_slip.1
    );
    // never below the target; above it by the band, which the stability rule widens at
    // low speed (to 2.7 kappa_peak at 5 m/s on mu 0.3 with this command)
    let target = 1.1 * peak;
    assert!(
        worst_slip.0 > 0.9 * target && worst_slip.1 < 3.0 * peak,
        "slip {worst_slip:?}, target {target}"
    );
    // the peak at the static load; load transfer and the friction's load sensitivity
    // take a few percent, drag adds some
    assert!(decel > 0.9 && decel < 1.1, "{decel}");
    let o = plant.outputs();
    assert!(o.vx_mps.abs() < 0.01, "stops: {}", o.vx_mps);
}

#[test]
fn abs_holds_every_wheel_just_past_its_peak_and_stops_at_the_friction_limit() {
    for mu in [0.3, 0.85, 1.0] {
        abs_stop(mu);
    }
}

/// ABS stop from 100 km/h on mu 0.85 with the cycling controller: the wheels cycle through
/// their peak (the slip swings across the target band several times a second, the pressure
/// is released and rebuilt), no wheel locks above the controller's low-speed limit, and the
/// car still decelerates near the peak friction.
#[test]
fn cycling_abs_swings_each_wheel_through_its_peak_and_still_brakes_near_the_limit() {
    let mu = 0.85;
    let stop = abs_stop_record(mu, 1.1, 3.0, 0.5, |p| p.abs_cycle_time_s = 0.3);
    let (peak, slip) = (stop.peak_slip, stop.slip);
    let per_s = stop.crossings as f64 / 2.0 / 2.5;
    println!(
        "cycling ABS on mu {mu}: peak slip {peak:.3}, front-left slip in [{:.3}, {:.3}], {per_s:.1} cycles/s, deceleration {:.3} mu g",
        slip.0, slip.1, stop.decel_mu_g
    );
    assert!(
        slip.0 < 1.1 * peak && slip.1 > 1.1 * peak && slip.1 < 2.0 * peak,
        "{slip:?} against {peak}"
    );
    assert!((3.0..=20.0).contains(&per_s), "{per_s} cycles/s");
    assert!(stop.decel_mu_g > 0.85 && stop.decel_mu_g < 1.05, "{}", stop.decel_mu_g);
}

/// What an ABS stop from 100 km/h with 3000 N.m on every wheel shows of the front-left
/// wheel from `from_s` on (above 5 m/s): its braking slip's range, how often it crosses
/// the target (`over_peak` times the tire's peak slip), and the deceleration over the second
/// from `from_s`, in mu g.
struct AbsStop {
    peak_slip: f64,
    slip: (f64, f64),
    crossings: u32,
    decel_mu_g: f64,
    end_vx_mps: f64,
}

fn abs_stop_record(
    mu: f64,
    over_peak: f64,
    duration_s: f64,
    from_s: f64,
    controller: impl Fn(&mut PlantParams),
) -> AbsStop {
    let mut plant = plant_with(|p| {
        p.initial_mu_road = mu;
        p.initial_speed_mps = 100.0 / 3.6;
        p.abs_slip_over_peak = over_peak;
        controller(p);
    });
    let p = *plant.params();
    let peak_slip = TireParams::new(p.static_load_f_n(), p.cornering_stiffness_f_n_per_rad, &p).peak_slip_ratio(mu);
    let target = over_peak * peak_slip;
    let brake = PlantInputs {
        mu_road: mu,
        speed_setpoint_mps: 0.0,
        brake_torque_command_nm: 3000.0,
        ..PlantInputs::default()
    };
    let (mut crossings, mut above, mut slip) = (0, false, (f64::INFINITY, 0.0f64));
    let mut v_at = [0.0; 2];
    run(
        &mut plant,
        duration_s,
        0.001,
        |_| brake,
        |t, o| {
            assert!(all_finite(o));
            if t > from_s && o.vx_mps > 5.0 {
                let s = -o.kappa[0];
                slip = (slip.0.min(s), slip.1.max(s));
                if (s > target) != above {
                    above = !above;
                    crossings += 1;
                }
            }
            for (k, at) in [from_s, from_s + 1.0].iter().enumerate() {
                if (t - at).abs() < 1e-9 {
                    v_at[k] = o.vx_mps;
                }
            }
        },
    );
    AbsStop {
        peak_slip,
        slip,
        crossings,
        decel_mu_g: (v_at[0] - v_at[1]) / (mu * p.gravity_mps2),
        end_vx_mps: plant.outputs().vx_mps,
    }
}

/// PI-ABS stop from 100 km/h on mu 0.3 and 0.85 with the brake command that locks every
/// wheel without it: after the first second each wheel's braking slip settles at the
/// target (1.15 kappa_peak) with no release cycles (it crosses the target a few times,
/// not several times a second as the cycling controller does), the car decelerates at the
/// peak friction, and the controller lets go below `abs_min_speed_mps` so the car stops.
#[test]
fn pi_abs_holds_each_wheel_steadily_at_its_target_slip_and_brakes_at_the_limit() {
    for mu in [0.3, 0.85] {
        let stop = abs_stop_record(mu, 1.15, 15.0, 1.0, |p| {
            p.abs_pi_proportional_nm = 3000.0;
            p.abs_pi_integral_nm_per_s = 40000.0;
        });
        let (target, slip, crossings) = (1.15 * stop.peak_slip, stop.slip, stop.crossings);
        println!(
            "PI ABS on mu {mu}: target slip {target:.3}, front-left slip in [{:.3}, {:.3}], {crossings} crossings, deceleration {:.3} mu g",
            slip.0, slip.1, stop.decel_mu_g
        );
        assert!(
            slip.0 > 0.9 * target && slip.1 < 1.1 * target,
            "{slip:?} against {target}"
        );
        assert!(crossings <= 6, "{crossings} crossings: the PI cycles");
        assert!(stop.decel_mu_g > 0.9 && stop.decel_mu_g < 1.1, "{}", stop.decel_mu_g);
        assert!(stop.end_vx_mps.abs() < 0.01, "stops: {}", stop.end_vx_mps);
    }
}

/// Full throttle from standstill on snow with three times the torque the road takes: the
/// traction control holds each rear wheel's drive slip past its peak (never the runaway
/// spin of an uncontrolled wheel), the free front wheels roll without slip, and the car
/// accelerates at what the rear tires' peak gives: mu times the rear load over the mass.
#[test]
fn traction_control_holds_the_driven_wheels_at_their_peak_in_a_launch() {
    let mu = 0.3;
    let mut plant = plant_with(|p| {
        p.initial_mu_road = mu;
        p.initial_speed_mps = 0.0;
        p.max_drive_torque_nm = 2500.0;
        p.traction_slip_over_peak = 1.1;
    });
    let p = *plant.params();
    let peak = TireParams::new(p.static_load_r_n(), p.cornering_stiffness_r_n_per_rad, &p).peak_slip_ratio(mu);
    let (mut slip, mut v_at) = ((f64::INFINITY, 0.0f64), [0.0; 2]);
    run(
        &mut plant,
        20.0,
        0.01,
        |_| inputs(0.0, mu, 30.0),
        |t, o| {
            assert!(all_finite(o));
            if o.vx_mps > 10.0 {
                for i in [2, 3] {
                    slip = (slip.0.min(o.kappa[i]), slip.1.max(o.kappa[i]));
                }
                assert!(
                    o.kappa[0].abs() < 1e-3 && o.kappa[1].abs() < 1e-3,
                    "front {:?}",
                    o.kappa
                );
            }
            for (k, at) in [10.0, 15.0].iter().enumerate() {
                if (t - at).abs() < 1e-9 {
                    v_at[k] = o.vx_mps;
                }
            }
        },
    );
    let accel = (v_at[1] - v_at[0]) / 5.0;
    // the rear load while accelerating at `accel`, less drag and rolling losses
    let rear_share = (p.lf_m + p.cg_height_m * accel / p.gravity_mps2) / (p.lf_m + p.lr_m);
    let expected = mu * rear_share * p.gravity_mps2;
    println!(
        "launch on mu {mu}: peak {peak:.3}, rear slip in [{:.3}, {:.3}], {accel:.3} m/s^2 (peak grip {expected:.3})",
        slip.0, slip.1
    );
    assert!(
        slip.0 > 1.0 * peak && slip.1 < 1.1 * (1.0 + 0.25) * peak + 0.01,
        "{slip:?} against {peak}"
    );
    assert!(
        accel > 0.85 * expected && accel < 1.02 * expected,
        "{accel} against {expected}"
    );
}

/// ABS stop on split mu (left 0.85, right 0.3): each front wheel brakes at its own peak,
/// the rear axle select-low at the right (icy) wheel's, so the left side brakes harder
/// and the car yaws left without spinning; the plant's `mu` is the load-weighted mean and
/// the per-side outputs are the road's.
#[test]
fn split_mu_abs_brakes_each_front_wheel_at_its_own_peak_and_the_rear_select_low() {
    let mut plant = plant_with(|p| {
        p.initial_speed_mps = 100.0 / 3.6;
        p.abs_slip_over_peak = 1.1;
    });
    let brake = PlantInputs {
        mu_road_left: 0.85,
        mu_road_right: 0.3,
        speed_setpoint_mps: 0.0,
        brake_torque_command_nm: 3000.0,
        ..PlantInputs::default()
    };
    let mut checked = 0;
    run(
        &mut plant,
        3.0,
        0.01,
        |_| brake,
        |t, o| {
            assert!(all_finite(o));
            assert_eq!((o.mu_left, o.mu_right), (0.85, 0.3));
            let total: f64 = o.fz_n.iter().sum();
            let left = o.fz_n[0] + o.fz_n[2];
            let mean = (0.85 * left + 0.3 * (total - left)) / total;
            assert!((o.mu - mean).abs() < 1e-12, "{} against {mean}", o.mu);
            if t > 0.5 {
                // front: each wheel near its own road's peak force
                assert!(
                    -o.fx_n[0] / o.fz_n[0] > 0.7 && -o.fx_n[1] / o.fz_n[1] < 0.35,
                    "{:?}",
                    o.fx_n
                );
                // rear: one brake torque for both
                assert!((o.torque_nm[2] - o.torque_nm[3]).abs() < 1e-9 * o.torque_nm[2].abs());
                assert!(o.yaw_rate_radps > 0.0 && o.sideslip_rad.abs() < 15f64.to_radians());
                checked += 1;
            }
        },
    );
    assert!(checked > 200);
}

#[test]
fn starts_from_standstill_and_stands_still() {
    let mut plant = plant_with(|p| p.initial_speed_mps = 0.0);
    run(
        &mut plant,
        3.0,
        0.01,
        |_| inputs(0.0, 0.85, 0.0),
        |_, o| {
            assert_eq!(o.vx_mps, 0.0);
            assert!(all_finite(o));
        },
    );
    let mut last = 0.0;
    run(
        &mut plant,
        25.0,
        0.01,
        |_| inputs(0.0, 0.85, 10.0),
        |_, o| {
            assert!(all_finite(o) && o.vx_mps >= 0.0);
            // Monotone until the PI driver first nears its set speed (then it may overshoot).
            if last < 9.5 {
                assert!(o.vx_mps >= last - 1e-9, "{last} -> {}", o.vx_mps);
            }
            last = o.vx_mps;
        },
    );
    assert!((last - 10.0).abs() < 0.3, "{last}");
}

#[test]
fn load_transfer_moves_the_right_way_while_driving() {
    let p = PlantParams::default();
    let (sf, sr) = (p.static_load_f_n(), p.static_load_r_n());
    let mut plant = Plant::new(p).unwrap();
    // Accelerating: load moves to the rear.
    run(&mut plant, 1.0, 0.01, |_| inputs(0.0, 0.85, 30.0), |_, _| {});
    let o = plant.outputs();
    assert!(o.ax_mps2 > 0.5 && o.fz_n[2] > sr && o.fz_n[0] < sf);
    // Left turn: load moves to the right (outer) wheels.
    run(&mut plant, 5.0, 0.01, |_| inputs(0.5, 0.85, 20.0), |_, _| {});
    let o = plant.outputs();
    assert!(o.ay_mps2 > 2.0 && o.fz_n[1] > o.fz_n[0] && o.fz_n[3] > o.fz_n[2]);
    let total: f64 = o.fz_n.iter().sum();
    assert!((total - p.mass_kg * p.gravity_mps2).abs() < 1e-6 * total);
}

/// Scenario 5.2 of the paper: 80 deg steering-wheel step at 80 km/h on mu 0.85.
#[test]
fn scenario_5_2_step_steer_is_plausible() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let swa = 80f64.to_radians();
    let (mut ay_peak, mut beta_peak, mut r_peak) = (0.0f64, 0.0f64, 0.0f64);
    let mut min_vx = f64::INFINITY;
    run(
        &mut plant,
        20.0,
        1e-3,
        |_| inputs(swa, 0.85, V80),
        |t, o| {
            assert!(all_finite(o), "t {t}");
            ay_peak = ay_peak.max(o.ay_mps2);
            beta_peak = beta_peak.max(-o.sideslip_rad);
            r_peak = r_peak.max(o.yaw_rate_radps);
            min_vx = min_vx.min(o.vx_mps);
            assert!(o.yaw_rate_radps >= -1e-9, "spun: r {}", o.yaw_rate_radps);
        },
    );
    let o = plant.outputs();
    println!(
        "scenario 5.2: peak ay {ay_peak:.2} m/s^2, peak side slip {:.1} deg, peak yaw rate \
         {r_peak:.3} rad/s; at 20 s: vx {:.2} m/s, ay {:.2} m/s^2, side slip {:.1} deg, yaw \
         rate {:.3} rad/s",
        beta_peak.to_degrees(),
        o.vx_mps,
        o.ay_mps2,
        -o.sideslip_rad.to_degrees(),
        o.yaw_rate_radps
    );
    // Plausible for a B-class car on dry road: near but below mu g, the large body slip
    // that the soft Cy implies (docs/design/observer.md), no spin.
    assert!(ay_peak > 6.0 && ay_peak < 0.85 * 9.81, "{ay_peak}");
    assert!(o.ay_mps2 > 4.0 && o.ay_mps2 < ay_peak);
    let beta = -o.sideslip_rad.to_degrees();
    assert!(beta > 2.0 && beta < 12.0, "{beta}");
    assert!(beta_peak.to_degrees() < 20.0);
    assert!(min_vx > 12.0);
}

#[test]
fn spin_out_on_the_printed_one_metre_track_stays_finite() {
    // 1 m track, full torque and big steering steps: inner wheels lift, the rear spins
    // up and the car spins; nothing may become NaN. Then the same on ice.
    let mut plant = plant_with(|p| {
        p.track_f_m = 1.0;
        p.track_r_m = 1.0;
        p.max_drive_torque_nm = 2000.0;
    });
    let mut lifted = false;
    // Lift needs ay > g b / (2 h) = 10.7 m/s^2, hence a grippy road.
    run(
        &mut plant,
        20.0,
        1e-3,
        |t| inputs(if t < 10.0 { 4.0 } else { -4.0 }, 1.3, 40.0),
        |_, o| {
            assert!(all_finite(o));
            lifted |= o.fz_n.contains(&0.0);
            assert!(o.fz_n.iter().all(|&f| f >= 0.0));
        },
    );
    assert!(lifted, "the 1 m track should lift a wheel in this manoeuvre");
    let mut plant = plant_with(|p| p.max_drive_torque_nm = 2000.0);
    run(
        &mut plant,
        20.0,
        1e-3,
        |_| inputs(8.0, 0.3, 40.0),
        |_, o| assert!(all_finite(o)),
    );
}

#[test]
fn right_turn_mirrors_left_turn() {
    let mut left = Plant::new(PlantParams::default()).unwrap();
    let mut right = Plant::new(PlantParams::default()).unwrap();
    for _ in 0..3000 {
        left.step(&inputs(1.0, 0.85, V80), 1e-3).unwrap();
        right.step(&inputs(-1.0, 0.85, V80), 1e-3).unwrap();
    }
    let (l, r) = (left.outputs(), right.outputs());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs());
    assert!(l.yaw_rate_radps > 0.1 && l.vy_mps < 0.0);
    assert!(close(l.yaw_rate_radps, -r.yaw_rate_radps));
    assert!(close(l.vy_mps, -r.vy_mps) && close(l.ay_mps2, -r.ay_mps2));
    assert!(close(l.vx_mps, r.vx_mps));
    assert!(close(l.fz_n[0], r.fz_n[1]) && close(l.fy_n[2], -r.fy_n[3]));
}

#[test]
fn road_mu_step_is_followed_and_stays_finite() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let mu_at = |t: f64| if t < 3.0 { 0.85 } else { 0.3 };
    let mut seen_low = false;
    run(
        &mut plant,
        10.0,
        1e-3,
        |t| inputs(0.5, mu_at(t), V80),
        |t, o| {
            assert!(all_finite(o));
            assert_eq!(o.mu, mu_at(t - 1e-3));
            if t > 5.0 {
                // The lateral force is now bounded by the low mu.
                let total: f64 = o.fz_n.iter().sum();
                let fy: f64 = o.fy_n.iter().map(|f| f.abs()).sum();
                assert!(fy <= 0.3 * 1.1 * total);
                seen_low = true;
            }
        },
    );
    assert!(seen_low);
}

/// The wheel and body equations the observer relies on hold for the reported signals:
/// `Iw omega' = T - Reff Fx - B omega` and `ax = vx' - r vy`, `ay = vy' + r vx`.
#[test]
fn reported_torque_force_and_acceleration_satisfy_the_observer_equations() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let manoeuvre = PlantInputs {
        steering_wheel_angle_rad: 1.0,
        brake_torque_command_nm: 300.0,
        speed_setpoint_mps: 30.0,
        mu_road: 0.85,
        ..PlantInputs::default()
    };
    run(&mut plant, 1.0, 0.01, |_| manoeuvre, |_, _| {});
    let p = *plant.params();
    let h = 1e-5;
    let a = plant.outputs();
    plant.step(&manoeuvre, h).unwrap();
    let b = plant.outputs();
    for i in 0..4 {
        let rhs = |o: &plant::model::PlantOutputs| {
            (o.torque_nm[i] - p.wheel_radius_m * o.fx_n[i] - p.bearing_friction_nms_per_rad * o.omega_radps[i])
                / p.wheel_inertia_kgm2
        };
        let fd = (b.omega_radps[i] - a.omega_radps[i]) / h;
        let mean = 0.5 * (rhs(&a) + rhs(&b));
        assert!(
            (fd - mean).abs() < 1e-3 * (1.0 + mean.abs()),
            "wheel {i}: {fd} vs {mean}"
        );
    }
    let r = 0.5 * (a.yaw_rate_radps + b.yaw_rate_radps);
    let ax = (b.vx_mps - a.vx_mps) / h - r * 0.5 * (a.vy_mps + b.vy_mps);
    let ay = (b.vy_mps - a.vy_mps) / h + r * 0.5 * (a.vx_mps + b.vx_mps);
    assert!((ax - 0.5 * (a.ax_mps2 + b.ax_mps2)).abs() < 1e-3, "{ax}");
    assert!((ay - 0.5 * (a.ay_mps2 + b.ay_mps2)).abs() < 1e-3, "{ay}");
    // Torque sign: brake against forward rotation is negative at the front wheels.
    assert!(a.torque_nm[0] < 0.0 && a.torque_nm[1] < 0.0);
}

/// Without drive, drag and bearing friction, the tires can only dissipate: the kinetic
/// energy of body and wheels must not grow while coasting through a turn.
#[test]
fn coasting_through_a_turn_never_gains_energy() {
    let mut plant = plant_with(|p| {
        p.drag_area_m2 = 0.0;
        p.bearing_friction_nms_per_rad = 0.0;
        p.driver_ki_nm_per_m = 0.0;
    });
    let p = *plant.params();
    let energy = |o: &plant::model::PlantOutputs| {
        0.5 * p.mass_kg * (o.vx_mps.powi(2) + o.vy_mps.powi(2))
            + 0.5 * p.yaw_inertia_kgm2 * o.yaw_rate_radps.powi(2)
            + o.omega_radps
                .iter()
                .map(|w| 0.5 * p.wheel_inertia_kgm2 * w * w)
                .sum::<f64>()
    };
    let e0 = energy(&plant.outputs());
    let mut last = e0;
    run(
        &mut plant,
        10.0,
        0.01,
        |t| inputs(2.0 * (t / 2.0).min(1.0), 0.85, 0.0),
        |_, o| {
            let e = energy(o);
            // The relaxed slips store a little spring energy; allow that, nothing more.
            assert!(e <= last + 1e-6 * e0, "energy rose {last} -> {e}");
            last = e;
        },
    );
    assert!(last < 0.9 * e0);
}

#[test]
fn lagged_load_transfer_follows_the_quasi_static_one() {
    // The default first-order lag against the algebraic (quasi-static) load transfer in a
    // 5.2-like step steer: the same trajectory within a few percent while the loads move,
    // the same loads once the turn is steady.
    let lagged = |tau: f64| {
        let mut plant = plant_with(|p| p.load_transfer_time_constant_s = tau);
        let mut trace = Vec::new();
        run(
            &mut plant,
            6.0,
            1e-3,
            |t| inputs(if t < 0.5 { 0.0 } else { 40f64.to_radians() }, 0.85, V80),
            |_, o| trace.push(*o),
        );
        trace
    };
    let quasi_static = lagged(0.0);
    let default = lagged(PlantParams::default().load_transfer_time_constant_s);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (q, d) in quasi_static.iter().zip(&default) {
        worst.0 = worst.0.max((q.ay_mps2 - d.ay_mps2).abs());
        worst.1 = worst.1.max((q.yaw_rate_radps - d.yaw_rate_radps).abs());
        let fz = (0..4).map(|i| (q.fz_n[i] - d.fz_n[i]).abs()).fold(0.0, f64::max);
        worst.2 = worst.2.max(fz);
    }
    let (q, d) = (quasi_static.last().unwrap(), default.last().unwrap());
    let steady_fz = (0..4).map(|i| (q.fz_n[i] - d.fz_n[i]).abs()).fold(0.0, f64::max);
    println!(
        "load-transfer lag {} s vs quasi-static, 40 deg step at 80 km/h: largest difference ay \
         {:.3} m/s^2 (peak {:.2}), yaw rate {:.4} rad/s, wheel load {:.0} N; at 6 s wheel load {steady_fz:.2} N",
        PlantParams::default().load_transfer_time_constant_s,
        worst.0,
        quasi_static.iter().map(|o| o.ay_mps2).fold(0.0, f64::max),
        worst.1,
        worst.2
    );
    assert!(worst.0 < 0.02 && worst.1 < 0.001, "{worst:?}");
    assert!(worst.2 > 10.0, "the lag must be visible in the loads: {worst:?}");
    assert!(steady_fz < 1.0, "{steady_fz}");
}
