"""VehiclePlant sensor noise through the FMU: the same seed gives the same run bit for bit,
in two instances and across a serialized-state restart; another seed gives another run."""

import pytest

from conftest import Harness

NOISY = {"noisePeakFraction": 0.03, "noiseYawRatePeak": 0.002}


@pytest.fixture
def plant(tmp_path):
    return Harness("VehiclePlant", tmp_path)


def noisy_instance(h, seed, name="plant"):
    fmu = h.instantiate(logging_on=False, instance_name=name)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([h.vr(n) for n in NOISY], list(NOISY.values()))
    fmu.setInteger([h.vr("noiseSeed")], [seed])
    h.set_inputs(fmu, 0.0)
    fmu.exitInitializationMode()
    return fmu


def test_same_seed_same_bits_other_seed_other_bits(plant):
    a, b, c = noisy_instance(plant, 7, "a"), noisy_instance(plant, 7, "b"), noisy_instance(plant, 8, "c")
    ra, rb, rc = (plant.run(f, 0.0, 0.5, 0.001) for f in (a, b, c))
    assert ra == rb
    assert ra != rc
    ay = plant.variables("output").index(plant.vars["ay"])
    assert len({row[ay] for row in ra[-100:]}) > 50  # the noise is really on
    for f in (a, b, c):
        f.freeInstance()


def test_noise_continues_identically_after_a_serialized_restart(plant):
    a = noisy_instance(plant, 11, "a")
    plant.run(a, 0.0, 1.0, 0.001)
    saved = a.getFMUstate()
    blob = a.serializeFMUstate(saved)
    a.freeFMUstate(saved)
    reference = plant.run(a, 1.0, 1.5, 0.001)
    b = noisy_instance(plant, 11, "b")
    state = b.deSerializeFMUstate(blob)
    b.setFMUstate(state)
    assert plant.run(b, 1.0, 1.5, 0.001) == reference
    b.freeFMUstate(state)
    a.freeInstance()
    b.freeInstance()
