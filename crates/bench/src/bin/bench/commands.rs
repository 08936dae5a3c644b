//! What each command does: build the runs, hand them to the library, write and print.

use crate::{Common, Failure};
use bench::runner::{Run, run};
use bench::ssp::Ssp;
use bench::variant::{Binding, Mode, Options, Variant};
use scenario::Scenario;
use std::path::PathBuf;

fn parse_set(text: &str) -> Result<Binding, String> {
    let (key, value) = text
        .split_once('=')
        .ok_or(format!("--set {text}: expected COMPONENT.VAR=VALUE"))?;
    let (component, variable) = key
        .split_once('.')
        .ok_or(format!("--set {text}: expected COMPONENT.VAR=VALUE"))?;
    let value = match value.trim() {
        "true" => bench::ssp::Value::Boolean(true),
        "false" => bench::ssp::Value::Boolean(false),
        v => match v.parse::<i64>() {
            Ok(i) if !v.contains('.') => bench::ssp::Value::Integer(i),
            _ => bench::ssp::Value::Real(
                v.parse()
                    .map_err(|_| format!("--set {text}: \"{v}\" is not a number"))?,
            ),
        },
    };
    Ok((component.into(), variable.into(), value))
}

fn input_error(message: String) -> Failure {
    Failure { code: 2, message }
}

fn run_error(message: String) -> Failure {
    Failure { code: 1, message }
}

fn options(common: &Common) -> Result<Options, Failure> {
    let mut parameters = Vec::new();
    for path in &common.parameter_files {
        parameters.extend(scenario::ParameterFile::load(path).map_err(input_error)?.parameters);
    }
    for text in &common.set {
        parameters.push(parse_set(text).map_err(input_error)?);
    }
    let mut replace = std::collections::BTreeMap::new();
    for text in &common.replace {
        let (component, path) = text
            .split_once('=')
            .ok_or(input_error(format!("--replace {text}: expected COMPONENT=FMU")))?;
        replace.insert(component.to_string(), PathBuf::from(path));
    }
    Ok(Options {
        step_s: common.step,
        duration_s: common.duration,
        parameters,
        replace,
    })
}

fn open_ssp(common: &Common) -> Result<Ssp, Failure> {
    Ssp::open(&common.ssp()).map_err(input_error)
}

fn classify(failure: bench::master::Failure) -> Failure {
    match failure {
        bench::master::Failure::Setup(message) => input_error(message),
        bench::master::Failure::Run(message) => run_error(message),
    }
}

pub fn run_scenarios(
    common: &Common,
    names: &[String],
    modes: &[Mode],
    mu_init: Option<f64>,
    mirror: bool,
    metrics_file: Option<&std::path::Path>,
) -> Result<(), Failure> {
    let scenarios = names
        .iter()
        .map(|n| Scenario::find(&common.scenario_dir, n))
        .collect::<Result<Vec<_>, _>>()
        .map_err(input_error)?;
    let ssp = open_ssp(common)?;
    let options = options(common)?;
    let mut runs: Vec<Run> = Vec::new();
    for scenario in &scenarios {
        for &mode in modes {
            let variant = Variant {
                mode,
                mu_init,
                mirrored: mirror,
                scale: None,
                car: None,
            };
            let run = run(&ssp, scenario, &variant, &options).map_err(classify)?;
            for path in run.write(&common.out, !common.no_plot).map_err(run_error)? {
                println!("wrote {}", path.display());
            }
            runs.push(run);
        }
    }
    if let Some(path) = metrics_file {
        let entries: Vec<_> = runs
            .iter()
            .map(|run| {
                serde_json::json!({
                    "scenario": run.scenario.id,
                    "variant": run.variant.label(),
                    "metrics": run.metrics,
                })
            })
            .collect();
        let text = serde_json::to_string_pretty(&entries).map_err(|e| run_error(format!("metrics as JSON: {e}")))?;
        write_text(path, &text)?;
        println!("wrote {}", path.display());
    }
    println!();
    println!("{}", bench::report::runs_table(&runs.iter().collect::<Vec<_>>()));
    for scenario in &scenarios {
        if let Some(paper) = &scenario.paper {
            println!("{}: the paper reports {}", scenario.id, paper.result);
        }
    }
    for run in &runs {
        for check in bench::floors::check(run).iter().filter(|c| !c.passed) {
            println!(
                "{} [{}] misses a floor: {} (measured {:.3})",
                run.scenario.id,
                run.variant.label(),
                check.floor.description(),
                check.measured
            );
        }
    }
    Ok(())
}

fn progress(done: usize, total: usize, run: &Run) {
    eprintln!(
        "[{done:>3}/{total}] {:<10} {:<28} {:>6.2} s wall",
        run.scenario.id,
        run.variant.label(),
        run.timing.total.as_secs_f64()
    );
}

fn write_text(path: &std::path::Path, text: &str) -> Result<(), Failure> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| run_error(format!("cannot create {}: {e}", dir.display())))?;
    }
    std::fs::write(path, text).map_err(|e| run_error(format!("cannot write {}: {e}", path.display())))?;
    println!("wrote {}", path.display());
    Ok(())
}

fn sweep(
    common: &Common,
    jobs: Option<usize>,
    make: fn(&[Scenario]) -> Vec<bench::sweep::Job>,
    keep: bool,
) -> Result<Vec<Run>, Failure> {
    let scenarios = Scenario::load_dir(&common.scenario_dir).map_err(input_error)?;
    let ssp = open_ssp(common)?;
    let options = options(common)?;
    let threads = jobs.unwrap_or_else(bench::sweep::default_threads);
    let jobs = make(&scenarios);
    eprintln!("{} runs on {threads} threads", jobs.len());
    let runs = bench::sweep::run_jobs(&ssp, &jobs, &options, threads, &|_| keep, &progress).map_err(classify)?;
    if keep {
        for run in &runs {
            run.write(&common.out, !common.no_plot).map_err(run_error)?;
        }
    }
    Ok(runs)
}

fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        "bench".into()
    } else {
        format!("bench {}", args.join(" "))
    }
}

pub fn all(common: &Common, jobs: Option<usize>) -> Result<(), Failure> {
    let runs = sweep(common, jobs, bench::sweep::summary_jobs, true)?;
    let text = bench::report::summary_markdown(&runs, &command_line());
    println!("\n{}", bench::report::summary_table(&runs));
    write_text(&common.out.join("summary.md"), &text)
}

pub fn digests(common: &Common, jobs: Option<usize>) -> Result<(), Failure> {
    let scenarios = Scenario::load_dir(&common.scenario_dir).map_err(input_error)?;
    let ssp = open_ssp(common)?;
    let options = options(common)?;
    let threads = jobs.unwrap_or_else(bench::sweep::default_threads);
    let jobs = bench::sweep::summary_jobs(&scenarios);
    // the recordings are dropped after each run: their digests are taken on the way
    let lines = std::sync::Mutex::new(Vec::new());
    let keep_line = |done: usize, total: usize, run: &Run| {
        progress(done, total, run);
        if let Ok(mut lines) = lines.lock() {
            lines.push(bench::digest::line(run));
        }
    };
    bench::sweep::run_jobs(&ssp, &jobs, &options, threads, &|_| false, &keep_line).map_err(classify)?;
    let mut lines = lines
        .into_inner()
        .map_err(|_| run_error("a worker thread panicked".into()))?;
    lines.sort();
    println!("{}", lines.join("\n"));
    Ok(())
}

pub fn floors(
    common: &Common,
    jobs: Option<usize>,
    list_path: &std::path::Path,
    rewrite: bool,
    check: bool,
) -> Result<(), Failure> {
    let runs = sweep(common, jobs, bench::sweep::floor_jobs, false)?;
    let checks: Vec<(usize, Vec<bench::floors::Check>)> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| (i, bench::floors::check(r)))
        .collect();
    let judged: Vec<bench::shortfalls::Judged> = checks
        .iter()
        .flat_map(|(i, cs)| {
            cs.iter().map(|c| bench::shortfalls::Judged {
                scenario: &runs[*i].scenario.id,
                variant: runs[*i].variant.label(),
                check: c,
            })
        })
        .collect();
    let list = if list_path.exists() {
        bench::shortfalls::List::load(list_path).map_err(input_error)?
    } else {
        bench::shortfalls::List::default()
    };
    let findings = list.compare(&judged);
    write_text(
        &common.out.join("floors.md"),
        &bench::report::floors_markdown(&runs, &findings, &command_line()),
    )?;
    let missed = judged.iter().filter(|j| !j.check.passed).count();
    println!(
        "{} floor checks, {missed} missed, {} listed as known shortfalls",
        judged.len(),
        list.shortfalls.len()
    );
    for finding in &findings {
        println!("{finding}");
    }
    if rewrite {
        let text = bench::shortfalls::List::from_measurements(&judged, &list)
            .to_toml()
            .map_err(run_error)?;
        let header = "# Floors that the current observer misses (written by `bench floors --write-shortfalls`).\n\
                      # crates/bench/tests/floors.rs fails if a miss is added, grows or disappears: update this\n\
                      # list deliberately, with a reason for every entry.\n\n";
        write_text(list_path, &format!("{header}{text}"))?;
    }
    if check && !findings.is_empty() {
        return Err(Failure {
            code: 3,
            message: format!("{} difference(s) from {}", findings.len(), list_path.display()),
        });
    }
    Ok(())
}

pub fn robustness(common: &Common, jobs: Option<usize>) -> Result<(), Failure> {
    let runs = sweep(common, jobs, bench::sweep::robustness_jobs, false)?;
    let mut text = format!(
        "# Robustness runs\n\nProduced by `{}`: every turn in both modes, mu_init 0.5 and 1.0, left and right, \
         and the observer's Cy, m, Iz and tire-curve shape (mfShape, mfCurvature) off by ±20 % against the plant's.\n\n",
        command_line()
    );
    text += &bench::report::runs_table(&runs.iter().collect::<Vec<_>>());
    write_text(&common.out.join("robustness.md"), &text)
}

/// Which cars and scenarios a dispersion campaign runs.
pub struct DispersionSelection<'a> {
    pub cars: usize,
    pub seed: u64,
    /// Empty: every car of the draw.
    pub only_cars: &'a [usize],
    /// Empty: every scenario of the directory.
    pub scenarios: &'a [String],
    /// Which side the draw goes to.
    pub drawn: bench::dispersion::Drawn,
}

pub fn dispersion(
    common: &Common,
    jobs: Option<usize>,
    selection: &DispersionSelection,
    check: Option<&std::path::Path>,
) -> Result<(), Failure> {
    let DispersionSelection { cars, seed, .. } = *selection;
    use bench::dispersion::{
        CarRun, band_width_by_use, car_jobs, compare_with_known, draw_cars, misses, parse_known_misses, runs_csv,
        summarize,
    };
    if cars == 0 {
        return Err(input_error("--cars must be at least 1".into()));
    }
    if let Some(&index) = selection.only_cars.iter().find(|&&i| i >= cars) {
        return Err(input_error(format!(
            "--car {index} is not among the {cars} cars drawn (indices 0 to {}): raise --cars",
            cars - 1
        )));
    }
    let mut scenarios = Scenario::load_dir(&common.scenario_dir).map_err(input_error)?;
    if !selection.scenarios.is_empty() {
        scenarios = selection
            .scenarios
            .iter()
            .map(|name| Scenario::find(&common.scenario_dir, name))
            .collect::<Result<_, _>>()
            .map_err(input_error)?;
    }
    let ssp = open_ssp(common)?;
    let mut options = options(common)?;
    let files = common
        .parameter_files
        .iter()
        .map(|path| scenario::ParameterFile::load(path))
        .collect::<Result<Vec<_>, _>>()
        .map_err(input_error)?;
    let extra = bench::dispersion::ExtraSpread::from_files(&files).map_err(input_error)?;
    // a drawn parameter is the car's: the file's value is only the centre of its draw
    options
        .parameters
        .retain(|(c, n, _)| !(c == bench::dispersion::PLANT && extra.iter().any(|e| e.plant == *n)));
    let mut drawn = draw_cars(&ssp.system, cars, seed, &extra).map_err(input_error)?;
    if !selection.only_cars.is_empty() {
        drawn.retain(|car| selection.only_cars.contains(&car.index));
    }
    let cars = drawn.len();
    let mut work = Vec::new();
    let mut owner = Vec::new();
    for (k, car) in drawn.iter().enumerate() {
        for job in car_jobs(&scenarios, car, selection.drawn) {
            work.push(job);
            owner.push(k);
        }
    }
    let threads = jobs.unwrap_or_else(bench::sweep::default_threads);
    let bar = indicatif::ProgressBar::new(work.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, {eta} left")
            .map_err(|e| run_error(e.to_string()))?,
    );
    eprintln!(
        "{cars} cars x {} runs each on {threads} threads (seed {seed})",
        work.len() / cars
    );
    let results = bench::sweep::run_jobs_each(&ssp, &work, &options, threads, &|_| false, &|_, _, _| bar.inc(1))
        .map_err(classify)?;
    bar.finish_and_clear();
    // A run that fails is reported, not a lost campaign; one whose car spins before the
    // scenario's onset has nothing to evaluate and is counted apart.
    let mut failed = Vec::new();
    let mut runs = Vec::new();
    for (k, result) in results.into_iter().enumerate() {
        match result {
            Ok(run) => runs.push((run, owner[k])),
            Err(e) => failed.push(format!(
                "car {} {} [{}]: {}",
                drawn[owner[k]].index,
                work[k].0.id,
                work[k].1.label(),
                e.message()
            )),
        }
    }
    let car_runs: Vec<CarRun> = runs.iter().map(|(run, k)| CarRun { car: &drawn[*k], run }).collect();
    let summaries = summarize(&car_runs);
    let by_use = band_width_by_use(&car_runs);
    let out = common.out.join("dispersion");
    let mut text =
        bench::report::dispersion_markdown(&summaries, &by_use, cars, seed, selection.drawn, &command_line());
    if !failed.is_empty() {
        text += &format!("\n{} run(s) not evaluated:\n\n", failed.len());
        for f in &failed {
            text += &format!("- {f}\n");
        }
    }
    write_text(&out.join("summary.md"), &text)?;
    write_text(&out.join("runs.csv"), &runs_csv(&car_runs))?;
    if !common.no_plot {
        let points: Vec<(f64, f64, bool)> = car_runs
            .iter()
            .map(|r| {
                let m = &r.run.metrics;
                (m.peak_friction_use, m.band_coverage_settled, r.car.max_sigmas() <= 2.0)
            })
            .collect();
        let path = out.join("coverage-vs-use.png");
        bench::plot::write_coverage_png(&points, &format!("Band coverage of {cars} dispersed cars"), &path)
            .map_err(run_error)?;
        println!("wrote {}", path.display());
    }
    println!("\n{text}");
    let missed: Vec<_> = summaries.iter().flat_map(misses).collect();
    for miss in &missed {
        println!("floor missed: {}", miss.sentence);
    }
    if let Some(list) = check {
        let text = std::fs::read_to_string(list)
            .map_err(|e| input_error(format!("cannot read the known-miss list {}: {e}", list.display())))?;
        let findings = compare_with_known(&missed, &parse_known_misses(&text));
        for finding in &findings {
            println!("{finding}");
        }
        if !findings.is_empty() {
            return Err(Failure {
                code: 3,
                message: format!("{} difference(s) from {}", findings.len(), list.display()),
            });
        }
    }
    Ok(())
}

pub fn benchmark(common: &Common, repeat: usize) -> Result<(), Failure> {
    let scenario = Scenario::find(&common.scenario_dir, "5.4").map_err(input_error)?;
    let ssp = open_ssp(common)?;
    let mut options = options(common)?;
    options.duration_s = Some(common.duration.unwrap_or(20.0));
    let variant = Variant::new(Mode::Extended);
    let mut timings = Vec::new();
    for i in 0..repeat.max(1) {
        let run = run(&ssp, &scenario, &variant, &options).map_err(classify)?;
        eprintln!("run {}: {:.3} s", i + 1, run.timing.total.as_secs_f64());
        timings.push(run.timing);
    }
    timings.sort_by_key(|t| t.total);
    let median = &timings[timings.len() / 2];
    let duration = options.duration_s.unwrap_or(20.0);
    let steps = (duration / options.step_s).round();
    println!(
        "benchmark: 5.4 J-turn, {duration} s simulated at {} ms communication step ({steps} steps), extended mode, {} runs",
        options.step_s * 1e3,
        timings.len()
    );
    println!(
        "wall time: median {:.3} s, fastest {:.3} s ({:.0}x real time, {:.1} us per step)",
        median.total.as_secs_f64(),
        timings[0].total.as_secs_f64(),
        duration / median.total.as_secs_f64(),
        median.total.as_secs_f64() / steps * 1e6
    );
    let total = median.total.as_secs_f64();
    for component in &median.components {
        let (name, busy) = (&component.name, component.busy);
        println!(
            "  inside {name:<10} {:>7.3} s  {:>5.1} %  (doStep, get/set)",
            busy.as_secs_f64(),
            busy.as_secs_f64() / total * 100.0
        );
    }
    let setup = median.setup.as_secs_f64();
    let share = |x: f64| x / total * 100.0;
    println!(
        "  setup             {setup:>7.3} s  {:>5.1} %  (unpacking, loading, instantiating, initializing)",
        share(setup)
    );
    let master = median.master().as_secs_f64();
    println!(
        "  master loop       {master:>7.3} s  {:>5.1} %  (signals, exchange bookkeeping, recording)",
        share(master)
    );
    Ok(())
}

pub fn latency(common: &Common, scenarios: &[String], steps: usize, instructions: bool) -> Result<(), Failure> {
    if steps == 0 {
        return Err(input_error("--steps must be at least 1".into()));
    }
    let ssp = open_ssp(common)?;
    let options = options(common)?;
    let mut results = Vec::new();
    let mut counted = String::new();
    std::fs::create_dir_all(&common.out).map_err(|e| run_error(format!("{}: {e}", common.out.display())))?;
    for name in scenarios {
        let scenario = Scenario::find(&common.scenario_dir, name).map_err(input_error)?;
        eprintln!(
            "latency: {} ({}), {steps} steps per component",
            scenario.id, scenario.title
        );
        results.extend(bench::latency::measure(&ssp, &scenario, &options, steps).map_err(classify)?);
        if instructions {
            counted.push_str(&instruction_rows(common, &scenario, &options));
        }
    }
    let table = bench::latency::table(&results);
    let instructions_table = if instructions {
        format!(
            "\n\nInstructions per step inside each FMU's doStep, get and set calls (callgrind: a run to \
             the scenario's end less one to 10 steps after its onset, per step between them; the profiles \
             are in {}):\n\n| scenario | FMU | steps | instructions / step |\n|---|---|---|---|\n{counted}",
            common.out.join("callgrind").display()
        )
    } else {
        String::new()
    };
    let command: Vec<String> = std::env::args().skip(1).collect();
    let report = format!(
        "# Step latency\n\nProduced by `bench {}` at a {} ms communication step: per component and \
         communication step, the wall time of reading its outputs, setting its inputs and fmi2DoStep \
         through the C ABI, each run from a fresh instance.\n\n{table}{instructions_table}",
        command.join(" "),
        options.step_s * 1e3
    );
    let path = common.out.join("latency.md");
    std::fs::write(&path, &report).map_err(|e| run_error(format!("{}: {e}", path.display())))?;
    println!("{table}{instructions_table}");
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Table rows of the FMUs' instructions per step in `scenario` under callgrind, or a row
/// saying why there are none. Two runs, to the scenario's end and to just after its onset:
/// their difference per step leaves out what every run pays once (unpacking, parsing,
/// instantiating, initializing and the gets of initialization mode).
fn instruction_rows(common: &Common, scenario: &Scenario, options: &Options) -> String {
    let h = options.step_s;
    let full_s = options.duration_s.unwrap_or(scenario.duration_s);
    let short_s = ((scenario.onset_s / h).round() + 10.0) * h;
    let steps = ((full_s - short_s) / h).round();
    let dir = common.out.join("callgrind");
    let profile = |duration_s: f64, tag: &str| -> Result<Vec<bench::instructions::FmuInstructions>, String> {
        let mut args: Vec<String> = vec![
            "latency".into(),
            "--steps".into(),
            "1".into(),
            "--no-instructions".into(),
            "--scenarios".into(),
            scenario.file.display().to_string(),
            "--out".into(),
            dir.display().to_string(),
            "--ssp".into(),
            common.ssp().display().to_string(),
            "--step".into(),
            h.to_string(),
            "--duration".into(),
            duration_s.to_string(),
        ];
        for file in &common.parameter_files {
            args.extend(["--parameters".into(), file.display().to_string()]);
        }
        for set in &common.set {
            args.extend(["--set".into(), set.clone()]);
        }
        for replace in &common.replace {
            args.extend(["--replace".into(), replace.clone()]);
        }
        let file = dir.join(format!("{}-{tag}.out", bench::runner::slug(&scenario.id)));
        bench::instructions::count(&args, &file)
    };
    eprintln!(
        "latency: {} twice under callgrind for the instruction counts",
        scenario.id
    );
    let counts = if steps >= 1.0 {
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("{}: {e}", dir.display()))
            .and_then(|()| Ok((profile(full_s, "full")?, profile(short_s, "onset")?)))
    } else {
        Err(format!(
            "the run ends within 10 steps of the onset at {} s",
            scenario.onset_s
        ))
    };
    match counts {
        Ok((full, short)) => full
            .iter()
            .map(|f| {
                let base = short
                    .iter()
                    .find(|s| s.model_identifier == f.model_identifier)
                    .map_or(0, |s| s.instructions);
                format!(
                    "| {} | {} | {steps} | {:.0} |\n",
                    scenario.id,
                    f.model_identifier,
                    f.instructions.saturating_sub(base) as f64 / steps
                )
            })
            .collect(),
        Err(why) => format!("| {} | — | — | not counted: {why} |\n", scenario.id),
    }
}

pub fn list(common: &Common) -> Result<(), Failure> {
    for s in Scenario::load_dir(&common.scenario_dir).map_err(input_error)? {
        println!(
            "{:<10} {:<28} {}",
            s.id,
            s.file.file_name().and_then(|f| f.to_str()).unwrap_or(""),
            s.title
        );
    }
    Ok(())
}

/// One run of a batch (`bench batch`): the campaign runner's request.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchRun {
    id: u64,
    scenario: String,
    #[serde(default = "default_mode")]
    mode: String,
    #[serde(default)]
    mu_init: Option<f64>,
    #[serde(default)]
    mirror: bool,
    /// "Component.variable" -> value, applied after the scenario's and the command line's
    #[serde(default)]
    set: std::collections::BTreeMap<String, serde_json::Value>,
}

fn default_mode() -> String {
    "extended".into()
}

impl BatchRun {
    fn variant(&self) -> Result<Variant, String> {
        let mode = match self.mode.as_str() {
            "extended" => Mode::Extended,
            "paper" => Mode::Paper,
            other => return Err(format!("mode \"{other}\": expected \"extended\" or \"paper\"")),
        };
        Ok(Variant {
            mode,
            mu_init: self.mu_init,
            mirrored: self.mirror,
            scale: None,
            car: None,
        })
    }

    fn bindings(&self) -> Result<Vec<Binding>, String> {
        self.set
            .iter()
            .map(|(key, value)| {
                let (component, variable) = key
                    .split_once('.')
                    .ok_or(format!("set \"{key}\": expected \"Component.variable\""))?;
                let value = match value {
                    serde_json::Value::Bool(b) => bench::ssp::Value::Boolean(*b),
                    serde_json::Value::Number(n) if n.is_i64() => bench::ssp::Value::Integer(n.as_i64().unwrap_or(0)),
                    serde_json::Value::Number(n) => bench::ssp::Value::Real(n.as_f64().unwrap_or(f64::NAN)),
                    serde_json::Value::String(text) => bench::ssp::Value::String(text.clone()),
                    other => return Err(format!("set \"{key}\": {other} is not a number, boolean or string")),
                };
                Ok((component.to_string(), variable.to_string(), value))
            })
            .collect()
    }
}

/// Runs one request; the error is the sentence the row carries.
fn batch_run(common: &Common, ssp: &Ssp, base: &Options, line: &str) -> (Option<u64>, Result<Run, String>) {
    let request: BatchRun = match serde_json::from_str(line) {
        Ok(request) => request,
        Err(e) => return (None, Err(format!("not a run request ({e}): {line}"))),
    };
    let result = (|| {
        let scenario = Scenario::find(&common.scenario_dir, &request.scenario)?;
        let variant = request.variant()?;
        let mut options = Options {
            step_s: base.step_s,
            duration_s: base.duration_s,
            parameters: base.parameters.clone(),
            replace: base.replace.clone(),
        };
        options.parameters.extend(request.bindings()?);
        let run = run(ssp, &scenario, &variant, &options).map_err(|e| match e {
            bench::master::Failure::Setup(m) | bench::master::Failure::Run(m) => m,
        })?;
        Ok(run)
    })();
    (Some(request.id), result)
}

/// A run whose estimates went non-finite has NaN errors: the row must say so.
fn metrics_finite(m: &bench::metrics::Metrics) -> bool {
    [
        m.rmse_vx,
        m.rmse_vy,
        m.final_mu_error,
        m.band_coverage,
        m.mean_band_width,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// `bench batch`: one JSON line per request, written and flushed as each run ends, so that
/// a runner that has to stop a batch keeps what finished. A run that fails is a line with
/// its error, not the end of the batch; an unreadable line is an error line without id.
pub fn batch(common: &Common) -> Result<(), Failure> {
    use std::io::{BufRead, Write};
    let ssp = open_ssp(common)?;
    let base = options(common)?;
    let stdout = std::io::stdout();
    for line in std::io::stdin().lock().lines() {
        let line = line.map_err(|e| input_error(format!("cannot read the requests: {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        let started = std::time::Instant::now();
        let (id, result) = batch_run(common, &ssp, &base, &line);
        let wall_s = started.elapsed().as_secs_f64();
        let reply = match result {
            Ok(run) if metrics_finite(&run.metrics) => {
                serde_json::json!({"id": id, "scenario": run.scenario.id, "metrics": run.metrics, "wall_s": wall_s})
            }
            Ok(_) => serde_json::json!({"id": id, "error": "the run's metrics are not finite", "wall_s": wall_s}),
            Err(error) => serde_json::json!({"id": id, "error": error, "wall_s": wall_s}),
        };
        let mut out = stdout.lock();
        writeln!(out, "{reply}")
            .and_then(|()| out.flush())
            .map_err(|e| run_error(format!("cannot write the results: {e}")))?;
    }
    Ok(())
}
