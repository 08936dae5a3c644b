"""What a Dask task does: run a batch of runs through the Rust bench (`bench batch`).

The bench, the system file and the scenario files travel to the workers as one bundle of
bytes (Dask moves it, once per worker); a worker unpacks it into a cache directory named by
its hash, so a cluster needs nothing installed but Python and these packages. The bench
runs each batch in one process: its start-up (opening the SSP, loading three FMUs) is paid
once per batch, not per run (docs/campaigns.md has the measured overhead).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import subprocess
import tarfile
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Bundle:
    """The bench executable, the SSP and the scenario directory as a tar archive."""

    digest: str
    data: bytes

    @staticmethod
    def pack(bench: Path, ssp: Path, scenario_dir: Path) -> Bundle:
        buffer = io.BytesIO()
        with tarfile.open(fileobj=buffer, mode="w:gz") as tar:
            tar.add(bench, arcname="bench")
            tar.add(ssp, arcname="system.ssp")
            tar.add(scenario_dir, arcname="scenarios")
        data = buffer.getvalue()
        return Bundle(hashlib.sha256(data).hexdigest()[:16], data)

    def unpacked(self) -> Path:
        """The bundle's directory on this machine, unpacked once (safe across processes)."""
        root = Path(tempfile.gettempdir()) / f"vfo-campaign-{self.digest}"
        if (root / "ready").exists():
            return root
        staging = Path(tempfile.mkdtemp(prefix=f"vfo-campaign-{self.digest}-"))
        with tarfile.open(fileobj=io.BytesIO(self.data), mode="r:gz") as tar:
            # the safe extraction filter exists from Python 3.11.4 on; the bundle is our own
            if hasattr(tarfile, "data_filter"):
                tar.extractall(staging, filter="data")
            else:
                tar.extractall(staging)
        os.chmod(staging / "bench", 0o755)
        (staging / "ready").touch()
        try:
            staging.rename(root)
        except OSError:
            # another worker process got there first: use its copy
            shutil.rmtree(staging, ignore_errors=True)
        return root


def _command(root: Path, args: list[str], step_s: float | None) -> list[str]:
    command = [str(root / "bench"), *args, "--ssp", str(root / "system.ssp"),
               "--scenario-dir", str(root / "scenarios"), "--no-plot"]
    if step_s is not None:
        command += ["--step", repr(step_s)]
    return command


def run_batch(bundle: Bundle, requests: list[dict], timeout_per_run_s: float,
              step_s: float | None = None) -> list[dict]:
    """One reply per request: {"id", "metrics", "wall_s"} or {"id", "error"}. A run that
    fails, a batch that times out or a bench that dies leave rows with their error."""
    _die_once_for_the_test()
    root = bundle.unpacked()
    text = "".join(json.dumps(r) + "\n" for r in requests)
    with tempfile.TemporaryDirectory(prefix="vfo-batch-") as out:
        command = _command(root, ["batch", "--out", out], step_s)
        with subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) as process:
            timeout = timeout_per_run_s * len(requests)
            try:
                stdout, stderr = process.communicate(text, timeout=timeout)
                failure = None if process.returncode == 0 else \
                    f"the bench exited with {process.returncode}: {stderr.strip()[-500:]}"
            except subprocess.TimeoutExpired:
                process.kill()
                stdout, _ = process.communicate()
                failure = f"timeout: the batch took longer than {timeout:.0f} s"
    replies = {}
    for line in stdout.splitlines():
        reply = json.loads(line)
        if reply.get("id") is not None:
            replies[reply["id"]] = reply
    return [replies.get(r["id"]) or {"id": r["id"], "error": failure or "the bench gave no reply"}
            for r in requests]


def _die_once_for_the_test() -> None:
    """`tests/python/test_campaign.py` checks that Dask runs a batch again when its worker
    dies: with VFO_CAMPAIGN_TEST_DIE_ONCE naming a file that does not exist yet, the first
    batch creates it and kills its worker process."""
    marker = os.environ.get("VFO_CAMPAIGN_TEST_DIE_ONCE")
    if marker:
        try:
            with open(marker, "x"):
                pass
        except FileExistsError:
            return
        os._exit(1)


def run_kept(bundle: Bundle, args: list[str], step_s: float | None = None) -> bytes:
    """One run through `bench run` (its time series): the CSV's bytes."""
    root = bundle.unpacked()
    with tempfile.TemporaryDirectory(prefix="vfo-kept-") as out:
        command = _command(root, [*args, "--out", out], step_s)
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"bench run failed: {done.stderr.strip()[-500:]}")
        csvs = sorted(Path(out).rglob("*.csv"))
        if len(csvs) != 1:
            raise RuntimeError(f"bench run wrote {len(csvs)} CSV files, expected 1")
        return csvs[0].read_bytes()
