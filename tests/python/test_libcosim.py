"""A second, independent importer: DNV's libcosim (libcosimpy, built on the FMI Library)
loads each FMU, and couples plant and observer by name the way a co-simulation bench does."""

import math

import pytest

from conftest import FMUS, SENSORS, fmu_path

libcosim = pytest.importorskip("libcosimpy.CosimExecution", reason="libcosimpy is in tests/python/requirements.txt")
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

NS = 1_000_000_000
log_output_level(CosimLogLevel.ERROR)


def add(execution, name):
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(fmu_path(name)), instance_name=name))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(slave_index=index)}
    return index, refs


@pytest.mark.parametrize("name", FMUS)
def test_each_fmu_runs_in_libcosim(name):
    execution = CosimExecution.from_step_size(step_size=NS // 1000)
    index, refs = add(execution, name)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.simulate_until(target_time=2 * NS)
    outputs = [r for n, r in refs.items() if n in ("vx", "vx_est", "mu_est", "ax")]
    assert all(math.isfinite(x) for x in observer.last_real_values(slave_index=index, variable_references=outputs))


def test_plant_and_observer_coupled_in_libcosim():
    execution = CosimExecution.from_step_size(step_size=NS // 1000)
    plant, p = add(execution, "VehiclePlant")
    obs, o = add(execution, "VelocityFrictionObserver")
    for name in SENSORS:
        status = execution.connect_real_variables(
            output_slave_index=plant, output_variable_reference=p[name], input_slave_index=obs, input_variable_reference=o[name]
        )
        assert status == 0  # libcosim's C convention: 0 is success
    execution.real_initial_value(slave_index=plant, variable_reference=p["steeringWheelAngle"], value=math.radians(80.0))
    last = CosimObserver.create_last_value()
    execution.add_observer(observer=last)
    assert execution.simulate_until(target_time=6 * NS)
    vx, vy, mu = last.last_real_values(slave_index=plant, variable_references=[p["vx"], p["vy"], p["mu"]])
    vx_est, vy_est, lower, upper = last.last_real_values(
        slave_index=obs, variable_references=[o["vx_est"], o["vy_est"], o["mu_lower"], o["mu_upper"]]
    )
    assert abs(vx_est - vx) < 0.3
    assert abs(vy_est - vy) < 0.5
    assert lower <= mu <= upper
