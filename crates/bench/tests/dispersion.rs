//! The dispersion campaign: reproducible draws with the declared spreads, the same results
//! on any number of threads, and the CI-sized campaign against its known-miss list.
mod common;

use bench::dispersion::{DECLARED, draw_cars};
use std::process::Command;

fn nominal(ssp: &bench::ssp::Ssp, name: &str) -> f64 {
    let plant = ssp.system.component("Plant").expect("a Plant component");
    plant
        .parameters
        .iter()
        .rev()
        .find(|(n, _)| n == name)
        .and_then(|(_, v)| v.as_f64())
        .expect("bound in the SSD")
}

#[test]
fn draws_are_reproducible_and_spread_as_the_observer_declares() {
    let ssp = common::ssp();
    let cars = draw_cars(&ssp.system, 2000, 7, &[]).expect("the SSD has every nominal value");
    let again = draw_cars(&ssp.system, 2000, 7, &[]).expect("draw");
    let other = draw_cars(&ssp.system, 2000, 8, &[]).expect("draw");
    let values = |cars: &[bench::dispersion::Car], name: &str| -> Vec<f64> {
        cars.iter()
            .map(|c| c.drawn.iter().find(|(n, _, _)| n == name).map(|d| d.1).expect("drawn"))
            .collect()
    };
    assert_eq!(values(&cars, "mass"), values(&again, "mass"), "same seed, same cars");
    assert_ne!(
        values(&cars, "mass"),
        values(&other, "mass"),
        "another seed, other cars"
    );
    // the SSD declares Cy to 10 % and the mass to 5 %: the plants are drawn with that spread
    for (name, declared) in [
        ("corneringStiffnessFront", 0.1),
        ("corneringStiffnessRear", 0.1),
        ("mass", 0.05),
    ] {
        let base = nominal(&ssp, name);
        let rel: Vec<f64> = values(&cars, name).iter().map(|v| v / base - 1.0).collect();
        let mean = rel.iter().sum::<f64>() / rel.len() as f64;
        let std = (rel.iter().map(|r| (r - mean) * (r - mean)).sum::<f64>() / rel.len() as f64).sqrt();
        assert!(
            mean.abs() < 0.01 && (std / declared - 1.0).abs() < 0.1,
            "{name}: mean {mean}, std {std}"
        );
    }
    let wheelbase = nominal(&ssp, "lf") + nominal(&ssp, "lr");
    for (lf, lr) in values(&cars, "lf").iter().zip(values(&cars, "lr")) {
        assert!((lf + lr - wheelbase).abs() < 1e-12, "the CG moves, the axles stay");
    }
    assert!(
        cars.iter()
            .all(|c| c.max_sigmas() <= bench::dispersion::TRUNCATE_SIGMAS)
    );
    assert_eq!(DECLARED.len(), 10);
}

fn campaign(out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let root = common::workspace();
    Command::new(env!("CARGO_BIN_EXE_bench"))
        .current_dir(&root)
        .args(["dispersion", "--no-plot", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("bench runs")
}

#[test]
fn a_campaign_gives_the_same_table_on_one_thread_and_on_two() {
    common::ssp_path();
    let (one, two) = (common::temp_dir("dispersion-1"), common::temp_dir("dispersion-2"));
    for (dir, jobs) in [(&one, "1"), (&two, "2")] {
        let out = campaign(dir, &["--cars", "2", "--seed", "5", "--jobs", jobs]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let read =
        |dir: &std::path::Path, file: &str| std::fs::read_to_string(dir.join("dispersion").join(file)).expect(file);
    assert_eq!(read(&one, "runs.csv"), read(&two, "runs.csv"));
    // the summary differs only in the command line it quotes
    let strip = |text: String| {
        text.replace("--jobs 1", "")
            .replace("--jobs 2", "")
            .replace(one.to_str().unwrap(), "")
            .replace(two.to_str().unwrap(), "")
    };
    assert_eq!(strip(read(&one, "summary.md")), strip(read(&two, "summary.md")));
}

/// The CI-sized campaign (10 cars, seed 1) with `extra` options, checked against its list:
/// fails on a new miss and on a listed one that is met now.
fn ci_campaign_matches_its_list(name: &str, extra: &[&str]) {
    common::ssp_path();
    let dir = common::temp_dir(name);
    let mut args = vec!["--cars", "10", "--seed", "1", "--check"];
    args.extend_from_slice(extra);
    let out = campaign(&dir, &args);
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The dispersed cars against crates/bench/known-dispersion-misses.txt.
#[test]
fn the_ci_campaign_misses_exactly_the_known_floors() {
    ci_campaign_matches_its_list("dispersion-ci", &[]);
}

/// The same on the production sensors, each car's sensors drawn too
/// (`sensors/production-esc.toml`, its [spreads]), against its own list.
#[test]
fn the_ci_campaign_on_production_sensors_misses_exactly_its_known_floors() {
    ci_campaign_matches_its_list(
        "dispersion-ci-production",
        &[
            "--parameters",
            "sensors/production-esc.toml",
            "--known-misses",
            "crates/bench/known-dispersion-misses-production-esc.txt",
        ],
    );
}

/// The told-wrong campaign: the nominal car, the observer told each declared parameter off
/// by a draw of its declared spread, against its own list.
#[test]
fn the_ci_campaign_told_wrong_values_misses_exactly_its_known_floors() {
    ci_campaign_matches_its_list(
        "dispersion-ci-told-wrong",
        &[
            "--told-wrong",
            "--known-misses",
            "crates/bench/known-told-wrong-misses.txt",
        ],
    );
}
