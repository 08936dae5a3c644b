"""fmpy.simulate_fmu on the observer FMU, fed with the paper's scenario 5.2 (80 deg
steering-wheel step at 80 km/h, mu 0.85) as tabulated sensor signals, against the observer
core run directly on the very inputs the FMU received (target/release/observer-replay)."""

import csv
import subprocess

import numpy as np
from fmpy import simulate_fmu

from conftest import H, OBSERVER_OUTPUTS as OUTPUTS, ROOT, SENSORS, STOP_5_2 as STOP, fmu_path


def test_plant_scenario_5_2_is_a_plausible_turn(scenario_5_2):
    p = scenario_5_2
    late = p["time"] > 4.0
    assert 5.0 < np.mean(p["ay"][late]) < 9.0  # B-class car on dry road, 80 deg at 80 km/h
    slip = np.degrees(np.arctan2(p["vy"], p["vx"]))
    assert -16.0 < np.min(slip) < -3.0  # right-hand body slip in a left turn; soft Cy makes it large
    assert all(np.isfinite(p["vx"]))


def test_fmu_outputs_match_the_core_to_1e_12(scenario_5_2, tmp_path):
    p = scenario_5_2
    table = np.array([tuple([row["time"]] + [row[s] for s in SENSORS]) for row in p], dtype=[("time", float)] + [(s, float) for s in SENSORS])
    result = simulate_fmu(str(fmu_path("VelocityFrictionObserver")), stop_time=STOP, step_size=H, output_interval=H, input=table, output=SENSORS + OUTPUTS)
    for name in OUTPUTS:
        assert np.all(np.isfinite(result[name].astype(float))), name

    # The inputs the FMU held over each step are those fmpy recorded at the step's end.
    inputs = tmp_path / "inputs.csv"
    with open(inputs, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + SENSORS)
        for row in result:
            w.writerow([repr(float(row["time"]))] + [repr(float(row[s])) for s in SENSORS])
    replay = ROOT / "target" / "release" / "observer-replay"
    assert replay.exists(), "build it with cargo build --release (cargo xtask test does)"
    out = tmp_path / "core.csv"
    subprocess.run([str(replay), str(inputs), str(out)], check=True)
    with open(out) as f:
        core = list(csv.DictReader(f))
    assert len(core) == len(result) - 1
    worst = 0.0
    for fmu_row, core_row in zip(result[1:], core):
        assert float(core_row["time"]) == float(fmu_row["time"])
        for name in OUTPUTS:
            a, b = float(fmu_row[name]), float(core_row[name])
            worst = max(worst, abs(a - b) / max(1.0, abs(b)))
    assert worst <= 1e-12, worst
    # the outputs at the start time are already an estimate (seeded at initialization)
    assert abs(result["vx_est"][0] - p["vx"][0]) < 0.1
    # and the estimate is sane: vx within 0.5 m/s of the truth at the end
    assert abs(result["vx_est"][-1] - p["vx"][-1]) < 0.5
