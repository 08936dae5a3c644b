//! Instructions per communication step of each FMU, counted by valgrind's callgrind: the
//! machine-independent figure beside the noisy wall times of `latency` (a shared 2-core
//! machine moves a median by 10-30 %, an instruction count by well under 1 %).
//!
//! The bench runs itself under callgrind for one run of the same scenario; the inclusive
//! cost of the per-step FMI calls (doStep, get, set) in the shared object of an FMU,
//! divided by its steps, is its cost per step. Initialization's few set calls are in
//! that sum too: a few hundred instructions over 20 000 steps.

use std::path::Path;
use std::process::Command;

/// The FMI functions a master calls every communication step.
const PER_STEP_FUNCTIONS: [&str; 7] = [
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2SetReal",
    "fmi2GetBoolean",
    "fmi2SetBoolean",
    "fmi2GetInteger",
    "fmi2SetInteger",
];

/// Instructions inside one FMU's per-step functions over a whole callgrind run.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuInstructions {
    /// the shared object's file stem: the FMU's model identifier
    pub model_identifier: String,
    pub instructions: u64,
}

/// Inclusive instruction counts of the per-step FMI functions per shared object, read from
/// callgrind's profile format (valgrind docs, "Callgrind Format Specification"). Every FMU
/// exports the same names, so they are told apart by their object, which
/// `callgrind_annotate` does not do (it merges functions of one name whose file is
/// unknown). A function's inclusive cost is its own cost lines plus the cost line after
/// each of its `calls=` lines; names are compressed to "(id) name" on first use.
pub fn parse_profile(text: &str) -> Vec<FmuInstructions> {
    use std::collections::HashMap;
    let mut objects: HashMap<String, String> = HashMap::new();
    let mut functions: HashMap<String, String> = HashMap::new();
    // "(12) name" defines id 12; "(12)" refers to it; no parenthesis: the name itself
    let resolve = |table: &mut HashMap<String, String>, spec: &str| -> String {
        let spec = spec.trim();
        match spec.strip_prefix('(').and_then(|r| r.split_once(')')) {
            Some((id, name)) if !name.trim().is_empty() => {
                table.insert(id.to_string(), name.trim().to_string());
                name.trim().to_string()
            }
            Some((id, _)) => table.get(id).cloned().unwrap_or_default(),
            None => spec.to_string(),
        }
    };
    let mut object = String::new();
    let mut current: Option<(String, String)> = None;
    let mut inclusive: HashMap<(String, String), u64> = HashMap::new();
    for line in text.lines() {
        if let Some(spec) = line.strip_prefix("ob=") {
            object = resolve(&mut objects, spec);
        } else if let Some(spec) = line.strip_prefix("cob=") {
            resolve(&mut objects, spec);
        } else if let Some(spec) = line.strip_prefix("fn=") {
            current = Some((object.clone(), resolve(&mut functions, spec)));
        } else if let Some(spec) = line.strip_prefix("cfn=") {
            resolve(&mut functions, spec);
        } else if line.starts_with(|c: char| c.is_ascii_digit() || matches!(c, '+' | '-' | '*')) {
            // "<position> <Ir> ...": the first event is Ir. A cost line is the function's
            // own cost, or after a `calls=` line the call's inclusive cost: both count.
            let ir = line
                .split_whitespace()
                .nth(1)
                .and_then(|v| v.parse::<u64>().ok())
                .unwrap_or(0);
            if let Some(key) = &current {
                *inclusive.entry(key.clone()).or_default() += ir;
            }
        }
    }
    let mut out: Vec<FmuInstructions> = Vec::new();
    for ((object, function), instructions) in inclusive {
        if !PER_STEP_FUNCTIONS.contains(&function.as_str()) {
            continue;
        }
        let Some(stem) = Path::new(&object).file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let stem = stem.strip_prefix("lib").unwrap_or(stem).to_string();
        match out.iter_mut().find(|f| f.model_identifier == stem) {
            Some(f) => f.instructions += instructions,
            None => out.push(FmuInstructions {
                model_identifier: stem,
                instructions,
            }),
        }
    }
    out.sort_by(|a, b| a.model_identifier.cmp(&b.model_identifier));
    out
}

/// Runs `bench_args` of the current executable under callgrind, keeps the profile in
/// `out_file` and returns the per-step functions' instructions per FMU, or a sentence
/// saying why not (no valgrind, ...).
pub fn count(bench_args: &[String], out_file: &Path) -> Result<Vec<FmuInstructions>, String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the bench executable: {e}"))?;
    let status = Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", out_file.display()))
        .arg(&exe)
        .args(bench_args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map_err(|e| format!("valgrind could not be started ({e}); on Debian: apt-get install valgrind"))?;
    if !status.success() {
        return Err(format!("the run under callgrind failed ({status})"));
    }
    let text = std::fs::read_to_string(out_file).map_err(|e| format!("{}: {e}", out_file.display()))?;
    let counts = parse_profile(&text);
    if counts.is_empty() {
        return Err("callgrind's profile names no FMI step function".into());
    }
    Ok(counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_inclusive_costs_per_object_with_compressed_names() {
        // two objects exporting the same fmi2DoStep; the observer's calls into its model
        let text = "\
events: Ir
ob=(1) /tmp/a/binaries/linux64/VelocityFrictionObserver.so
fl=(1) ???
fn=(1) fmi2DoStep
0 100
cfn=(2) model_step
calls=1 0
0 900
fn=(3) fmi2GetReal
0 40
fn=(4) fmi2Instantiate
0 5000
ob=(2) /tmp/b/binaries/linux64/VehiclePlant.so
fn=(5) fmi2DoStep
+2 2000
-1 7
ob=(1)
fn=(1)
0 3
totals: 8050
";
        let counts = parse_profile(text);
        assert_eq!(
            counts,
            vec![
                FmuInstructions {
                    model_identifier: "VehiclePlant".into(),
                    instructions: 2007
                },
                FmuInstructions {
                    model_identifier: "VelocityFrictionObserver".into(),
                    instructions: 1043
                },
            ]
        );
    }
}
