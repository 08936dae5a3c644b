"""An fmpy-driven run of both packaged FMUs, to be run under valgrind memcheck (not a
pytest test: valgrind makes it take a minute). fmpy extracts each .fmu, dlopens the .so,
instantiates, initializes, steps, saves and restores a serialized state, terminates and
frees the instance. See docs/performance.md ("Memory") for the command and the result.
"""
import sys

import fmpy
import numpy as np
from fmpy.fmi2 import FMU2Slave
from fmpy import read_model_description


def run(path, stop_s=1.0, h_s=1e-3):
    md = read_model_description(path)
    unzipdir = fmpy.extract(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="memcheck")
    fmu.instantiate(loggingOn=False)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    reals = [v.valueReference for v in md.modelVariables if v.type == "Real"]
    t = 0.0
    state = None
    for k in range(int(stop_s / h_s)):
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h_s)
        t += h_s
        if k == 100:
            saved = fmu.getFMUstate()
            state = fmu.serializeFMUstate(saved)
            fmu.freeFMUstate(saved)
    values = fmu.getReal(reals)
    restored = fmu.deSerializeFMUstate(state)
    fmu.setFMUstate(restored)
    fmu.freeFMUstate(restored)
    fmu.terminate()
    fmu.freeInstance()
    assert all(np.isfinite(values)), values
    # And the high-level path with an input table.
    fmpy.simulate_fmu(path, stop_time=0.2, step_size=h_s)
    print(path, "ok")


if __name__ == "__main__":
    for p in sys.argv[1:]:
        run(p)
