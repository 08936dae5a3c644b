//! The FMI 3.0 archives through the master: every scenario in both observer modes gives
//! the same bits as the FMI 2.0 archives (one source, one binary, two C APIs), a system
//! may mix the standards, and an FMI 3.0 FMU's refusals reach the user under FMI 3.0's
//! names for the calls.

mod common;

use bench::master::Failure;
use bench::record::Recording;
use bench::runner::run;
use bench::ssp::{Ssp, Value};
use bench::variant::{Mode, Options, Variant};

/// Every sample of every signal, as bits: equal NaNs match, -0.0 and 0.0 do not.
fn assert_same_bits(a: &Recording, b: &Recording, what: &str) {
    assert_eq!(a.names, b.names, "{what}: signals");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.time), bits(&b.time), "{what}: time");
    for (name, (x, y)) in a.names.iter().zip(a.columns.iter().zip(&b.columns)) {
        if let Some(k) = x.iter().zip(y).position(|(p, q)| p.to_bits() != q.to_bits()) {
            panic!(
                "{what}: {name} differs first at t = {} s: {} vs {}",
                a.time[k], x[k], y[k]
            );
        }
    }
}

#[test]
fn every_scenario_in_both_modes_gives_the_same_bits_through_the_fmi3_archives() {
    let fmi2 = common::ssp();
    let fmi3 = Ssp::open(&common::fmi3_ssp_path()).expect("the FMI 3.0 system opens");
    let options = Options::default();
    let scenarios = common::scenarios();
    assert!(scenarios.len() >= 18, "every scenario file: {}", scenarios.len());
    for scenario in &scenarios {
        for mode in Mode::BOTH {
            let what = format!("{} ({mode:?})", scenario.id);
            let a = run(&fmi2, scenario, &Variant::new(mode), &options).unwrap_or_else(|e| panic!("{what}: {e}"));
            let b =
                run(&fmi3, scenario, &Variant::new(mode), &options).unwrap_or_else(|e| panic!("{what}, FMI 3.0: {e}"));
            assert_same_bits(&a.recording, &b.recording, &what);
            assert!(a.recording.time.len() > 1000, "{what}: a whole run");
        }
    }
}

#[test]
fn a_system_may_mix_the_standards() {
    let ssp = common::ssp();
    let scenario = scenario::Scenario::find(&common::scenario_dir(), "5.4").unwrap();
    let fmi3_plant = common::packaged("fmu/fmi3/VehiclePlant.fmu");
    let mut mixed = Options::default();
    mixed.replace.insert("Plant".into(), fmi3_plant);
    let a = run(&ssp, &scenario, &Variant::new(Mode::Extended), &Options::default()).unwrap();
    let b = run(&ssp, &scenario, &Variant::new(Mode::Extended), &mixed).unwrap();
    assert_same_bits(&a.recording, &b.recording, "5.4 with an FMI 3.0 plant");
}

#[test]
fn an_fmi3_components_refusal_names_its_fmi3_call() {
    let fmi3 = Ssp::open(&common::fmi3_ssp_path()).unwrap();
    let scenario = scenario::Scenario::find(&common::scenario_dir(), "5.1").unwrap();
    let refused = |component: &str, name: &str, value: Value| {
        let options = Options {
            parameters: vec![(component.into(), name.into(), value)],
            ..Options::default()
        };
        match run(&fmi3, &scenario, &Variant::new(Mode::Extended), &options) {
            Err(Failure::Setup(message)) => message,
            other => panic!("{component}.{name} accepted: {:?}", other.err()),
        }
    };
    // An enumeration is an Int64 in FMI 3.0: its range is checked by fmi3SetInt64.
    let message = refused("Observer", "tireCurve", Value::Integer(7));
    assert!(
        message.contains("fmi3SetInt64 returned fmi3Error") && message.contains("tireCurve = 7 is outside its range"),
        "{message}"
    );
    // FMI 2.0's fmi2SetupExperiment + fmi2EnterInitializationMode are one call in 3.0; the
    // parameters are checked when initialization ends.
    let message = refused("Plant", "mass", Value::Real(-5.0));
    assert!(
        message.contains("component \"Plant\": fmi3ExitInitializationMode returned fmi3Error")
            && message.contains("mass = -5 kg is invalid"),
        "{message}"
    );
}

#[test]
fn the_fmi2_importer_refuses_an_fmi3_archive_with_a_sentence_and_back() {
    let fmi3 = common::packaged("fmu/fmi3/VehiclePlant.fmu");
    let fmi2 = common::workspace().join("fmu/VehiclePlant.fmu");
    let message = fmi2_import::Fmu::open(&fmi3).err().expect("refused");
    assert!(
        message.ends_with("is an FMI 3.0 FMU; this importer reads FMI 2.0 (fmi3-import reads FMI 3.0)"),
        "{message}"
    );
    let message = fmi3_import::Fmu::open(&fmi2).err().expect("refused");
    assert!(
        message.ends_with("is an FMI 2.0 FMU; this importer reads FMI 3.0"),
        "{message}"
    );
}
