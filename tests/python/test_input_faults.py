"""Sensor faults as a HIL bench sees them: by default a NaN or out-of-range
input is an fmi2Error; with inputFaultMode = hold it is replaced by its last valid value,
counted in heldInputs, and a one-step 10x wheel-speed spike barely moves mu_est."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from conftest import H, SENSORS, Harness

HOLD = 2


@pytest.fixture
def observer(tmp_path):
    return Harness("VelocityFrictionObserver", tmp_path)


def run(h, table, hold, fault=None):
    """Feeds the 5.2 sensor table to a fresh observer; `fault(k, values)` may corrupt step k.
    Returns (mu_est, heldInputs) after every step."""
    fmu = h.instantiate(logging_on=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    if hold:
        fmu.setInteger([h.vr("inputFaultMode")], [HOLD])
    fmu.exitInitializationMode()
    vrs = [h.vr(s) for s in SENSORS]
    mu, held = [], []
    for k, row in enumerate(table[:-1]):
        values = [float(row[s]) for s in SENSORS]
        if fault:
            fault(k, values)
        fmu.setReal(vrs, values)
        fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        mu.append(fmu.getReal([h.vr("mu_est")])[0])
        held.append(fmu.getInteger([h.vr("heldInputs")])[0])
    fmu.freeInstance()
    return mu, held


def test_default_mode_refuses_out_of_range_input(observer):
    fmu = observer.initialized()
    with pytest.raises(FMICallException):
        fmu.setReal([observer.vr("omega_fl")], [5000.0])
    assert any("omega_fl" in m and "range" in m for m in fmu.log.errors())
    fmu.freeInstance()


def test_wheel_speed_spike_in_hold_mode(observer, scenario_5_2):
    spike_step = int(3.0 / H)
    omega_fl = SENSORS.index("omega_fl")

    def spike(k, values):
        if k == spike_step:
            values[omega_fl] *= 10.0

    clean, held_clean = run(observer, scenario_5_2, hold=True)
    faulty, held = run(observer, scenario_5_2, hold=True, fault=spike)
    assert max(held_clean) == 0
    assert held[spike_step] == 1 and sum(held) == 1
    assert max(abs(a - b) for a, b in zip(clean, faulty)) <= 0.05


def test_nan_and_out_of_range_inputs_are_held_not_fatal(observer, scenario_5_2):
    bad_step = int(2.0 / H)

    def glitch(k, values):
        if bad_step <= k < bad_step + 5:
            values[SENSORS.index("ay")] = math.nan
            values[SENSORS.index("yawRate")] = 1e6

    clean, _ = run(observer, scenario_5_2, hold=True)
    faulty, held = run(observer, scenario_5_2, hold=True, fault=glitch)
    assert held[bad_step : bad_step + 5] == [2] * 5
    assert held[bad_step + 5] == 0
    assert all(math.isfinite(m) for m in faulty)
    assert max(abs(a - b) for a, b in zip(clean, faulty)) <= 0.05


def test_state_with_a_held_nan_input_serializes_and_restores(observer):
    fmu = observer.instantiate(logging_on=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([observer.vr("inputFaultMode")], [HOLD])
    fmu.exitInitializationMode()
    observer.run(fmu, 0.0, 0.1, H)
    fmu.setReal([observer.vr("ay")], [math.nan])
    fmu.doStep(currentCommunicationPoint=0.1, communicationStepSize=H)
    assert fmu.getInteger([observer.vr("heldInputs")]) == [1]
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    restored = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(restored)
    fmu.doStep(currentCommunicationPoint=0.1 + H, communicationStepSize=H)
    assert fmu.getInteger([observer.vr("heldInputs")]) == [1]
    fmu.freeFMUstate(state)
    fmu.freeFMUstate(restored)
    fmu.freeInstance()


def test_a_held_input_warns_under_its_own_category_at_most_once_a_second(observer, scenario_5_2):
    """Each step that holds an input returns fmi2Warning; the log says which input, under
    logHeldInputs, when the held set changes and then once per simulated second."""
    fmu = observer.instantiate(logging_on=True)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([observer.vr("inputFaultMode")], [HOLD])
    fmu.exitInitializationMode()
    vrs = [observer.vr(s) for s in SENSORS]
    first, last = int(1.0 / H), int(3.5 / H)
    statuses = []
    for k, row in enumerate(scenario_5_2[: int(4.0 / H)]):
        values = [float(row[s]) for s in SENSORS]
        if first <= k < last:
            values[SENSORS.index("ay")] = math.nan
        if k == last - 1:
            values[SENSORS.index("omega_rr")] = math.inf
        fmu.setReal(vrs, values)
        # fmpy's doStep() drops the status; its wrapped C function returns it
        statuses.append(fmu.fmi2DoStep(fmu.component, k * H, H, 1))
    fmu.freeInstance()
    warning, ok = 1, 0
    assert statuses[:first] == [ok] * first
    assert statuses[first:last] == [warning] * (last - first)
    assert statuses[last:] == [ok] * (len(statuses) - last)
    held = [(s, m) for s, c, m in fmu.log.records if c == "logHeldInputs"]
    # t = 1, 2, 3 s for ay alone, then ay and omega_rr together
    assert len(held) == 4, held
    assert all(s == warning for s, _ in held)
    assert all("holding ay" in m for _, m in held)
    assert "ay, omega_rr" in held[-1][1]
    assert "999 step(s) held inputs since the last message" in held[1][1]
