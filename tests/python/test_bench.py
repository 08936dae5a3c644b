"""The bench's system from Python: fmpy reads and simulates fmu/ObserverBench.ssp, and an
independent Python master built on fmpy's FMU2Slave reproduces the Rust master's runs, and
on fmpy's FMU3Slave the runs of its FMI 3.0 twin fmu/fmi3/ObserverBench.ssp.

Why a second master: fmpy 0.3.32's simulate_ssp runs the archive, but with other rules
than ours (measured below): it applies only the parameters passed to it, not the SSD's
bindings, starts every connector at 0 (the plant sees mu_road = 0 and the observer
all-zero sensors in the first step), and stamps a row t_k with the values after the step
from t_k. Those are legitimate master choices, not bugs, but they cannot agree with the
Rust run to 1e-9. The master below follows the Rust master's documented rules
(crates/bench/src/master): SSD bindings, then scenario parameters, then the variant's;
connections propagated once in initialization mode; Jacobi exchange at t_k = k h; every
output recorded at t_k before stepping.
"""

import csv
import pathlib
import shutil
import subprocess
import tomllib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd, read_ssv

from conftest import UNITS

ROOT = pathlib.Path(__file__).resolve().parents[2]
SSP = ROOT / "fmu" / "ObserverBench.ssp"
SSP3 = ROOT / "fmu" / "fmi3" / "ObserverBench.ssp"
BENCH = ROOT / "target" / "release" / "bench"
SCENARIOS = ROOT / "scenarios"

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


def scenario_parameters(scenario):
    out = []
    for key, value in scenario.get("parameters", {}).items():
        component, name = key.split(".", 1)
        if isinstance(value, dict):
            value = value["value"] * UNITS[value["unit"]]
        out.append((component, name, value))
    return out


class Member:
    """One FMU of the system, with its connectors resolved to value references: FMI 2.0
    through FMU2Slave, FMI 3.0 through FMU3Slave (its enumerations are Int64)."""

    def __init__(self, component, unzipdir, stop):
        fmu_path = unzipdir / component.source
        self.name = component.name
        self.md = read_model_description(str(fmu_path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.dir = extract(str(fmu_path))
        self.fmi3 = self.md.fmiVersion.startswith("3.")
        self.stop = stop
        slave = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = slave(
            guid=self.md.instantiationToken if self.fmi3 else self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=component.name,
        )
        self.fmu.instantiate()
        if not self.fmi3:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        self.outputs = [c.name for c in component.connectors if c.kind == "output"]
        self.inputs = {}  # input name -> bus key
        f = self.fmu
        # (set, get) per type, as each standard names its calls
        boolean = (f.setBoolean, f.getBoolean)
        if self.fmi3:
            self.calls = {
                "Float64": (f.setFloat64, f.getFloat64),
                "Int32": (f.setInt32, f.getInt32),
                "Enumeration": (f.setInt64, f.getInt64),
                "Boolean": boolean,
                "String": (f.setString, None),
            }
        else:
            integer = (f.setInteger, f.getInteger)
            self.calls = {
                "Real": (f.setReal, f.getReal),
                "Integer": integer,
                "Enumeration": integer,
                "Boolean": boolean,
                "String": (f.setString, None),
            }

    def enter_initialization_mode(self):
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=self.stop)
        else:
            self.fmu.enterInitializationMode()

    def set(self, name, value):
        v = self.vars[name]
        if v.type not in self.calls:
            raise ValueError(f"{self.name}.{name}: unsupported type {v.type}")
        setter = self.calls[v.type][0]
        convert = {"Boolean": bool, "String": str}.get(v.type, float if v.type in ("Real", "Float64") else int)
        setter([v.valueReference], [convert(value)])

    def read(self, bus):
        for name in self.outputs:
            v = self.vars[name]
            value = self.calls[v.type][1]([v.valueReference])[0]
            # the bus carries floats; Booleans as 0/1
            bus[f"{self.name}.{name}"] = float(value)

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
    assert not system.connectors, "the bench system is closed: the Driver plays the scenario"
    members = [Member(c, unzipdir, duration) for c in system.elements]
    by_name = {m.name: m for m in members}
    for c in system.connections:
        by_name[c.endElement].inputs[c.endConnector] = f"{c.startElement}.{c.startConnector}"
    overrides = [("Driver", "scenarioFile", str(scenario_file.resolve())), ("Driver", "mirror", mirror)]
    overrides += scenario_parameters(scenario) + [("Observer", "observerMode", MODES[mode])]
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
        member.enter_initialization_mode()

    bus = {}
    for m in members:
        m.read(bus)
    for m in members:
        m.write(bus)
        m.fmu.exitInitializationMode()

    steps = round(duration / step)
    rows = []
    columns = ["time"] + [f"{m.name}.{o}" for m in members for o in m.outputs]
    for k in range(steps + 1):
        t = k * step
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


def rust_run(bench, tmp, scenario_file, mode, duration, mu_init=None, mirror=False, extra=(), ssp=SSP):
    args = [str(bench), "run", str(scenario_file), "--mode", mode, "--duration", str(duration), "--no-plot"]
    args += ["--out", str(tmp), "--ssp", str(ssp), *extra]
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


@pytest.mark.parametrize("file,mode,duration,mu_init,mirror", CASES, ids=[c[0] for c in CASES])
def test_the_fmi3_system_through_fmu3slave_gives_the_rust_masters_bits(
    bench_binary, tmp_path, file, mode, duration, mu_init, mirror
):
    """fmu/fmi3/ObserverBench.ssp, driven by the Python master on fmpy's FMU3Slave, against
    `bench --ssp fmu/fmi3/ObserverBench.ssp` (our FMI 3.0 importer) and the FMI 2.0 system:
    the same bits all three ways (the CSV keeps 17 significant digits, a float64's round
    trip)."""
    if not SSP3.exists():
        pytest.fail(f"{SSP3} is missing: run `cargo xtask fmu` first")
    scenario_file = SCENARIOS / file
    rust3 = rust_run(bench_binary, tmp_path / "fmi3", scenario_file, mode, duration, mu_init, mirror, ssp=SSP3)
    rust2 = rust_run(bench_binary, tmp_path / "fmi2", scenario_file, mode, duration, mu_init, mirror)
    python3 = python_master(SSP3, scenario_file, mode, duration, mu_init=mu_init, mirror=mirror)
    assert sorted(rust3) == sorted(python3) == sorted(rust2)
    for name in rust3:
        assert np.array_equal(rust3[name], rust2[name]), f"{name}: the FMI 3.0 and FMI 2.0 systems differ"
        assert np.array_equal(rust3[name], python3[name]), f"{name}: FMU3Slave and our master differ"
    assert np.max(np.abs(rust3["Plant.ay"])) > 1.0


def ssd_bindings(ssp):
    """The SSD's component bindings as one fmpy ParameterSet with prefixed names, plus the
    parameter files given: fmpy's simulate_ssp applies only its parameter_set argument."""
    merged = ParameterSet(name="bindings")
    merged.parameters = []
    for element in read_ssd(str(ssp)).system.elements:
        for binding in element.parameterBindings:
            for values in binding.parameterValues:
                merged.parameters += [
                    Parameter(name=f"{element.name}.{p.name}", type=p.type, value=p.value) for p in values.parameters
                ]
    return merged


def scenario_ssv(ssp, scenario_id):
    return read_ssv(str(ssp), resource=f"resources/scenarios/{scenario_id}.ssv")


def test_fmpy_validates_and_runs_the_closed_ssp(ssp, bench_binary, tmp_path):
    """fmpy's own SSP support on the archive as shipped: schema-valid, closed (nothing left
    unconnected), the default scenario (the J-turn) from start to stop. fmpy's master
    differs from ours in two ways, both measured here: its connectors start at 0 (the plant's
    first step sees mu_road = 0), and the row it stamps t_k holds the values after the step
    from t_k, i.e. our row k + 1."""
    ssd = read_ssd(str(ssp), validate=True)
    assert [e.name for e in ssd.system.elements] == ["Driver", "Plant", "Observer"]
    assert not ssd.system.connectors
    result = simulate_ssp(str(ssp), stop_time=10.0, step_size=1e-3, parameter_set=ssd_bindings(ssp))
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name].astype(float))), name
    assert result["Plant.mu"][0] == 0.0 and np.all(result["Plant.mu"][1:] == 0.85)
    assert abs(result["Plant.vx"][0] - 22.2) < 0.05
    assert abs(result["Observer.mu_est"][-1] - 0.5) > 0.2  # moved off mu_init towards 0.85
    rust = rust_run(bench_binary, tmp_path, SCENARIOS / "5.4-j-turn.toml", "extended", 10.0)
    # Measured: Plant.vx 1.6e-4 m/s, Plant.vy 8e-6 m/s, mu_lower 1.2e-5, mu_est at the end 0.004.
    for name, tolerance in [("Plant.vx", 1e-3), ("Plant.vy", 1e-4), ("Observer.mu_lower", 1e-4), ("Observer.mu_est", None)]:
        diff = np.max(np.abs(result[name][:-1] - rust[name][1:]))
        print(f"fmpy vs bench, J-turn 10 s: max |diff| {name} = {diff:.3g}")  # docs/ssp.md
        assert tolerance is None or diff < tolerance, f"{name}: fmpy and the bench differ by {diff}"
    assert abs(result["Observer.mu_est"][-1] - rust["Observer.mu_est"][-1]) < 0.02


def test_fmpy_runs_another_scenario_from_its_parameter_file(ssp):
    """The per-scenario SSV switches the driver (an Integer: fmpy 0.3.32 sets no String
    parameter) and sets what the scenario changes in the plant."""
    parameters = ssd_bindings(ssp)
    parameters.parameters += scenario_ssv(ssp, "5.3").parameters
    result = simulate_ssp(str(ssp), stop_time=2.0, step_size=1e-3, parameter_set=parameters)
    assert np.all(result["Driver.mu_road"] == 0.3) and result["Plant.mu"][-1] == 0.3
    assert abs(result["Plant.vx"][0] - 90 / 3.6) < 0.05  # the scenario's initialSpeed, 90 km/h


def test_the_ssd_follows_omsimulator_rules(ssp):
    """OMSimulator has no offline install here, so its published SSD import rules are checked
    instead (OMSimulator 3.0, src/OMSimulatorLib: Model.cpp, System.cpp, ComponentFMUCS.cpp,
    Values.cpp): a master annotation with a description on the System; below the root only
    System, Units, Enumerations and DefaultExperiment; below a component only Connectors,
    ElementGeometry and ParameterBindings; names matching [a-zA-Z][a-zA-Z0-9_-]*; no ssv:String
    in a binding (it is not imported)."""
    import re
    import zipfile

    from lxml import etree

    ns = {
        "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
        "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
        "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
        "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
    }
    with zipfile.ZipFile(ssp) as archive:
        root = etree.fromstring(archive.read("SystemStructure.ssd"))
        names = set(archive.namelist())
    local = lambda e: etree.QName(e).localname  # noqa: E731
    elements = [e for e in root if isinstance(e.tag, str)]
    assert {local(e) for e in elements} <= {"System", "Units", "Enumerations", "DefaultExperiment"}
    name_rule = re.compile(r"^[a-zA-Z][a-zA-Z0-9_-]*$")
    system = root.find("ssd:System", ns)
    assert name_rule.match(root.get("name")) and name_rule.match(system.get("name"))
    master = system.find("ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", ns)
    assert master is not None and master.get("description") and float(master.get("stepSize")) == 1e-3
    for component in system.findall("ssd:Elements/ssd:Component", ns):
        assert name_rule.match(component.get("name"))
        assert {local(e) for e in component if isinstance(e.tag, str)} <= {"Connectors", "ElementGeometry", "ParameterBindings"}
        assert component.get("source") in names
        assert not component.findall(".//ssv:String", ns), f"{component.get('name')} binds a String"
    for connection in system.findall("ssd:Connections/ssd:Connection", ns):
        assert connection.get("startElement") and connection.get("endElement"), "libcosim needs both ends"
