"""The observer's declared car-parameter errors through fmpy: a negative one is refused with
a message naming it, and the deprecated Cy overrides CyFront and CyRear."""

import pytest
from fmpy.fmi1 import FMICallException

from conftest import Harness

UNCERTAINTIES = [
    "uncertaintyCyFront",
    "uncertaintyCyRear",
    "uncertaintyTireShape",
    "uncertaintyMass",
    "uncertaintyYawInertia",
    "uncertaintyCgPosition",
]


@pytest.fixture
def observer(tmp_path):
    return Harness("VelocityFrictionObserver", tmp_path)


@pytest.mark.parametrize("name", UNCERTAINTIES)
def test_a_negative_uncertainty_is_an_error_naming_the_parameter(observer, name):
    fmu = observer.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.setReal([observer.vr(name)], [-0.1])
    assert any(name in m for m in fmu.log.errors()), fmu.log.errors()
    # nothing changed: the instance initializes with the declared default
    assert fmu.getReal([observer.vr(name)])[0] == float(observer.vars[name].start)
    observer.set_inputs(fmu, 0.0)
    fmu.exitInitializationMode()
    fmu.freeInstance()


def run_turn(observer, **params):
    fmu = observer.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in params.items():
        fmu.setReal([observer.vr(name)], [value])
    observer.set_inputs(fmu, 0.0)
    fmu.exitInitializationMode()
    rows = observer.run(fmu, 0.0, 2.0, 0.001)
    fmu.freeInstance()
    return rows[-1]


def test_the_deprecated_cy_sets_both_axles(observer):
    alias = run_turn(observer, Cy=23000.0)
    both = run_turn(observer, CyFront=23000.0, CyRear=23000.0)
    front_only = run_turn(observer, CyFront=23000.0)
    assert alias == both
    assert alias != front_only


def test_the_declared_uncertainties_reach_the_estimator(observer):
    plain = run_turn(observer, **{name: 0.0 for name in UNCERTAINTIES})
    considered = run_turn(observer)
    # the estimates differ once the filter considers the car's errors
    assert plain != considered
