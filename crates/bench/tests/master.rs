//! The master's rules on the real FMUs: exact repeatability, the Jacobi exchange at t_k,
//! start values kept for unplayed inputs, a swapped-in FMU, and clear refusals.

mod common;

use bench::master::{Experiment, Failure, simulate};
use bench::ssp::Value;
use scenario::Signal;
use std::collections::BTreeMap;

fn experiment(stop_s: f64) -> Experiment {
    let mut inputs = BTreeMap::new();
    inputs.insert(
        "steeringWheelAngle".to_string(),
        Signal::Points(vec![(0.0, 0.0), (0.2, 0.0), (0.5, 1.0)]),
    );
    inputs.insert("speedSetpoint".to_string(), Signal::Constant(20.0));
    inputs.insert("mu_road".to_string(), Signal::Constant(0.6));
    Experiment {
        stop_s,
        step_s: 1e-3,
        inputs,
        parameters: vec![("Plant".into(), "initialSpeed".into(), Value::Real(20.0))],
        replace: BTreeMap::new(),
    }
}

#[test]
fn the_same_experiment_gives_the_same_bits() {
    let ssp = common::open_plant_ssp();
    let a = simulate(&ssp, &experiment(1.0)).unwrap().recording;
    let b = simulate(&ssp, &experiment(1.0)).unwrap().recording;
    assert_eq!(a.names, b.names);
    assert_eq!(a.len(), 1001);
    for (name, (x, y)) in a.names.iter().zip(a.columns.iter().zip(&b.columns)) {
        assert!(
            x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()),
            "{name} differs between two runs"
        );
    }
}

#[test]
fn inputs_are_sampled_at_the_communication_points_and_outputs_recorded_there() {
    let ssp = common::open_plant_ssp();
    let rec = simulate(&ssp, &experiment(0.6)).unwrap().recording;
    let steering = rec.require("steeringWheelAngle").unwrap();
    for (k, &t) in rec.time.iter().enumerate() {
        assert_eq!(t, k as f64 * 1e-3, "t_k = k h, not accumulated");
        assert_eq!(
            steering[k],
            Signal::Points(vec![(0.0, 0.0), (0.2, 0.0), (0.5, 1.0)]).value(t)
        );
    }
    // The plant's road-wheel angle follows the steering one step later: at t_k it has
    // integrated [t_(k-1), t_k] with the input sampled at t_(k-1), so it is still 0 at 0.201 s
    // and moves by 0.202 s.
    let delta = rec.require("Plant.delta_fl").unwrap();
    let k = |t: f64| (t / 1e-3).round() as usize;
    assert_eq!(delta[k(0.201)], 0.0);
    assert!(delta[k(0.202)] > 0.0);
}

#[test]
fn an_input_the_experiment_does_not_play_keeps_its_start_value() {
    let ssp = common::open_plant_ssp();
    let mut e = experiment(0.05);
    e.inputs.remove("mu_road");
    let rec = simulate(&ssp, &e).unwrap().recording;
    // VehiclePlant.xml: mu_road start = 0.85; the bus default (0) must not reach the plant,
    // and the recorded system input shows what the plant uses.
    assert!(rec.require("Plant.mu").unwrap().iter().all(|&mu| mu == 0.85));
    assert!(rec.require("mu_road").unwrap().iter().all(|&mu| mu == 0.85));
}

#[test]
fn a_swapped_in_fmu_is_used_for_its_component() {
    let ssp = common::open_plant_ssp();
    let packaged = common::workspace().join("fmu/VehiclePlant.fmu");
    let mut e = experiment(0.3);
    let reference = simulate(&ssp, &e).unwrap().recording;
    e.replace.insert("Plant".into(), packaged);
    let swapped = simulate(&ssp, &e).unwrap().recording;
    assert_eq!(
        reference.columns, swapped.columns,
        "the same plant FMU, loaded from fmu/, runs the same"
    );
    e.replace.insert(
        "Plant".into(),
        common::workspace().join("fmu/VelocityFrictionObserver.fmu"),
    );
    match simulate(&ssp, &e) {
        Err(Failure::Setup(message)) => {
            assert!(
                message.contains("VelocityFrictionObserver.fmu has no variable \"steeringWheelAngle\""),
                "{message}"
            )
        }
        other => panic!(
            "an observer in the plant's place must be refused before stepping, got {:?}",
            other.err()
        ),
    }
}

#[test]
fn bad_experiments_are_refused_before_stepping() {
    let ssp = common::open_plant_ssp();
    let mut e = experiment(0.0105);
    let Err(Failure::Setup(message)) = simulate(&ssp, &e) else {
        panic!("0.0105 s is not a whole number of 1 ms steps")
    };
    assert!(message.contains("not a whole number"), "{message}");
    e.stop_s = 0.1;
    e.inputs.insert("throttle".into(), Signal::Constant(1.0));
    let Err(Failure::Setup(message)) = simulate(&ssp, &e) else {
        panic!("unknown system input accepted")
    };
    assert!(
        message.contains("no input \"throttle\"") && message.contains("steeringWheelAngle"),
        "{message}"
    );
    e.inputs.remove("throttle");
    e.parameters
        .push(("Plant".into(), "noiseSeed".into(), Value::Real(2.5)));
    let Err(Failure::Setup(message)) = simulate(&ssp, &e) else {
        panic!("a Real for an Integer parameter was accepted")
    };
    assert!(
        message.contains("\"noiseSeed\" has FMI type Integer; Real(2.5) does not fit"),
        "{message}"
    );
}

#[test]
fn a_plant_that_fails_mid_run_is_a_run_failure_naming_component_and_time() {
    let ssp = common::open_plant_ssp();
    let mut e = experiment(0.2);
    // A non-finite road friction from 0.1 s: the plant must refuse it (docs/variables.md: SI,
    // finite inputs), and the master must say who refused and when.
    e.inputs.insert(
        "mu_road".into(),
        Signal::Points(vec![(0.0, 0.6), (0.1, 0.6), (0.1005, f64::NAN)]),
    );
    match simulate(&ssp, &e) {
        Err(Failure::Run(message)) => assert!(message.contains("component \"Plant\" at t = 0.1"), "{message}"),
        other => panic!("expected a run failure, got {:?}", other.err()),
    }
}

/// The two ways of playing a scenario give the same signals: the ScenarioDriver FMU in the
/// closed system (the packaged SSP), and the master itself on an open system's inputs.
/// Not bit for bit: the driver evaluates at t_k + h (its communication point plus the
/// step), the master at (k + 1) h, which can differ in the last bit of the time; a signal
/// then differs by about 1e-16 of its size, and the plant behind it by as little.
#[test]
fn the_driver_fmu_and_the_master_play_a_scenario_alike() {
    use bench::variant::{Mode, Options, Variant, experiment};
    let (closed, open) = (common::ssp(), common::open_plant_ssp());
    for scenario in common::scenarios() {
        for mirrored in [false, true]
            .into_iter()
            .filter(|&m| !m || scenario.mirrorable("steeringWheelAngle"))
        {
            let variant = Variant {
                mirrored,
                ..Variant::new(Mode::Extended)
            };
            let options = Options {
                duration_s: Some(scenario.duration_s.min((scenario.onset_s + 2.0).ceil())),
                ..Options::default()
            };
            let by_driver = simulate(
                &closed,
                &experiment(&scenario, &variant, &closed.system, &options).unwrap(),
            )
            .unwrap()
            .recording;
            let by_master = simulate(&open, &experiment(&scenario, &variant, &open.system, &options).unwrap())
                .unwrap()
                .recording;
            let what = format!("{} {}", scenario.id, variant.label());
            for signal in common::PLANT_INPUTS {
                let (a, b) = (
                    by_driver.require(&format!("Driver.{signal}")).unwrap(),
                    by_master.require(signal).unwrap(),
                );
                // the two time bases (t_k + h summed, and (k + 1) h) part by float rounding,
                // about 1e-13 s after 10^4 steps, times the steepest ramp (3000 N.m in 0.15 s)
                let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max);
                assert!(
                    worst <= 1e-12,
                    "{what}: {signal} differs by {worst} (relative to its range)"
                );
            }
            for output in ["Plant.vx", "Plant.ay", "Plant.mu"] {
                let (a, b) = (by_driver.require(output).unwrap(), by_master.require(output).unwrap());
                let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(worst <= 1e-9, "{what}: {output} differs by {worst}");
            }
            if variant.mirrored {
                assert!(
                    by_driver.require("Plant.ay").unwrap().iter().any(|&ay| ay < -1.0),
                    "{what} turns right"
                );
            }
        }
    }
}
