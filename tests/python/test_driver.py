"""The ScenarioDriver FMU from fmpy: it plays every scenario file exactly as written, checked
against an independent re-implementation of the scenario signals (crates/scenario/src/signal.rs,
the same arithmetic, so the same bits), chosen by number or by file, mirrored or not."""

import math
import pathlib
import tomllib

import pytest
from fmpy.fmi1 import FMICallException

from conftest import UNITS, Harness

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
OUTPUTS = {
    "steeringWheelAngle": 0.0,
    "mu_road": 0.85,
    "speedSetpoint": 80 / 3.6,
    "brakeTorqueCommand": 0.0,
    "mu_road_left": -1.0,
    "mu_road_right": -1.0,
    "roadBank": 0.0,
    "roadGrade": 0.0,
}
# a mirrored scenario plays each side's road on the other side
OTHER_SIDE = {"mu_road_left": "mu_road_right", "mu_road_right": "mu_road_left"}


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


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    return Harness("ScenarioDriver", tmp_path_factory.mktemp("driver"))


def play(driver, number=None, file=None, mirror=False, seconds=None, h=1e-3):
    fmu = driver.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    if number is not None:
        fmu.setInteger([driver.vr("scenarioNumber")], [number])
    if file is not None:
        fmu.setString([driver.vr("scenarioFile")], [str(file)])
    fmu.setBoolean([driver.vr("mirror")], [mirror])
    fmu.exitInitializationMode()
    vrs = [driver.vr(n) for n in OUTPUTS]
    duration, onset = fmu.getReal([driver.vr("scenarioDuration"), driver.vr("scenarioOnset")])
    rows = [(0.0, fmu.getReal(vrs))]
    t = 0.0
    for k in range(round((seconds or duration) / h)):
        t = k * h
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        rows.append((t + h, fmu.getReal(vrs)))
    fmu.terminate()
    fmu.freeInstance()
    return rows, (duration, onset)


@pytest.mark.parametrize("file", SCENARIOS, ids=[f.stem for f in SCENARIOS])
def test_every_scenario_is_played_as_written(driver, file):
    scenario = tomllib.loads(file.read_text())
    for mirror in (False, True):
        rows, (duration, onset) = play(driver, file=file, mirror=mirror)
        assert (duration, onset) == (scenario["duration"], scenario["onset"])
        expected = {}
        for name, default in OUTPUTS.items():
            spec = scenario["inputs"].get(OTHER_SIDE.get(name, name) if mirror else name)
            sign = -1.0 if mirror and name in ("steeringWheelAngle", "roadBank") else 1.0
            expected[name] = signal(spec, sign) if spec else (lambda t, d=default: d)
        for t, values in rows:
            for (name, f), value in zip(expected.items(), values):
                # exact but for a sine: the driver takes it from crates/elementary (the same
                # bits on every platform), Python from the system's libm: within 2 ulp of it,
                # and near a zero of the sine within 1e-15 of the amplitude
                assert value == pytest.approx(f(t), rel=1e-15, abs=1e-15), (
                    f"{file.stem} mirror={mirror} {name} at t = {t}: {value} != {f(t)}"
                )


def test_a_built_in_number_plays_the_same_as_its_file(driver):
    for file in SCENARIOS:
        number = tomllib.loads(file.read_text())["number"]
        assert play(driver, number=number, seconds=2.0) == play(driver, file=file, seconds=2.0), file.stem


def test_the_default_is_the_j_turn(driver):
    rows, (duration, _) = play(driver, seconds=2.0)
    assert duration == 10.0 and rows[-1][1][0] == pytest.approx(math.radians(80.0))


def test_a_bad_choice_is_an_error_that_says_why(driver):
    fmu = driver.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException):  # the XML bounds it to the built-in numbers
        fmu.setInteger([driver.vr("scenarioNumber")], [42])
    assert any("scenarioNumber" in m and "42" in m for m in fmu.log.errors()), fmu.log.errors()
    fmu.setString([driver.vr("scenarioFile")], ["/nowhere/turn.toml"])
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert any("/nowhere/turn.toml" in m for m in fmu.log.errors()), fmu.log.errors()
    fmu.freeInstance()
