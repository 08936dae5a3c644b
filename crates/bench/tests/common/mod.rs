//! Paths of the packaged system and the scenario files, shared by the bench's tests.
#![allow(dead_code)]

use bench::ssp::Ssp;
use std::path::PathBuf;

pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn ssp_path() -> PathBuf {
    let path = workspace().join("fmu/ObserverBench.ssp");
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmu` first",
        path.display()
    );
    path
}

pub fn ssp() -> Ssp {
    Ssp::open(&ssp_path()).expect("the packaged SSP opens")
}

pub fn scenario_dir() -> PathBuf {
    workspace().join("scenarios")
}

pub fn scenarios() -> Vec<scenario::Scenario> {
    scenario::Scenario::load_dir(&scenario_dir()).expect("every scenario file parses")
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bench-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}
