//! The public API contract: validation, sub-stepping, seeding, reset and state handling.

use observer::{
    DecodeError, Estimate, Estimator, InputError, Inputs, Observer, ParamError, Params, State, StepError, TireCurve,
};

fn cruising(r: f64, delta: f64) -> Inputs {
    let omega = 22.0 / 0.353;
    Inputs {
        ax_mps2: 0.1,
        ay_mps2: r * 22.0,
        yaw_rate_radps: r,
        delta_rad: [delta, delta, 0.0, 0.0],
        omega_radps: [omega; 4],
        torque_nm: [0.0, 0.0, 120.0, 120.0],
    }
}

#[test]
fn param_error_names_parameter_value_and_rule() {
    let e = Observer::new(Params {
        m_kg: -1.0,
        ..Params::default()
    })
    .unwrap_err();
    assert_eq!(e.to_string(), "parameter m_kg = -1 is invalid: must be > 0");
    let _: &dyn std::error::Error = &e;
}

#[test]
fn every_non_physical_parameter_is_rejected() {
    let d = Params::default();
    let mf = |shape_c, curvature_e| Params {
        tire_curve: TireCurve::MagicFormula { shape_c, curvature_e },
        ..d
    };
    let cases: Vec<(Params, &str)> = vec![
        (Params { m_kg: 0.0, ..d }, "m_kg"),
        (Params { reff_m: 0.0, ..d }, "reff_m"),
        (
            Params {
                lf_m: 0.0,
                lr_m: 0.0,
                ..d
            },
            "lf_m + lr_m",
        ),
        (Params { lf_m: -0.5, ..d }, "lf_m"),
        (Params { iw_kgm2: -1.0, ..d }, "iw_kgm2"),
        (Params { iz_kgm2: -1.0, ..d }, "iz_kgm2"),
        (Params { k1: 0.0, ..d }, "k1"),
        (Params { k2: -1.0, ..d }, "k2"),
        (Params { k3: 0.0, ..d }, "k3"),
        (Params { k4: -3.0, ..d }, "k4"),
        (
            Params {
                internal_step_s: 0.0,
                ..d
            },
            "internal_step_s",
        ),
        (
            Params {
                internal_step_s: f64::NAN,
                ..d
            },
            "internal_step_s",
        ),
        (
            Params {
                mu_min: 0.8,
                mu_max: 0.8,
                ..d
            },
            "mu_max",
        ),
        (Params { mu_init: 2.0, ..d }, "mu_init"),
        (
            Params {
                velocity_wheels: [false; 4],
                ..d
            },
            "velocity_wheels",
        ),
        (
            Params {
                cy_rear_npr: f64::INFINITY,
                ..d
            },
            "cy_rear_npr",
        ),
        (mf(0.9, -1.0), "tire_shape_c"),
        (mf(2.0, -1.0), "tire_shape_c"),
        (mf(1.3, 1.0), "tire_curvature_e"),
        (mf(1.3, f64::NAN), "tire_curvature_e"),
        (
            Params {
                cy_peak_load_factor: 0.3,
                ..d
            },
            "cy_peak_load_factor",
        ),
        (
            Params {
                uncertainty: observer::Uncertainty {
                    cy_rear_rel: -0.1,
                    ..d.uncertainty
                },
                ..d
            },
            "uncertainty.cy_rear_rel",
        ),
        (
            Params {
                uncertainty: observer::Uncertainty {
                    cg_position_m: f64::NAN,
                    ..d.uncertainty
                },
                ..d
            },
            "uncertainty.cg_position_m",
        ),
        (
            Params {
                friction_load_sensitivity: -1.2,
                ..d
            },
            "friction_load_sensitivity",
        ),
        (
            Params {
                uncertainty: observer::Uncertainty {
                    friction_load_sensitivity: -0.05,
                    ..d.uncertainty
                },
                ..d
            },
            "uncertainty.friction_load_sensitivity",
        ),
        // a fuzzer's denormal g: 1/g is inf, and a car at rest read 0 * inf as its friction
        (Params { g_mps2: 5e-324, ..d }, "g_mps2"),
        (
            Params {
                uncertainty: observer::Uncertainty {
                    accel_x_mps2: -0.1,
                    ..d.uncertainty
                },
                ..d
            },
            "uncertainty.accel_x_mps2",
        ),
        // a prior beyond g would overflow the ax offset learner's covariance
        (
            Params {
                ax_offset_init_std_mps2: 1e200,
                ..d
            },
            "ax_offset_init_std_mps2",
        ),
    ];
    for (p, name) in cases {
        let e: ParamError = p.validate().unwrap_err();
        assert_eq!(e.name, name, "{e}");
        assert!(Observer::new(p).is_err());
    }
    assert!(d.validate().is_ok());
}

#[test]
fn defaults_are_table_1_with_the_product_corrections() {
    let d = Params::default();
    assert_eq!(d.estimator, Estimator::Ekf);
    assert_eq!(Estimator::default(), Estimator::Ekf);
    assert_eq!(
        (d.m_kg, d.cy_front_npr, d.cy_rear_npr, d.lf_m, d.lr_m),
        (1723.0, 19350.0, 19350.0, 1.232, 1.468)
    );
    assert_eq!((d.reff_m, d.iw_kgm2, d.h_m, d.g_mps2), (0.353, 1.5, 0.46, 9.81));
    assert_eq!((d.bf_m, d.br_m, d.iz_kgm2, d.b_nms), (1.5, 1.5, 2800.0, 0.05));
    assert_eq!(d.velocity_wheels, [true, true, false, false]);
}

#[test]
fn estimate_before_the_first_step() {
    let p = Params::default();
    let obs = Observer::new(p).unwrap();
    let e: Estimate = obs.estimate();
    assert_eq!((e.vx_mps, e.mu, e.mu_informed), (0.0, p.mu_init, false));
    assert_eq!((e.mu_lower, e.mu_upper), (p.mu_min, p.mu_max));
    assert!(!obs.state().is_seeded());
}

#[test]
fn first_step_seeds_from_the_wheel_speeds() {
    let mut obs = Observer::new(Params::default()).unwrap();
    obs.step(&cruising(0.0, 0.0), 1e-3).unwrap();
    let e = obs.estimate();
    assert!((e.vx_mps - 22.0).abs() < 1e-3, "vx = {}", e.vx_mps);
    assert_eq!(e.vy_mps, 0.0);
    assert!(obs.state().is_seeded());
}

#[test]
fn non_finite_input_is_rejected_and_leaves_the_state_untouched() {
    let mut obs = Observer::new(Params::default()).unwrap();
    obs.step(&cruising(0.1, 0.02), 0.01).unwrap();
    let before = obs.state();
    let mut bad = cruising(0.1, 0.02);
    bad.omega_radps[2] = f64::NAN;
    let err = obs.step(&bad, 0.01).unwrap_err();
    match err {
        StepError::Input(InputError { name, value }) => {
            assert_eq!(name, "omega_radps[2]");
            assert!(value.is_nan());
        }
        other => panic!("wrong error {other}"),
    }
    assert!(err.to_string().contains("omega_radps[2]"), "{err}");
    assert_eq!(obs.state(), before);
    bad = cruising(0.1, 0.02);
    bad.ay_mps2 = f64::NEG_INFINITY;
    assert!(obs.step(&bad, 0.01).unwrap_err().to_string().contains("ay_mps2"));
    assert_eq!(obs.state(), before);
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e9] {
        let e = obs.step(&cruising(0.1, 0.02), dt).unwrap_err();
        assert!(matches!(e, StepError::Step { .. }), "dt {dt}: {e}");
        assert_eq!(obs.state(), before);
    }
}

#[test]
fn a_step_is_its_sub_steps() {
    let inp = cruising(0.15, 0.03);
    let mut a = Observer::new(Params::default()).unwrap();
    let mut b = a.clone();
    a.step(&inp, 0.01).unwrap();
    for _ in 0..10 {
        b.step(&inp, 0.001).unwrap();
    }
    assert_eq!(a.state(), b.state());
    // dt not a multiple of the internal step: the remainder is one shorter sub-step
    a.step(&inp, 0.0025).unwrap();
    b.step(&inp, 0.001).unwrap();
    b.step(&inp, 0.001).unwrap();
    b.step(&inp, 0.0005).unwrap();
    assert_eq!(a.state(), b.state());
}

#[test]
fn reset_returns_to_the_state_after_new() {
    let p = Params::default();
    let fresh = Observer::new(p).unwrap();
    let mut obs = fresh.clone();
    for _ in 0..100 {
        obs.step(&cruising(0.2, 0.04), 0.01).unwrap();
    }
    assert_ne!(obs.state(), fresh.state());
    obs.reset();
    assert_eq!(obs.state(), fresh.state());
    assert_eq!(obs.params(), &p);
}

#[test]
fn state_round_trips_bit_exactly_and_resumes_identically() {
    for mode in [Estimator::Paper, Estimator::Ekf] {
        let p = Params {
            estimator: mode,
            ..Params::default()
        };
        let mut a = Observer::new(p).unwrap();
        for k in 0..300 {
            a.step(&cruising(0.2, 0.04 + 1e-4 * k as f64), 0.01).unwrap();
        }
        let bytes = a.state().to_bytes();
        let decoded = State::from_bytes(&bytes).unwrap();
        assert_eq!(decoded, a.state());
        assert_eq!(decoded.to_bytes(), bytes);
        let mut b = Observer::new(p).unwrap();
        b.set_state(decoded);
        for _ in 0..50 {
            a.step(&cruising(0.25, 0.05), 0.01).unwrap();
            b.step(&cruising(0.25, 0.05), 0.01).unwrap();
        }
        assert_eq!(a.state(), b.state());
        assert_eq!(a.estimate(), b.estimate());
    }
}

#[test]
fn foreign_truncated_and_overlong_bytes_are_errors() {
    let mut obs = Observer::new(Params::default()).unwrap();
    obs.step(&cruising(0.1, 0.02), 0.01).unwrap();
    let good = obs.state().to_bytes();
    assert!(matches!(State::from_bytes(&[]), Err(DecodeError::Truncated { .. })));
    assert!(matches!(
        State::from_bytes(&good[..good.len() - 1]),
        Err(DecodeError::Truncated { .. })
    ));
    let mut long = good.clone();
    long.push(0);
    assert!(matches!(State::from_bytes(&long), Err(DecodeError::BadLength { .. })));
    let mut magic = good.clone();
    magic[0] = b'X';
    assert_eq!(State::from_bytes(&magic), Err(DecodeError::BadMagic));
    let mut version = good.clone();
    version[4] = 99;
    assert!(matches!(
        State::from_bytes(&version),
        Err(DecodeError::UnsupportedVersion { version: 99 })
    ));
    let mut flag = good.clone();
    flag[10] = 7;
    assert!(matches!(
        State::from_bytes(&flag),
        Err(DecodeError::InvalidValue { index: 0 })
    ));
    let mut nan = good.clone();
    nan[11..19].copy_from_slice(&f64::NAN.to_le_bytes());
    let e = State::from_bytes(&nan).unwrap_err();
    assert!(matches!(e, DecodeError::InvalidValue { index: 1 }));
    assert!(!e.to_string().is_empty());
}

#[test]
fn observer_is_send_and_clone() {
    fn check<T: Send + Clone + 'static>() {}
    check::<Observer>();
    check::<State>();
}

#[test]
fn low_speed_freezes_vy_and_mu() {
    for mode in [Estimator::Paper, Estimator::Ekf] {
        let p = Params {
            estimator: mode,
            ..Params::default()
        };
        let mut obs = Observer::new(p).unwrap();
        let omega = 2.0 / p.reff_m;
        let inp = Inputs {
            ax_mps2: 0.0,
            ay_mps2: 0.6,
            yaw_rate_radps: 0.3,
            delta_rad: [0.3, 0.3, 0.0, 0.0],
            omega_radps: [omega; 4],
            torque_nm: [0.0; 4],
        };
        for _ in 0..200 {
            obs.step(&inp, 0.01).unwrap();
        }
        let e = obs.estimate();
        assert!(e.vx_mps < p.vx_min_mps && e.vx_mps > 1.0, "vx {}", e.vx_mps);
        assert_eq!((e.vy_mps, e.mu, e.mu_informed), (0.0, p.mu_init, false), "{mode:?}");
        assert!(e.fy_n.iter().all(|f| f.is_finite()));
    }
}

#[test]
fn finite_but_impossible_states_are_refused() {
    let mut obs = Observer::new(Params::default()).unwrap();
    obs.step(&cruising(0.1, 0.02), 0.01).unwrap();
    let good = obs.state().to_bytes();
    // payload: header 10 bytes, flag byte, then f64 fields vx, vy, mu, cov[0][0] ...
    let field = |k: usize| 11 + 8 * k;
    let mut neg_mu = good.clone();
    neg_mu[field(2)..field(3)].copy_from_slice(&(-0.5f64).to_le_bytes());
    assert!(matches!(
        State::from_bytes(&neg_mu),
        Err(DecodeError::InvalidValue { index: 3 })
    ));
    let mut neg_var = good.clone();
    neg_var[field(3)..field(4)].copy_from_slice(&(-1.0f64).to_le_bytes());
    assert!(matches!(
        State::from_bytes(&neg_var),
        Err(DecodeError::InvalidValue { index: 4 })
    ));
}

/// A restored state may hold any positive mu, also one below `mu_min` and certain of it (a
/// fuzzed FMU state did): the estimator steps on from it without a panic and brings mu back into range.
#[test]
fn a_restored_mu_below_the_floor_steps_on() {
    let mut obs = Observer::new(Params::default()).unwrap();
    obs.step(&cruising(0.1, 0.02), 0.01).unwrap();
    let mut bytes = obs.state().to_bytes();
    let field = |k: usize| 11 + 8 * k;
    bytes[field(2)..field(3)].copy_from_slice(&0.006f64.to_le_bytes());
    // and sure of it: var(mu) = cov[2][2], the 16th field
    bytes[field(15)..field(16)].copy_from_slice(&1e-8f64.to_le_bytes());
    obs.set_state(State::from_bytes(&bytes).unwrap());
    for _ in 0..100 {
        obs.step(&cruising(0.1, 0.02), 0.001).unwrap();
    }
    let e = obs.estimate();
    assert!(e.mu >= Params::default().mu_min && e.mu_lower <= e.mu_upper, "{e:?}");
}
