"""A second, independent importer: DNV's libcosim (libcosimpy, built on the FMI Library)
loads each FMU, and couples plant and observer by name the way a co-simulation bench does."""

import math

import numpy as np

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


def test_each_side_s_friction_on_split_mu_in_libcosim():
    """An ABS stop on split mu (left 0.85, right 0.3) from 100 km/h, the brake stepped to
    3000 N m on every wheel after 1 s of driving (libcosim's override manipulator), plant and
    observer coupled by libcosim: each side's band holds the plant's friction under that
    side's wheels at every 0.1 s of the stop, and each side's estimate is within 0.05 of it
    from 0.5 s after the brake on."""
    from libcosimpy.CosimManipulator import CosimManipulator

    execution = CosimExecution.from_step_size(step_size=NS // 1000)
    plant, p = add(execution, "VehiclePlant")
    obs, o = add(execution, "VelocityFrictionObserver")
    for name in SENSORS:
        assert execution.connect_real_variables(
            output_slave_index=plant, output_variable_reference=p[name], input_slave_index=obs, input_variable_reference=o[name]
        ) == 0
    for name, value in [("initialSpeed", 100 / 3.6), ("speedSetpoint", 100 / 3.6), ("absSlipOverPeak", 1.1),
                        ("mu_road_left", 0.85), ("mu_road_right", 0.3)]:
        execution.real_initial_value(slave_index=plant, variable_reference=p[name], value=value)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator=manipulator)
    last = CosimObserver.create_last_value()
    execution.add_observer(observer=last)
    assert execution.simulate_until(target_time=NS)
    manipulator.slave_real_values(slave_index=plant, variable_references=[p["speedSetpoint"], p["brakeTorqueCommand"]],
                                  values=[0.0, 3000.0])
    sides = [("mu_left", "mu_est_left", "mu_lower_left", "mu_upper_left"),
             ("mu_right", "mu_est_right", "mu_lower_right", "mu_upper_right")]
    for k in range(11, 41):
        assert execution.simulate_until(target_time=k * NS // 10)
        for truth, est, lo, up in sides:
            (mu,) = last.last_real_values(slave_index=plant, variable_references=[p[truth]])
            mu_est, lower, upper = last.last_real_values(slave_index=obs, variable_references=[o[est], o[lo], o[up]])
            assert lower <= mu <= upper, (k, truth, lower, mu, upper)
            if k >= 15:
                assert abs(mu_est - mu) <= 0.05, (k, truth, mu_est, mu)


def cosim_ssp_run(ssp, names, seconds, initial=()):
    """Runs fmu/ObserverBench.ssp in libcosim from its own SSD; `initial` = (component,
    variable, value) set before the start. Returns {"Component.variable": np.array} per step."""
    execution = CosimExecution.from_ssp_file(ssp_path=str(ssp), step_size=NS // 1000)
    refs = {}
    for name in set(names) | {f"{c}.{v}" for c, v, _ in initial}:
        component, variable = name.split(".", 1)
        index = execution.slave_index_from_instance_name(component)
        by_name = {v.name.decode(): v.reference for v in execution.slave_variables(slave_index=index)}
        refs[name] = (index, by_name[variable])
    for component, variable, value in initial:
        index, ref = refs[f"{component}.{variable}"]
        if isinstance(value, int):
            execution.integer_initial_value(slave_index=index, variable_reference=ref, value=value)
        else:
            execution.real_initial_value(slave_index=index, variable_reference=ref, value=value)
    last = CosimObserver.create_last_value()
    execution.add_observer(observer=last)
    rows = []
    for _ in range(round(seconds * 1000)):
        assert execution.step(step_count=1)
        rows.append([last.last_real_values(slave_index=refs[n][0], variable_references=[refs[n][1]])[0] for n in names])
    data = np.array(rows)
    return {n: data[:, i] for i, n in enumerate(names)}


def test_libcosim_runs_the_closed_ssp_as_the_bench_does(tmp_path):
    """libcosim reads the SSD itself (its bindings, its OSP step annotation) and runs the
    default scenario. Its master is ours (connections propagated in initialization, Jacobi
    steps), so the runs agree to rounding once the one binding libcosim cannot apply is
    matched: it does not load FMI 2.0 Enumeration variables, so the observer's tireCurve
    stays at its default (1, the paper's curve); measured difference 1e-13."""
    from test_bench import BENCH, SCENARIOS, SSP, rust_run

    names = ["Plant.vx", "Plant.vy", "Plant.mu", "Observer.mu_est", "Observer.vy_est", "Observer.mu_lower", "Observer.mu_upper"]
    cosim = cosim_ssp_run(SSP, names, 10.0)
    assert np.all(cosim["Plant.mu"] == 0.85)
    assert abs(cosim["Plant.vx"][0] - 22.2) < 0.05
    assert abs(cosim["Observer.mu_est"][-1] - 0.5) > 0.2
    rust = rust_run(BENCH, tmp_path, SCENARIOS / "5.4-j-turn.toml", "extended", 10.0, extra=["--set", "Observer.tireCurve=1"])
    for name in names:
        diff = np.max(np.abs(cosim[name] - rust[name][1:]))
        print(f"libcosim vs bench, J-turn 10 s: max |diff| {name} = {diff:.3g}")  # docs/ssp.md
        assert diff < 1e-9, f"{name}: libcosim and the bench differ by {diff}"


def test_libcosim_runs_another_scenario_from_its_parameter_file():
    """The scenario SSV's values, set as initial values: the driver plays 5.3 (mu 0.3)."""
    from fmpy.ssp.ssd import read_ssv
    from test_bench import SSP

    initial = []
    for p in read_ssv(str(SSP), resource="resources/scenarios/5.3.ssv").parameters:
        component, variable = p.name.split(".", 1)
        initial.append((component, variable, int(p.value) if p.type == "Integer" else float(p.value)))
    run = cosim_ssp_run(SSP, ["Driver.mu_road", "Plant.mu", "Plant.vx"], 1.0, initial)
    assert np.all(run["Driver.mu_road"] == 0.3) and run["Plant.mu"][-1] == 0.3
