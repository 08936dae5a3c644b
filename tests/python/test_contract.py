"""The FMI 2.0 CS contract listed in README.md ("Behaviour importers rely on"), checked through fmpy on every
packaged FMU: exports, validation, state machine, argument checks, FMU state."""

import math
import os
import random
import re
import subprocess
import zipfile
from ctypes import byref, c_void_p

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2ModelExchange
from fmpy.validation import validate_fmu

from conftest import FMI3_FUNCTIONS

FMI2_CS_FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate
fmi2FreeInstance fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode
fmi2Terminate fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus""".split()

FMI2_ERROR = 3


def binary(h, platform="linux64"):
    extension = {"linux64": ".so", "win64": ".dll"}[platform]
    return os.path.join(h.unzipdir, "binaries", platform, h.md.coSimulation.modelIdentifier + extension)


def test_validates(harness):
    assert validate_fmu(str(harness.path)) == []


def test_exports_every_function_and_nothing_prefixed(harness):
    out = subprocess.run(["nm", "-D", "--defined-only", binary(harness)], capture_output=True, text=True, check=True)
    exported = {line.split()[-1] for line in out.stdout.splitlines() if " T " in line}
    missing = set(FMI2_CS_FUNCTIONS) - exported
    assert not missing
    assert {s for s in exported if s.startswith("fmi2")} == set(FMI2_CS_FUNCTIONS)
    # The same binary is the FMI 3.0 archive's (fmu/fmi3/): all 75 of that standard too.
    assert len(FMI3_FUNCTIONS) == 75
    assert {s for s in exported if s.startswith("fmi3")} == FMI3_FUNCTIONS


def test_binary_needs_only_the_c_runtime_and_has_no_rpath(harness):
    out = subprocess.run(["readelf", "-d", binary(harness)], capture_output=True, text=True, check=True).stdout
    needed = set(re.findall(r"\(NEEDED\).*\[(.+)\]", out))
    # Linked against glibc 2.17, where threads and dlopen still live in their own libraries.
    allowed = {"libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "libgcc_s.so.1", "ld-linux-x86-64.so.2"}
    assert needed <= allowed, needed - allowed
    assert "RPATH" not in out and "RUNPATH" not in out


def test_win64_dll_exports_every_function_and_needs_only_what_windows_ships(harness):
    """The DLL's export table is exactly the FMI 2.0 CS and FMI 3.0 functions (one binary
    serves both archives), and it imports only
    system DLLs: no libgcc_s_seh-1.dll or libwinpthread-1.dll has to sit beside it.
    (Its C-ABI suite runs under Wine in `cargo xtask test`.)"""
    out = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", binary(harness, "win64")], capture_output=True, text=True, check=True).stdout
    table = out.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    exported = set(re.findall(r"\]\s+(\S+)", table))
    expected = set(FMI2_CS_FUNCTIONS) | FMI3_FUNCTIONS
    assert exported == expected, exported ^ expected
    imported = {name.lower() for name in re.findall(r"DLL Name: (\S+)", out)}
    windows = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll", "api-ms-win-core-synch-l1-2-0.dll"}
    assert imported <= windows, imported - windows


def test_glibc_floor_is_2_17(harness):
    # docs/fmus.md promises glibc >= 2.17 (manylinux2014); a newer symbol version would
    # break older hosts (crates/bench/tests/elf.rs checks every shipped ELF the same way).
    out = subprocess.run(["objdump", "-T", binary(harness)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", out)}
    assert max(versions) <= (2, 17), max(versions)


def test_archive_layout_and_documentation(harness):
    with zipfile.ZipFile(harness.path) as z:
        names = z.namelist()
        html = z.read("documentation/index.html").decode()
    ident = harness.md.coSimulation.modelIdentifier
    binaries = [f"binaries/linux64/{ident}.so", f"binaries/win64/{ident}.dll", f"binaries/darwin64/{ident}.dylib"]
    assert names == ["modelDescription.xml", *binaries, "documentation/index.html"]
    for v in harness.md.modelVariables:
        assert f"<code>{v.name}</code>" in html


def test_capability_flags(harness):
    cs = harness.md.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize
    assert not cs.providesDirectionalDerivative
    assert harness.md.modelExchange is None


def test_simulates_with_defaults(harness):
    from fmpy import simulate_fmu

    result = simulate_fmu(str(harness.path), stop_time=1.0, output_interval=0.01)
    for name in result.dtype.names:
        assert all(math.isfinite(float(x)) for x in result[name]), name


def test_call_in_wrong_state_is_an_error_and_logged(harness):
    fmu = harness.instantiate()
    with pytest.raises(FMICallException) as e:
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    assert e.value.status == FMI2_ERROR
    assert any("fmi2DoStep" in m and "instantiated" in m for m in fmu.log.errors())
    # the instance is still usable
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.terminate()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.001, communicationStepSize=0.001)
    assert any("terminated" in m for m in fmu.log.errors())
    fmu.freeInstance()


def test_unknown_value_reference(harness):
    fmu = harness.initialized()
    for getter in (fmu.getReal, fmu.getInteger, fmu.getBoolean):
        fmu.log.clear()
        with pytest.raises(FMICallException):
            getter([987654])
        assert any("987654" in m for m in fmu.log.errors())
    with pytest.raises(FMICallException):
        fmu.setReal([987654], [1.0])
    assert harness.outputs(fmu)  # still usable
    fmu.freeInstance()


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_input_is_rejected_and_changes_nothing(harness, bad):
    fmu = harness.initialized()
    inp = harness.inputs_or_skip(1)[0]
    before = fmu.getReal([inp.valueReference])
    fmu.log.clear()
    with pytest.raises(FMICallException):
        fmu.setReal([inp.valueReference], [bad])
    assert any(inp.name in m and "not finite" in m for m in fmu.log.errors())
    assert fmu.getReal([inp.valueReference]) == before
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.freeInstance()


def test_a_rejected_set_writes_nothing_at_all(harness):
    fmu = harness.initialized()
    a, b = harness.inputs_or_skip(2)
    before = fmu.getReal([a.valueReference, b.valueReference])
    with pytest.raises(FMICallException):
        fmu.setReal([a.valueReference, b.valueReference], [before[0] + 1.0, float("nan")])
    assert fmu.getReal([a.valueReference, b.valueReference]) == before
    fmu.freeInstance()


@pytest.mark.parametrize("h", [0.0, -0.001, float("nan"), float("inf")])
def test_bad_step_size(harness, h):
    fmu = harness.initialized()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=h)
    assert any("communicationStepSize" in m for m in fmu.log.errors())
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.freeInstance()


def test_mismatched_communication_point(harness):
    fmu = harness.initialized()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    for t in (0.0, 0.02, float("nan")):
        with pytest.raises(FMICallException):
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
    assert any("currentCommunicationPoint" in m for m in fmu.log.errors())
    fmu.freeInstance()


def test_rounding_in_the_communication_point_is_tolerated(harness):
    fmu = harness.initialized()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
    fmu.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.2)  # FMU time 0.30000000000000004
    fmu.doStep(currentCommunicationPoint=0.3, communicationStepSize=0.01)
    fmu.freeInstance()


def test_variable_communication_step_size(harness):
    fmu = harness.initialized()
    t = 0.0
    for h in (0.001, 0.0005, 0.0123, 0.002):
        harness.set_inputs(fmu, t)
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    assert fmu.getRealStatus(2) == pytest.approx(t)  # fmi2LastSuccessfulTime
    fmu.freeInstance()


def test_wrong_guid_gives_null_and_a_message(harness):
    from conftest import Log

    log = Log()
    fmu = harness.slave(guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=log.callbacks)
    assert any("GUID" in m for m in log.errors())


def test_model_exchange_is_refused(harness):
    from conftest import Log

    log = Log()
    fmu = harness.slave()
    c = fmu.fmi2Instantiate(b"me", fmi2ModelExchange, harness.md.guid.encode(), b"", byref(log.callbacks), 0, 0)
    assert not c
    assert any("ModelExchange" in m for m in log.errors())


def test_null_callbacks_gives_null(harness):
    fmu = harness.slave()
    instantiate = fmu.dll.fmi2Instantiate
    instantiate.restype = c_void_p
    assert not instantiate(b"x", 1, harness.md.guid.encode(), None, None, 0, 0)


def test_fixed_parameter_after_initialization(harness):
    fmu = harness.initialized()
    fixed = [v for v in harness.md.modelVariables if v.causality == "parameter" and v.variability == "fixed"]
    param = next((v for v in fixed if v.type == "Real"), fixed[0])
    vr = [param.valueReference]
    if param.type == "Real":
        before = fmu.getReal(vr)
        with pytest.raises(FMICallException):
            fmu.setReal(vr, [before[0] * 1.1])
        assert fmu.getReal(vr) == before
    else:  # the ScenarioDriver's parameters are an Integer, a String and a Boolean
        assert param.type == "Integer", param.type
        before = fmu.getInteger(vr)
        with pytest.raises(FMICallException):
            fmu.setInteger(vr, [before[0] + 1])
        assert fmu.getInteger(vr) == before
    assert any(param.name in m and "fixed parameter" in m for m in fmu.log.errors())
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.freeInstance()


def test_outputs_cannot_be_set(harness):
    fmu = harness.initialized()
    out = harness.variables("output")[0]
    with pytest.raises(FMICallException):
        fmu.setReal([out.valueReference], [1.0])
    assert any(out.name in m and "output" in m for m in fmu.log.errors())
    fmu.freeInstance()


def test_out_of_range_parameter_is_rejected_at_set_or_initialization(harness):
    fmu = harness.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fixed = [v for v in harness.variables("parameter") if v.variability == "fixed"]
    if not fixed:
        pytest.skip(f"{harness.name} has no Real parameter (test_driver.py checks an out-of-range scenarioNumber)")
    param = fixed[0]
    harness.set_inputs(fmu, 0.0)
    try:
        fmu.setReal([param.valueReference], [-1.0])
    except FMICallException:
        pass
    else:
        with pytest.raises(FMICallException):
            fmu.exitInitializationMode()
        assert any(param.name in m for m in fmu.log.errors())
        # correct it and try again: the instance stayed in initialization mode
        fmu.setReal([param.valueReference], [float(param.start)])
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.freeInstance()


def test_debug_logging_categories(harness):
    fmu = harness.instantiate(logging_on=False)
    fmu.setDebugLogging(True, [])
    fmu.setDebugLogging(True, ["logEvents"])
    fmu.log.clear()
    with pytest.raises(FMICallException):
        fmu.setDebugLogging(True, ["noSuchCategory"])
    assert any("noSuchCategory" in m for m in fmu.log.errors())
    fmu.setDebugLogging(True, ["logCalls"])
    fmu.log.clear()
    fmu.setupExperiment(startTime=0.0)
    assert any(c == "logCalls" and "fmi2SetupExperiment" in m for s, c, m in fmu.log.records)
    declared = {c.name for c in harness.md.logCategories}
    assert {c for s, c, m in fmu.log.records} <= declared
    fmu.setDebugLogging(False, [])
    fmu.log.clear()
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert fmu.log.records == []  # everything switched off, errors included
    fmu.freeInstance()


def test_unsupported_functions_exist_and_fail_cleanly(harness):
    fmu = harness.initialized()
    with pytest.raises(FMICallException):
        fmu.getDirectionalDerivative([harness.variables("output")[0].valueReference], [(harness.variables("input") or harness.variables("output"))[0].valueReference], [1.0])
    with pytest.raises(FMICallException):
        fmu.cancelStep()
    assert any("not supported" in m for m in fmu.log.errors())
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    fmu.freeInstance()


def test_reset_returns_to_instantiated(harness):
    fmu = harness.initialized()
    fresh = harness.run(fmu, 0.0, 0.2, 0.01)
    fmu.reset()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.2, communicationStepSize=0.01)
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    harness.set_inputs(fmu, 0.0)
    fmu.exitInitializationMode()
    assert harness.run(fmu, 0.0, 0.2, 0.01) == fresh
    fmu.freeInstance()


def test_fmu_state_round_trip_is_bit_identical(harness):
    fmu = harness.initialized()
    harness.run(fmu, 0.0, 2.0, 0.01)
    state = fmu.getFMUstate()
    reference = harness.run(fmu, 2.0, 3.0, 0.01)
    fmu.setFMUstate(state)
    assert harness.run(fmu, 2.0, 3.0, 0.01) == reference
    # serialized, into a fresh instance
    blob = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    other = harness.initialized(instance_name="other")
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    assert harness.run(other, 2.0, 3.0, 0.01) == reference
    other.freeFMUstate(restored)
    other.freeInstance()
    fmu.freeInstance()


def test_deserializing_garbage_is_an_error_never_a_crash(harness):
    fmu = harness.initialized()
    harness.run(fmu, 0.0, 0.1, 0.01)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    rng = random.Random(1234)
    candidates = [b"", b"x", blob[:8], blob[: len(blob) // 2], blob[:-1], blob + b"\0"]
    candidates += [bytes(rng.getrandbits(8) for _ in range(rng.randrange(1, 2 * len(blob)))) for _ in range(50)]
    for i in range(0, len(blob), max(1, len(blob) // 64)):
        flipped = bytearray(blob)
        flipped[i] ^= 0x5A
        candidates.append(bytes(flipped))
    for junk in candidates:
        with pytest.raises(FMICallException):
            fmu.deSerializeFMUstate(junk)
    # the instance is untouched and still steps
    harness.run(fmu, 0.1, 0.2, 0.01)
    fmu.freeFMUstate(state)
    fmu.freeInstance()


def test_state_of_another_fmu_is_refused(harness, tmp_path):
    # A state with a different GUID fingerprint: take ours and patch the fingerprint bytes.
    fmu = harness.initialized()
    state = fmu.getFMUstate()
    blob = bytearray(fmu.serializeFMUstate(state))
    blob[12] ^= 0xFF  # magic (8) + version (4), then the GUID fingerprint
    with pytest.raises(FMICallException):
        fmu.deSerializeFMUstate(bytes(blob))
    assert any("different FMU" in m for m in fmu.log.errors())
    fmu.freeFMUstate(state)
    fmu.freeInstance()


def test_free_instance_on_null_is_harmless(harness):
    fmu = harness.slave()
    fmu.fmi2FreeInstance(None)


def test_status_queries(harness):
    fmu = harness.initialized()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    assert fmu.getRealStatus(2) == 0.5
    assert fmu.getBooleanStatus(3) is False or fmu.getBooleanStatus(3) == 0
    with pytest.raises(FMICallException):
        fmu.getStatus(0)
    fmu.freeInstance()


def test_outputs_in_initialization_mode_are_computed_initial_values(harness):
    # FMI 2.0: in initialization mode fmi2Get* returns the initial unknowns computed from what
    # was set so far, so a master can propagate them before fmi2ExitInitializationMode.
    fmu = harness.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    harness.set_inputs(fmu, 1.0)
    during = harness.outputs(fmu)
    fmu.exitInitializationMode()
    assert during == harness.outputs(fmu)
    speed = {"VehiclePlant": "vx", "VelocityFrictionObserver": "vx_est", "ScenarioDriver": "speedSetpoint"}[harness.name]
    assert fmu.getReal([harness.vr(speed)])[0] == pytest.approx(22.2, abs=0.3)
    fmu.freeInstance()


def test_a_step_longer_than_the_model_allows_is_a_bad_argument(harness):
    if harness.name == "ScenarioDriver":
        pytest.skip("the driver evaluates its signals at any time: no step is too long for it")
    fmu = harness.initialized()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e12)
    assert any("longest step" in m for m in fmu.log.errors())
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)  # still usable
    fmu.freeInstance()
