"""The campaign runner on Dask (campaign/, docs/campaigns.md): a CI-sized campaign on a
LocalCluster writes one Parquet row per run and the summary; its numbers are those of the
same runs through `bench run`; the same seed gives the same rows on 1 and 2 workers; a run
that fails is a row with its error; Ctrl-C keeps what finished."""

import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from vfo_campaign.spec import draw, load

ROOT = pathlib.Path(__file__).resolve().parents[2]
SSP = ROOT / "fmu" / "ObserverBench.ssp"
BENCH = ROOT / "target" / "release" / "bench"
CAMPAIGN = ROOT / "campaigns" / "dispersion.toml"
RUNS = 24


def campaign(out, *args, check=True):
    command = [sys.executable, "-m", "vfo_campaign", *map(str, args), "--out", str(out), "--quiet"]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=600)
    if check and done.returncode != 0:
        pytest.fail(f"campaign failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
    return done


@pytest.fixture(scope="module")
def two_workers(tmp_path_factory):
    if not BENCH.exists() or not SSP.exists():
        pytest.fail("the bench or the system is missing: run `cargo xtask fmu` and `cargo build --release -p bench`")
    out = tmp_path_factory.mktemp("w2")
    campaign(out, CAMPAIGN, "--runs", RUNS, "--workers", 2)
    return out


def table(out):
    return pq.read_table(out / "runs.parquet").sort_by("id")


def test_a_ci_campaign_writes_a_row_per_run_the_summary_plots_and_the_worst_series(two_workers):
    t = table(two_workers)
    assert t.num_rows == RUNS
    assert t.column("error").null_count == RUNS, [e for e in t.column("error").to_pylist() if e]
    summary = (two_workers / "summary.md").read_text()
    spec = load(CAMPAIGN, SSP)
    for choice in spec.scenarios:
        assert f"| {choice.id} |" in summary
    assert (two_workers / "coverage-vs-use.png").stat().st_size > 10_000
    assert (two_workers / "errors.png").stat().st_size > 10_000
    # the worst runs by coverage keep their time series
    coverage = dict(zip(t.column("id").to_pylist(), t.column("band_coverage_settled").to_pylist()))
    worst = min(coverage, key=lambda i: (coverage[i], i))
    kept = sorted((two_workers / "kept").glob("*.csv"))
    assert len(kept) == spec.keep.worst
    assert any(p.name.startswith(f"run{worst:05d}-") for p in kept)
    header = kept[0].read_text().splitlines()[0].split(",")
    assert "Observer.mu_lower" in header and "Plant.mu" in header


def test_the_rows_are_the_numbers_of_the_same_runs_through_bench_run(two_workers, tmp_path):
    t = table(two_workers).to_pylist()
    runs = draw(load(CAMPAIGN, SSP), RUNS, 1)
    for run in (runs[0], runs[7], runs[17]):
        row = t[run.id]
        for name in load(CAMPAIGN, SSP).dispersions:
            assert row[name.name] == run.set[name.name]
        metrics = tmp_path / f"run{run.id}.json"
        done = subprocess.run([str(BENCH), *run.bench_run_args(), "--no-plot", "--out", str(tmp_path),
                               "--metrics", str(metrics)], cwd=ROOT, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        [entry] = json.loads(metrics.read_text())
        assert entry["scenario"] == row["scenario"]
        for key, value in entry["metrics"].items():
            if key == "band_width_by_use":
                assert [row[f"band_width_use_{c}"] for c in (0.3, 0.5, 0.7, 0.9, 1.0)] == value
            else:
                assert row[key] == value, f"run {run.id} {key}: {row[key]} vs bench run {value}"


def test_the_same_seed_gives_the_same_rows_on_one_and_two_workers(two_workers, tmp_path):
    campaign(tmp_path, CAMPAIGN, "--runs", RUNS, "--workers", 1, "--no-plot")
    assert table(tmp_path).equals(table(two_workers))


def test_the_same_campaign_runs_on_a_running_dask_cluster(two_workers, tmp_path):
    # a scheduler and two worker processes started as a user starts them, from another
    # directory: the workers get the bench, the system and the scenarios from the client
    bin_dir = pathlib.Path(sys.executable).parent
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    scheduler = subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--port", str(port), "--dashboard-address", ":0"],
                                 cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([str(bin_dir / "dask"), "worker", f"tcp://127.0.0.1:{port}", "--nworkers", "2",
                               "--nthreads", "1"], cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        campaign(tmp_path / "out", CAMPAIGN, "--runs", RUNS, "--workers", 2, "--scheduler", f"tcp://127.0.0.1:{port}",
                 "--no-plot")
        assert table(tmp_path / "out").equals(table(two_workers))
    finally:
        worker.terminate()
        scheduler.terminate()
        worker.wait(timeout=30)
        scheduler.wait(timeout=30)


def test_a_worker_that_dies_has_its_batch_run_again(two_workers, tmp_path):
    marker = tmp_path / "died"
    command = [sys.executable, "-m", "vfo_campaign", str(CAMPAIGN), "--runs", str(RUNS), "--workers", "2",
               "--out", str(tmp_path / "out"), "--quiet", "--no-plot"]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=600,
                          env={**os.environ, "VFO_CAMPAIGN_TEST_DIE_ONCE": str(marker)})
    assert done.returncode == 0, done.stderr
    assert marker.exists(), "no worker died: the test did not test anything"
    assert table(tmp_path / "out").equals(table(two_workers))


def test_a_failing_run_is_a_row_with_its_error_and_the_campaign_goes_on(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\nruns = 4\n[[scenario]]\nid = "5.1"\n[[scenario]]\nid = "no-such-scenario"\n')
    done = campaign(tmp_path / "out", bad, "--workers", 2, "--no-plot")
    t = table(tmp_path / "out").to_pylist()
    assert [r["error"] is None for r in t] == [True, False, True, False], done.stdout
    assert "no-such-scenario" in t[1]["error"]
    assert "Failed runs" in (tmp_path / "out" / "summary.md").read_text()
    # a run that takes too long fails with a timeout, the others are unaffected
    done = campaign(tmp_path / "slow", CAMPAIGN, "--runs", 2, "--workers", 1, "--timeout", 0.01, "--no-plot")
    assert all("timeout" in r["error"] for r in table(tmp_path / "slow").to_pylist())


def test_a_campaign_file_with_an_error_is_refused_with_a_sentence(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[scenario]]\nid = "5.1"\n[dispersion]\n"Plant.mass" = { sigma = -3.0 }\n')
    done = campaign(tmp_path / "out", bad, check=False)
    assert done.returncode == 2
    assert "Plant.mass" in done.stderr and "standard deviation" in done.stderr
    done = campaign(tmp_path / "out", bad, "--runs", 0, check=False)
    assert done.returncode == 2 and "--runs" in done.stderr
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    done = campaign(tmp_path / "out", CAMPAIGN, "--runs", 2, "--scheduler", f"tcp://127.0.0.1:{port}", check=False)
    assert done.returncode == 2 and "cannot reach the Dask scheduler" in done.stderr, done.stderr


def test_ctrl_c_writes_what_has_finished(tmp_path):
    command = [sys.executable, "-m", "vfo_campaign", str(CAMPAIGN), "--runs", "400", "--workers", "2",
               "--out", str(tmp_path), "--quiet", "--no-plot"]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # the dashboard line comes once the cluster runs; 400 runs take a minute on 2 workers
    seen = []
    for line in process.stderr:
        seen.append(line)
        if "dashboard" in line:
            break
    time.sleep(8.0)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    stderr = "".join(seen) + stderr
    assert process.returncode == 130, stderr
    rows = table(tmp_path).num_rows
    assert 0 < rows < 400, stdout
    assert "interrupted" in (tmp_path / "summary.md").read_text()
