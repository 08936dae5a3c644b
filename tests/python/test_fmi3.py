"""The FMI 3.0 archives (fmu/fmi3/: the FMI 2.0 archives' binaries, which export both
standards' functions, and a description generated from the same source): validated and
simulated by fmpy, bit-identical to the FMI 2.0 archives on the same inputs, and the FMI
3.0 contract (state machine, bad arguments, Enumerations as Int64, FMU state round trip,
instances on threads) through fmpy's FMU3Slave."""

import shutil
import threading
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, FMUS, H, OBSERVER_OUTPUTS, SENSORS, fmu_path

FMI3_ERROR = 3


def fmi3_path(name):
    path = FMU_DIR / "fmi3" / f"{name}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask fmu` first")
    return path


@pytest.mark.parametrize("name", FMUS)
def test_validates(name):
    assert validate_fmu(str(fmi3_path(name))) == []


@pytest.mark.parametrize("name", FMUS)
def test_archive_holds_the_fmi2_archives_binaries_under_fmi3_platform_names(name):
    with zipfile.ZipFile(fmi3_path(name)) as z3, zipfile.ZipFile(fmu_path(name)) as z2:
        assert z3.namelist() == [
            "modelDescription.xml",
            f"binaries/x86_64-linux/{name}.so",
            f"binaries/x86_64-windows/{name}.dll",
            f"binaries/x86_64-darwin/{name}.dylib",
            f"binaries/aarch64-linux/{name}.so",
            f"binaries/aarch64-darwin/{name}.dylib",
            "documentation/index.html",
            "terminalsAndIcons/terminalsAndIcons.xml",
        ]
        assert z3.read(f"binaries/x86_64-linux/{name}.so") == z2.read(f"binaries/linux64/{name}.so")
        assert z3.read(f"binaries/x86_64-windows/{name}.dll") == z2.read(f"binaries/win64/{name}.dll")
        assert z3.read(f"binaries/x86_64-darwin/{name}.dylib") == z2.read(f"binaries/darwin64/{name}.dylib")


def same_run(name, **kw):
    r2 = simulate_fmu(str(fmu_path(name)), **kw)
    r3 = simulate_fmu(str(fmi3_path(name)), **kw)
    assert r2.dtype.names == r3.dtype.names
    for column in r2.dtype.names:
        assert np.array_equal(r2[column], r3[column]), column
    return r3


def test_plant_gives_the_same_bits_through_both_standards(scenario_5_2):
    steer = np.array(
        list(zip(np.arange(0.0, 3.0 + H / 2, H), np.where(np.arange(0.0, 3.0 + H / 2, H) >= 1.0, 1.4, 0.0))),
        dtype=[("time", float), ("steeringWheelAngle", float)],
    )
    r = same_run("VehiclePlant", stop_time=3.0, step_size=H, output_interval=H, input=steer)
    assert abs(r["ay"][-1]) > 1.0  # the car turned: the comparison saw real dynamics


def test_observer_gives_the_same_bits_through_both_standards(scenario_5_2):
    r = same_run(
        "VelocityFrictionObserver", stop_time=6.0, step_size=H, output_interval=H, input=scenario_5_2,
        output=OBSERVER_OUTPUTS,
    )
    assert r["vx_est"][-1] > 15.0


def test_driver_gives_the_same_bits_through_both_standards():
    same_run("ScenarioDriver", stop_time=5.0, output_interval=H)


class Slave:
    """An FMU3Slave on an unpacked FMI 3.0 archive whose logMessage records (status,
    category, message)."""

    def __init__(self, name, tmp):
        self.md = read_model_description(str(fmi3_path(name)))
        self.dir = extract(str(fmi3_path(name)), unzipdir=str(tmp / name))
        self.records = []
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def new(self, instance_name="instance"):
        fmu = FMU3Slave(
            guid=self.md.instantiationToken, unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance_name,
        )
        fmu.instantiate(loggingOn=True, logMessage=self._log)
        return fmu

    def _log(self, environment, status, category, message):
        self.records.append((status, category.decode(), message.decode()))

    def errors(self):
        return [m for s, c, m in self.records if c == "logStatusError"]


@pytest.fixture
def observer(tmp_path):
    s = Slave("VelocityFrictionObserver", tmp_path)
    yield s
    shutil.rmtree(tmp_path, ignore_errors=True)


def steady_inputs(s, fmu):
    """The sensors of a car rolling straight at 20 m/s: every input valid."""
    radius_m = 0.31
    values = [20.0 / radius_m if name.startswith("omega_") else 0.0 for name in SENSORS]
    fmu.setFloat64([s.vr[name] for name in SENSORS], values)


def initialized(s):
    fmu = s.new()
    fmu.enterInitializationMode(startTime=0.0)
    steady_inputs(s, fmu)
    fmu.exitInitializationMode()
    return fmu


def run(s, fmu, t, n):
    outputs = [s.vr[name] for name in OBSERVER_OUTPUTS if name != "mu_informed"]
    for _ in range(n):
        assert fmu.doStep(t, H) == (False, False, False, pytest.approx(t + H, abs=0.0))
        t += H
    return t, fmu.getFloat64(outputs)


def test_state_machine_refuses_a_step_before_initialization_with_fmi3s_state_names(observer):
    fmu = observer.new()
    with pytest.raises(FMICallException):
        fmu.doStep(0.0, H)
    assert any("fmi3DoStep: not allowed in state Instantiated" in m for m in observer.errors()), observer.records
    # FMI 3.0 lets an importer read the start values right after instantiation.
    assert fmu.getFloat64([observer.vr["vx_est"]]) == [0.0]
    assert not any("StepDiscarded" in m or "StepCanceled" in m for m in observer.errors())
    fmu.freeInstance()


def test_time_is_the_instances_time_and_cannot_be_set(observer):
    fmu = initialized(observer)
    t, _ = run(observer, fmu, 0.0, 250)
    assert observer.vr["time"] == 0 and fmu.getFloat64([0]) == [t]
    with pytest.raises(FMICallException):
        fmu.setFloat64([0], [1.0])
    assert any("time (value reference 0) is the independent variable" in m for m in observer.errors())
    fmu.terminate()
    fmu.freeInstance()


def test_a_bad_value_reference_and_a_wrong_type_are_errors_that_change_nothing(observer):
    fmu = initialized(observer)
    with pytest.raises(FMICallException):
        fmu.getFloat64([999_999])
    assert any("no Real variable has value reference 999999" in m for m in observer.errors())
    with pytest.raises(FMICallException):
        fmu.getFloat32([observer.vr["vx_est"]])
    assert any("no Float32 variable" in m for m in observer.errors())
    with pytest.raises(FMICallException):
        fmu.enterEventMode()
    assert any("fmi3EnterEventMode: not supported" in m for m in observer.errors())
    fmu.terminate()
    fmu.freeInstance()


def test_enumerations_are_read_and_written_as_int64_only(observer):
    enums = [v for v in observer.md.modelVariables if v.type == "Enumeration"]
    assert enums, "the observer declares Enumeration parameters"
    v = enums[0]
    fmu = observer.new()
    assert fmu.getInt64([v.valueReference]) == [int(v.start)]
    with pytest.raises(FMICallException):
        fmu.getInt32([v.valueReference])
    assert any(f"{v.name} is an Enumeration: it is read and written as Int64" in m for m in observer.errors())
    fmu.setInt64([v.valueReference], [int(v.start)])
    fmu.freeInstance()


def test_fmu_state_round_trip_and_serialization_repeat_the_run_bit_for_bit(observer):
    fmu = initialized(observer)
    t, _ = run(observer, fmu, 0.0, 300)
    state = fmu.getFMUState()
    serialized = fmu.serializeFMUState(state)
    t_end, first = run(observer, fmu, t, 300)
    fmu.setFMUState(state)
    assert run(observer, fmu, t, 300) == (t_end, first)
    restored = fmu.deserializeFMUState(serialized)
    fmu.setFMUState(restored)
    assert run(observer, fmu, t, 300) == (t_end, first)
    fmu.freeFMUState(state)
    fmu.freeFMUState(restored)
    fmu.terminate()
    fmu.freeInstance()


def test_an_fmi2_state_is_refused_by_the_fmi3_instance(observer, tmp_path):
    md2 = read_model_description(str(fmu_path("VelocityFrictionObserver")))
    dir2 = extract(str(fmu_path("VelocityFrictionObserver")), unzipdir=str(tmp_path / "fmi2"))
    fmu2 = FMU2Slave(guid=md2.guid, unzipDirectory=dir2, modelIdentifier=md2.coSimulation.modelIdentifier)
    fmu2.instantiate()
    fmu2.setupExperiment(startTime=0.0)
    fmu2.enterInitializationMode()
    fmu2.exitInitializationMode()
    state2 = fmu2.getFMUstate()
    bytes2 = fmu2.serializeFMUstate(state2)
    fmu2.freeFMUstate(state2)
    fmu2.terminate()
    fmu2.freeInstance()
    fmu = initialized(observer)
    with pytest.raises(FMICallException):
        fmu.deserializeFMUState(bytes2)
    assert any("not a serialized fmi3 FMU state" in m for m in observer.errors())
    fmu.terminate()
    fmu.freeInstance()


def test_instances_on_two_threads_give_the_sequential_result(observer):
    def one(fmu, results, key):
        fmu.enterInitializationMode(startTime=0.0)
        steady_inputs(observer, fmu)
        fmu.exitInitializationMode()
        results[key] = run(observer, fmu, 0.0, 2000)
        fmu.terminate()
        fmu.freeInstance()

    # Loaded and instantiated here: fmpy changes the process's working directory while it
    # loads a binary, which is not safe on two threads at once.
    instances = {key: observer.new(key) for key in ("sequential", "t0", "t1")}
    results = {}
    one(instances.pop("sequential"), results, "sequential")
    threads = [threading.Thread(target=one, args=(fmu, results, key)) for key, fmu in instances.items()]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert results["t0"] == results["sequential"] and results["t1"] == results["sequential"]


def test_model_exchange_is_refused_with_a_message(observer):
    from fmpy.fmi3 import FMU3Model

    fmu = FMU3Model(
        guid=observer.md.instantiationToken, unzipDirectory=observer.dir,
        modelIdentifier=observer.md.coSimulation.modelIdentifier,
    )
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(logMessage=observer._log)
    assert any("is a Co-Simulation FMU only" in m for m in observer.errors())


def test_a_discarded_step_reports_where_it_stopped_through_the_out_arguments(tmp_path):
    """The plant with a wheel of 1e-5 kg m^2 diverges in its 1 ms RK4 step: fmi3Discard, with
    lastSuccessfulTime at the step's start and terminateSimulation false (a shorter step may
    pass). Called through the binary's symbol, since fmpy raises on fmi3Discard before the
    out-arguments could be read."""
    from ctypes import POINTER, byref, c_double, c_int, c_uint8, c_void_p

    s = Slave("VehiclePlant", tmp_path)
    fmu = s.new()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.setFloat64([s.vr["wheelInertia"]], [1e-5])
    fmu.exitInitializationMode()
    do_step = fmu.dll.fmi3DoStep
    do_step.argtypes = [c_void_p, c_double, c_double, c_uint8] + [POINTER(c_uint8)] * 3 + [POINTER(c_double)]
    do_step.restype = c_int
    flags = [c_uint8(9) for _ in range(3)]
    last = c_double(float("nan"))
    h = 1e-3
    for k in range(5000):
        status = do_step(fmu.component, k * h, h, 1, *(byref(f) for f in flags), byref(last))
        if status != 0:
            break
    assert status == 2, f"status {status} after {k} steps"
    assert last.value == k * h
    assert [f.value for f in flags] == [0, 0, 0]
    assert any("non-finite" in m for st, c, m in s.records if st == 2), s.records
    # Still in step mode, at the time reached: the importer may try again from there.
    assert fmu.getFloat64([s.vr["time"]]) == [k * h]
    again = do_step(fmu.component, k * h, h / 10, 1, *(byref(f) for f in flags), byref(last))
    assert again in (0, 1, 2), f"a retry from lastSuccessfulTime gave status {again}: {s.errors()}"
    fmu.terminate()
    fmu.freeInstance()


@pytest.fixture(scope="session")
def c_master(tmp_path_factory):
    """tests/python/step_cost.c built against the standard's headers, once per compiler for
    the whole session: `c_master("gcc")`, `c_master("aarch64-linux-gnu-gcc")`."""
    import fmpy
    import pathlib
    import subprocess

    built = {}

    def build(compiler):
        if compiler not in built:
            if shutil.which(compiler) is None:
                pytest.fail(f"{compiler} is missing: `cargo xtask test` installs it")
            headers = pathlib.Path(fmpy.__file__).parent / "c-code"
            exe = tmp_path_factory.mktemp("c-master") / f"step_cost-{compiler}"
            here = pathlib.Path(__file__).parent
            subprocess.run([compiler, "-std=c11", "-Wall", "-Werror", "-O2", "-I", str(headers),
                            str(here / "step_cost.c"), "-o", str(exe), "-ldl"], check=True)
            built[compiler] = exe
        return built[compiler]

    return build


def master_arguments(s, name, n):
    """What step_cost.c takes for `n` steps of `name` in a gentle left turn (the plant:
    its start inputs and a steering wheel at 1 rad)."""
    real = [v for v in s.md.modelVariables if v.type == "Float64"]
    if name == "VelocityFrictionObserver":
        sensors = {f"omega_{w}": 20.0 / 0.31 for w in ("fl", "fr", "rl", "rr")}
        sensors.update({"yawRate": 0.1, "ay": 2.0, "delta_fl": 0.03, "delta_fr": 0.03})
        inputs = [(v.valueReference, sensors.get(v.name, 0.0)) for v in real if v.causality == "input"]
    else:
        inputs = [(v.valueReference, 1.0 if v.name == "steeringWheelAngle" else float(v.start))
                  for v in real if v.causality == "input"]
    outputs = [v.valueReference for v in real if v.causality == "output"]
    return [s.md.instantiationToken, str(n), ",".join(str(vr) for vr, _ in inputs),
            ",".join(repr(x) for _, x in inputs), ",".join(str(vr) for vr in outputs)]


def instructions(exe, library, standard, s, name, n):
    """Instructions callgrind counts per master step of `library` through `standard`."""
    import re
    import subprocess

    def run_n(k):
        done = subprocess.run(
            ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", str(exe), str(library), standard,
             *master_arguments(s, name, k)],
            capture_output=True, text=True,
        )
        assert done.returncode == 0, done.stderr
        return int(re.search(r"Collected : (\d+)", done.stderr).group(1))

    return (run_n(n) - run_n(0)) / n


@pytest.mark.parametrize("name", ["VelocityFrictionObserver", "VehiclePlant"])
def test_a_step_costs_the_same_through_both_standards(name, tmp_path, c_master):
    """The adapters differ only in their C signatures: the same binary's 1 ms step with
    every input set and every output read costs the same instructions through either
    (callgrind; the figures are printed, `pytest -s` shows them)."""
    import pathlib

    exe = c_master("gcc")
    s = Slave(name, tmp_path)
    library = pathlib.Path(s.dir) / "binaries" / "x86_64-linux" / f"{name}.so"
    fmi2 = instructions(exe, library, "2", s, name, 500)
    fmi3 = instructions(exe, library, "3", s, name, 500)
    print(f"{name}: {fmi2:.0f} instructions per step through FMI 2.0, {fmi3:.0f} through FMI 3.0")
    assert abs(fmi3 - fmi2) <= 0.02 * fmi2, (fmi2, fmi3)


@pytest.mark.parametrize("name", FMUS)
def test_the_aarch64_binary_gives_the_x86_64_binarys_bits_under_qemu(name, tmp_path, c_master):
    """The archive's aarch64-linux binary, driven through FMI 3.0 by the C master built for
    ARM and run by qemu-user, ends 3 s of a turn on exactly the outputs of its x86-64
    binary: the same source compiles to the same arithmetic on both."""
    import pathlib
    import subprocess

    if shutil.which("qemu-aarch64") is None:
        pytest.fail("qemu-aarch64 is missing (Debian package qemu-user): `cargo xtask test` installs it")
    x86 = c_master("gcc")
    arm = c_master("aarch64-linux-gnu-gcc")
    s = Slave(name, tmp_path)
    binaries = pathlib.Path(s.dir) / "binaries"
    arguments = master_arguments(s, name, 3000)
    ours = subprocess.run([str(x86), str(binaries / "x86_64-linux" / f"{name}.so"), "3", *arguments],
                          capture_output=True, text=True)
    theirs = subprocess.run(["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu", str(arm),
                             str(binaries / "aarch64-linux" / f"{name}.so"), "3", *arguments],
                            capture_output=True, text=True)
    assert ours.returncode == 0 and theirs.returncode == 0, (ours.stderr, theirs.stderr)
    assert len(ours.stdout.split()) > 0 and theirs.stdout == ours.stdout


def terminals(name):
    """The buses of an FMI 3.0 archive: name -> (member names, their causalities)."""
    from lxml import etree

    with zipfile.ZipFile(fmi3_path(name)) as z:
        root = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    causality = {v.name: v.causality for v in read_model_description(str(fmi3_path(name))).modelVariables}
    return {
        t.get("name"): (
            [m.get("memberName") for m in t.iter("TerminalMemberVariable")],
            {causality[m.get("variableName")] for m in t.iter("TerminalMemberVariable")},
        )
        for t in root.iter("Terminal")
    }


@pytest.mark.parametrize("name", FMUS)
def test_terminals_and_icons_validate_against_the_fmi3_schema(name):
    import pathlib

    import fmpy
    from lxml import etree

    xsd = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    with zipfile.ZipFile(fmi3_path(name)) as z:
        document = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    assert schema.validate(document), schema.error_log
    md = {v.name for v in read_model_description(str(fmi3_path(name))).modelVariables}
    assert all(m.get("variableName") in md for m in document.iter("TerminalMemberVariable"))


def test_the_buses_connect_driver_to_plant_and_plant_to_observer_whole():
    """What a system tool needs to connect a bus in one step: the same terminal on both
    sides, the same member names, outputs on one side and inputs on the other, and every
    input of the plant and the observer on a bus."""
    driver, plant, observer = (terminals(n) for n in ("ScenarioDriver", "VehiclePlant", "VelocityFrictionObserver"))
    assert driver["driverBus"][0] == plant["driverBus"][0]
    assert (driver["driverBus"][1], plant["driverBus"][1]) == ({"output"}, {"input"})
    assert plant["sensorBus"][0] == observer["sensorBus"][0] and len(observer["sensorBus"][0]) == 15
    assert (plant["sensorBus"][1], observer["sensorBus"][1]) == ({"output"}, {"input"})
    assert observer["estimateBus"][1] == {"output"}
    for name, buses in (("VehiclePlant", plant), ("VelocityFrictionObserver", observer)):
        inputs = {v.name for v in read_model_description(str(fmi3_path(name))).modelVariables if v.causality == "input"}
        on_buses = {m for members, kinds in buses.values() if kinds == {"input"} for m in members}
        assert inputs == on_buses, name
