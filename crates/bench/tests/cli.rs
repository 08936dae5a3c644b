//! The `bench` binary as CI and users meet it: help, the default paths, and clear errors
//! with the documented exit codes for bad scenarios, broken SSPs and bad connections.

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bench"))
        .args(args)
        .current_dir(common::workspace())
        .output()
        .expect("bench runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The command was refused as bad input (exit code 2), naming every one of `needles`.
fn assert_input_error(out: &Output, needles: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        needles.iter().all(|n| err.contains(n)),
        "expected {needles:?} in: {err}"
    );
}

/// A copy of the packaged SSP whose SystemStructure.ssd went through `edit`.
fn ssp_with(name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(common::ssp_path()).unwrap()).unwrap();
    let path = common::temp_dir(name).join("edited.ssp");
    let mut out = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "SystemStructure.ssd" {
            bytes = edit(&String::from_utf8(bytes).unwrap()).into_bytes();
        }
        out.start_file(name.as_str(), zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
    path
}

fn run_short(ssp: &Path) -> Output {
    let out = ssp.with_extension("results");
    let (ssp, out) = (ssp.to_str().unwrap(), out.to_str().unwrap());
    bench(&[
        "run",
        "5.4",
        "--mode",
        "extended",
        "--duration",
        "1.1",
        "--no-plot",
        "--ssp",
        ssp,
        "--out",
        out,
    ])
}

#[test]
fn help_lists_the_commands_and_exit_codes() {
    let out = bench(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for word in ["run", "all", "floors", "robustness", "--bench", "Exit codes"] {
        assert!(text.contains(word), "--help does not mention {word}:\n{text}");
    }
}

#[test]
fn a_short_run_writes_csv_and_png_and_prints_metrics() {
    let dir = common::temp_dir("short-run");
    let out = bench(&[
        "run",
        "5.4",
        "--mode",
        "both",
        "--duration",
        "1.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("| 5.4 | paper |") && stdout.contains("| 5.4 | extended |"),
        "{stdout}"
    );
    for file in ["paper.csv", "paper.png", "extended.csv", "extended.png"] {
        let path = dir.join("5.4").join(file);
        assert!(
            std::fs::metadata(&path).map(|m| m.len() > 1000).unwrap_or(false),
            "{} missing or empty",
            path.display()
        );
    }
    let csv = std::fs::read_to_string(dir.join("5.4/extended.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for column in [
        "time",
        "Driver.steeringWheelAngle",
        "Plant.vx",
        "Plant.mu",
        "Observer.mu_est",
        "Observer.mu_informed",
    ] {
        assert!(header.split(',').any(|c| c == column), "CSV lacks {column}");
    }
    assert_eq!(
        csv.lines().count(),
        1 + 1501,
        "1.5 s at 1 ms is 1501 samples plus the header"
    );
    let png = std::fs::read(dir.join("5.4/extended.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// `--fmi 3` runs the FMI 3.0 twin of the system and writes the FMI 2.0 system's CSVs, byte
/// for byte; a standard the bench does not have is a usage error.
#[test]
fn fmi_3_runs_the_fmi3_system_with_the_fmi2_systems_results() {
    let dir = common::temp_dir("cli-fmi3");
    let csv = |fmi: &str| {
        let out = dir.join(fmi);
        let args = [
            "--fmi",
            fmi,
            "run",
            "5.1",
            "--mode",
            "both",
            "--duration",
            "1.5",
            "--no-plot",
            "--out",
        ];
        let run = bench(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert!(run.status.success(), "--fmi {fmi}: {}", stderr(&run));
        ["paper", "extended"].map(|mode| std::fs::read(out.join(format!("5.1/{mode}.csv"))).unwrap())
    };
    assert!(
        csv("2") == csv("3"),
        "the FMI 3.0 system's CSV differs from the FMI 2.0 system's"
    );
    let out = bench(&["--fmi", "4", "list"]);
    assert_input_error(&out, &["'4'", "possible values: 2, 3"]);
    let out = bench(&["--fmi", "3", "--ssp", "fmu/ObserverBench.ssp", "list"]);
    assert_input_error(&out, &["'--fmi <FMI>' cannot be used with '--ssp <SSP>'"]);
}

#[test]
fn a_bad_scenario_file_names_line_and_key() {
    let dir = common::temp_dir("bad-scenario");
    let text = std::fs::read_to_string(common::scenario_dir().join("5.4-j-turn.toml")).unwrap();
    let cases = [
        (
            text.replace("unit = \"deg\"", "unit = \"degree\""),
            "inputs.steeringWheelAngle.unit",
            "degree",
        ),
        (
            text.replace("duration = 10.0", "duration = \"ten\""),
            "duration",
            "invalid type",
        ),
        (
            text.replace("onset = 1.0", "onset = 1.0\nspeed = 3"),
            "speed",
            "unknown field",
        ),
    ];
    for (i, (bad, key, what)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{i}.toml"));
        std::fs::write(&file, bad).unwrap();
        let out = bench(&["run", file.to_str().unwrap(), "--no-plot"]);
        assert_input_error(&out, &[" line ", key, what]);
    }
    let out = bench(&["run", "no-such-scenario"]);
    assert_input_error(&out, &["no scenario \"no-such-scenario\""]);
}

#[test]
fn a_corrupted_or_missing_ssp_is_refused() {
    let dir = common::temp_dir("corrupt-ssp");
    let garbage = dir.join("garbage.ssp");
    std::fs::write(&garbage, b"this is not a zip archive").unwrap();
    let out = run_short(&garbage);
    assert_input_error(&out, &["is not a zip archive"]);

    let out = run_short(&dir.join("missing.ssp"));
    assert_input_error(&out, &["cannot open SSP", "cargo xtask fmu"]);

    let truncated = ssp_with("truncated-ssd", |ssd| ssd[..ssd.len() / 2].to_string());
    let out = run_short(&truncated);
    assert_input_error(&out, &["SystemStructure.ssd: line", "malformed XML"]);

    let no_fmu = ssp_with("no-fmu", |ssd| {
        ssd.replace("resources/VehiclePlant.fmu", "resources/Missing.fmu")
    });
    let out = run_short(&no_fmu);
    assert_input_error(&out, &["resources/Missing.fmu, which the archive does not contain"]);
}

#[test]
fn an_unknown_variable_in_a_connection_is_named() {
    let renamed = ssp_with("unknown-variable", |ssd| {
        ssd.replace(
            r#"<ssd:Connector name="omega_rl" kind="output">"#,
            r#"<ssd:Connector name="omega_rear_left" kind="output">"#,
        )
        .replace(r#"startConnector="omega_rl""#, r#"startConnector="omega_rear_left""#)
    });
    let out = run_short(&renamed);
    assert_input_error(
        &out,
        &["VehiclePlant.fmu has no variable \"omega_rear_left\"", "SSD line"],
    );

    let dangling = ssp_with("dangling-connection", |ssd| {
        ssd.replace(r#"endConnector="yawRate""#, r#"endConnector="yawrate""#)
    });
    let out = run_short(&dangling);
    assert_input_error(&out, &["Observer.yawrate, which is not an input connector"]);
}

#[test]
fn a_missing_replacement_fmu_is_an_input_error() {
    let out = bench(&[
        "run",
        "5.4",
        "--duration",
        "1.1",
        "--no-plot",
        "--replace",
        "Plant=/nonexistent/Plant.fmu",
    ]);
    assert_input_error(&out, &["component \"Plant\": cannot open FMU /nonexistent/Plant.fmu"]);
    let out = bench(&[
        "run",
        "5.4",
        "--duration",
        "1.1",
        "--no-plot",
        "--set",
        "Observer.noSuchGain=1",
    ]);
    assert_input_error(&out, &["has no parameter \"noSuchGain\""]);
}

#[test]
fn a_run_shorter_than_the_onset_is_refused_before_simulating() {
    let out = bench(&["run", "5.4", "--duration", "0.5", "--no-plot"]);
    assert_input_error(&out, &["ends before the scenario's onset at 1 s"]);
}

/// "5230 ns", "50.9 us", "2.7 ms" as ns.
fn parse_duration_ns(cell: &str) -> f64 {
    let (value, unit) = cell.trim().split_once(' ').expect("value and unit");
    let scale = match unit {
        "ns" => 1.0,
        "us" => 1e3,
        "ms" => 1e6,
        other => panic!("unit {other}"),
    };
    value.parse::<f64>().expect("a number") * scale
}

#[test]
fn latency_reports_ordered_percentiles_and_instruction_counts_per_fmu() {
    let dir = common::temp_dir("latency");
    let out = bench(&[
        "latency",
        "--steps",
        "3000",
        "--scenarios",
        "5.4",
        "--duration",
        "1.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report = std::fs::read_to_string(dir.join("latency.md")).expect("latency.md");
    for component in ["Plant", "Observer"] {
        let row = report
            .lines()
            .find(|l| l.starts_with(&format!("| 5.4 | {component} |")))
            .unwrap_or_else(|| panic!("no row for {component}:\n{report}"));
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        // two whole runs of 1500 steps
        assert_eq!(cells[3], "3000", "{row}");
        let ns: Vec<f64> = cells[4..8].iter().map(|c| parse_duration_ns(c)).collect();
        assert!(
            ns[0] > 0.0 && ns.windows(2).all(|w| w[0] <= w[1]),
            "p50 <= p99 <= p99.9 <= max: {row}"
        );
    }
    let has_valgrind = Command::new("valgrind")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    for fmu in ["VehiclePlant", "VelocityFrictionObserver"] {
        let row = report.lines().find(|l| l.starts_with(&format!("| 5.4 | {fmu} |")));
        match (has_valgrind, row) {
            (true, Some(row)) => {
                let per_step: f64 = row.split('|').nth(4).unwrap().trim().parse().expect("a count");
                // a step of either model costs thousands of instructions, not tens or millions
                assert!((1_000.0..1_000_000.0).contains(&per_step), "{row}");
            }
            (true, None) => panic!("valgrind is installed but {fmu} was not counted:\n{report}"),
            (false, _) => assert!(report.contains("not counted"), "{report}"),
        }
    }
}

#[test]
fn latency_refuses_zero_steps() {
    let out = bench(&["latency", "--steps", "0", "--no-instructions"]);
    assert_input_error(&out, &["--steps must be at least 1"]);
}
