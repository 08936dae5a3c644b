"""The bench's system from Python: fmpy reads and simulates fmu/ObserverBench.ssp, and an
independent Python master built on fmpy's FMU2Slave reproduces the Rust master's runs.

Why a second master: fmpy 0.3.32's simulate_ssp runs the archive, but with other rules
than ours (checked below): it ignores the SSD's ParameterBindings, starts every connector
at 0 (the plant sees mu_road = 0 and the observer all-zero sensors in the first step),
applies the system inputs one step late, and accumulates time by repeated addition. Those
are legitimate master choices, not bugs, but they cannot agree with the Rust run to 1e-9.
The master below follows the Rust master's documented rules (crates/bench/src/master):
SSD bindings, then scenario parameters, then the variant's; inputs set in initialization
mode; Jacobi exchange at t_k = k h; every output recorded at t_k before stepping.
"""

import csv
import math
import pathlib
import shutil
import subprocess
import tomllib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

ROOT = pathlib.Path(__file__).resolve().parents[2]
SSP = ROOT / "fmu" / "ObserverBench.ssp"
BENCH = ROOT / "target" / "release" / "bench"
SCENARIOS = ROOT / "scenarios"

# crates/bench/src/scenario.rs UNITS: the same factors, so conversions give the same bits.
UNITS = {"1": 1.0, "rad": 1.0, "deg": math.pi / 180.0, "m/s": 1.0, "km/h": 1.0 / 3.6, "%": 0.01, "N.m": 1.0, "s": 1.0}
MODES = {"paper": 1, "extended": 2}


@pytest.fixture(scope="module")
def ssp():
    if not SSP.exists():
        pytest.fail(f"{SSP} is missing: run `cargo xtask fmu` first")
    return SSP


@pytest.fixture(scope="module")
def bench_binary():
    if not BENCH.exists():
        pytest.fail(f"{BENCH} is missing: run `cargo build -p bench --release` (cargo xtask test does)")
    return BENCH


def signal(spec, sign=1.0):
    """The scenario input as a function of time (crates/bench/src/signal.rs, same arithmetic)."""
    factor = UNITS[spec.get("unit", "1")]
    if "value" in spec:
        v = spec["value"] * factor * sign
        return lambda t: v
    if "points" in spec:
        pts = [(float(t), float(v) * factor * sign) for t, v in spec["points"]]

        def points(t):
            if t <= pts[0][0]:
                return pts[0][1]
            for (t0, v0), (t1, v1) in zip(pts, pts[1:]):
                if t <= t1:
                    return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
            return pts[-1][1]

        return points
    s = spec["sine"]
    offset = s.get("offset", 0.0) * factor * sign
    amplitude = s["amplitude"] * factor * sign
    f, start, cycles = s["frequency"], s["start"], s["cycles"]
    end = start + cycles / f
    return lambda t: offset if t < start or t > end else offset + amplitude * math.sin(2.0 * math.pi * f * (t - start))


def scenario_parameters(scenario):
    out = []
    for key, value in scenario.get("parameters", {}).items():
        component, name = key.split(".", 1)
        if isinstance(value, dict):
            value = value["value"] * UNITS[value["unit"]]
        out.append((component, name, value))
    return out


class Member:
    """One FMU of the system, with its connectors resolved to value references."""

    def __init__(self, component, unzipdir, stop):
        fmu_path = unzipdir / component.source
        self.name = component.name
        self.md = read_model_description(str(fmu_path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.dir = extract(str(fmu_path))
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=component.name,
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        self.outputs = [c.name for c in component.connectors if c.kind == "output"]
        self.inputs = {}  # input name -> bus key

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            raise ValueError(f"{self.name}.{name}: unsupported type {v.type}")

    def read(self, bus):
        for name in self.outputs:
            v = self.vars[name]
            if v.type == "Real":
                value = self.fmu.getReal([v.valueReference])[0]
            elif v.type in ("Integer", "Enumeration"):
                value = float(self.fmu.getInteger([v.valueReference])[0])
            else:
                value = 1.0 if self.fmu.getBoolean([v.valueReference])[0] else 0.0
            bus[f"{self.name}.{name}"] = value

    def write(self, bus):
        for name, key in self.inputs.items():
            self.set(name, bus[key])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def python_master(ssp_path, scenario_file, mode, duration, step=1e-3, mu_init=None, mirror=False):
    """Runs the scenario like `bench run` does; returns {column: np.array} with the Rust names."""
    scenario = tomllib.loads(scenario_file.read_text())
    ssd = read_ssd(str(ssp_path))  # validates against the SSP 1.0 schema
    unzipdir = pathlib.Path(extract(str(ssp_path)))
    system = ssd.system
    signals = {}
    for name, spec in scenario["inputs"].items():
        signals[name] = signal(spec, -1.0 if mirror and name == "steeringWheelAngle" else 1.0)
    members = [Member(c, unzipdir, duration) for c in system.elements]
    by_name = {m.name: m for m in members}
    for c in system.connections:
        # A system input the scenario does not play leaves the FMU's start value alone.
        if c.startElement is None and c.startConnector not in signals:
            continue
        key = c.startConnector if c.startElement is None else f"{c.startElement}.{c.startConnector}"
        by_name[c.endElement].inputs[c.endConnector] = key
    overrides = scenario_parameters(scenario) + [("Observer", "observerMode", MODES[mode])]
    if mu_init is not None:
        overrides.append(("Observer", "mu_init", mu_init))
    for element, member in zip(system.elements, members):
        for binding in element.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    value = float(p.value) if p.type == "Real" else int(p.value)
                    member.set(p.name, value)
        for component, name, value in overrides:
            if component == member.name:
                member.set(name, value)
        member.fmu.enterInitializationMode()

    system_inputs = [c.name for c in system.connectors if c.kind == "input"]
    # An unplayed system input records the start value of the first FMU input it drives.
    bus = {name: 0.0 for name in system_inputs}
    for c in reversed(system.connections):
        if c.startElement is None and c.startConnector in bus:
            start = by_name[c.endElement].vars[c.endConnector].start
            bus[c.startConnector] = float(start) if start is not None else 0.0
    for name, f in signals.items():
        bus[name] = f(0.0)
    for m in members:
        m.read(bus)
    for m in members:
        m.write(bus)
        m.fmu.exitInitializationMode()

    steps = round(duration / step)
    rows = []
    columns = ["time"] + system_inputs + [f"{m.name}.{o}" for m in members for o in m.outputs]
    for k in range(steps + 1):
        t = k * step
        for name, f in signals.items():
            bus[name] = f(t)
        for m in members:
            m.read(bus)
        rows.append([t] + [bus[c] for c in columns[1:]])
        if k == steps:
            break
        for m in members:
            m.write(bus)
            m.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
    for m in members:
        m.close()
    shutil.rmtree(unzipdir, ignore_errors=True)
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(columns)}


def rust_run(bench, tmp, scenario_file, mode, duration, mu_init=None, mirror=False):
    args = [str(bench), "run", str(scenario_file), "--mode", mode, "--duration", str(duration), "--no-plot"]
    args += ["--out", str(tmp), "--ssp", str(SSP)]
    if mu_init is not None:
        args += ["--mu-init", str(mu_init)]
    if mirror:
        args += ["--mirror"]
    done = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    label = mode + (f"-mu{mu_init:.1f}" if mu_init is not None else "") + ("-right" if mirror else "")
    scenario_id = tomllib.loads(scenario_file.read_text())["id"]
    with open(tmp / scenario_id / f"{label}.csv") as f:
        reader = csv.reader(f)
        header = next(reader)
        data = np.array([[float(x) for x in row] for row in reader])
    return {name: data[:, i] for i, name in enumerate(header)}


CASES = [
    # 5.5: sensor noise (Integer seed parameter, percent unit), extended mode.
    ("5.5-noise.toml", "extended", 3.0, None, False),
    # sine steer in paper mode from mu_init 1.0: the sine signal and the other mode.
    ("sine-steer.toml", "paper", 3.0, 1.0, False),
    # a braked right-hand turn: points in km/h and N.m, mirroring.
    ("brake-in-turn.toml", "extended", 5.0, None, True),
]


@pytest.mark.parametrize("file,mode,duration,mu_init,mirror", CASES, ids=[c[0] for c in CASES])
def test_python_and_rust_masters_agree(ssp, bench_binary, tmp_path, file, mode, duration, mu_init, mirror):
    scenario_file = SCENARIOS / file
    rust = rust_run(bench_binary, tmp_path, scenario_file, mode, duration, mu_init, mirror)
    python = python_master(ssp, scenario_file, mode, duration, mu_init=mu_init, mirror=mirror)
    assert sorted(rust) == sorted(python), "the two masters record different signals"
    assert len(rust["time"]) == round(duration / 1e-3) + 1
    worst = max(rust, key=lambda n: np.max(np.abs(rust[n] - python[n])))
    diff = np.max(np.abs(rust[worst] - python[worst]))
    assert diff <= 1e-9, f"{worst} differs by {diff}"
    # The run is not trivial: the car turns (or brakes) and the observer estimates.
    assert np.max(np.abs(rust["Plant.ay"])) > 1.0
    assert np.max(np.abs(rust["Observer.vy_est"])) > 0.05


def test_fmpy_validates_and_simulates_the_ssp(ssp):
    """fmpy's own SSP support: the SSD passes the SSP 1.0 schema, and simulate_ssp couples the
    two FMUs through it; its differing master rules (module docstring) show at the start."""
    ssd = read_ssd(str(ssp), validate=True)
    assert [e.name for e in ssd.system.elements] == ["Plant", "Observer"]
    result = simulate_ssp(
        str(ssp),
        stop_time=1.0,
        step_size=1e-3,
        input={"steeringWheelAngle": lambda t: 0.0, "mu_road": lambda t: 0.85, "speedSetpoint": lambda t: 80 / 3.6},
    )
    assert len(result) == 1000
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name].astype(float))), name
    # Zero-initialized connectors: the plant's first step sees mu_road = 0 ...
    assert result["Plant.mu"][0] == 0.0 and result["Plant.mu"][-1] == 0.85
    # ... and still the coupled system drives straight and the observer tracks vx.
    assert abs(result["Plant.vx"][-1] - 80 / 3.6) < 0.05
    assert abs(result["Observer.vx_est"][-1] - result["Plant.vx"][-1]) < 1.0
