"""The campaign on Dask: a LocalCluster by default, any running scheduler with --scheduler.

Dask schedules, retries and moves the data; this module only cuts the runs into batches,
shows progress and gathers the replies. A worker that dies takes its batch with it and
Dask runs the batch again elsewhere (`RETRIES`); a run that fails inside a healthy bench
is a reply with its error, not a retry.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

from dask.distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from .bench import run_batch, run_kept
from .spec import RunSpec

#: Times Dask runs a batch again after its worker died.
RETRIES = 2
#: Runs per task at most: large enough that the bench's start-up is a few percent of a
#: batch (docs/campaigns.md), small enough to keep every worker busy to the end.
MAX_BATCH = 16


@dataclass
class Outcome:
    replies: dict[int, dict]
    #: True when Ctrl-C stopped the campaign before every run finished
    interrupted: bool


def batches(runs: list[RunSpec], workers: int) -> list[list[RunSpec]]:
    """About four batches per worker, at most MAX_BATCH runs each."""
    size = max(1, min(MAX_BATCH, math.ceil(len(runs) / (4 * max(1, workers)))))
    return [runs[k:k + size] for k in range(0, len(runs), size)]


def connect(workers: int, scheduler: str | None) -> tuple[Client, LocalCluster | None]:
    if scheduler:
        client = Client(scheduler, timeout="10s")
        return client, None
    # one single-threaded process per worker: the bench is one process per batch anyway,
    # and processes keep a crashing task from taking the others with it
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    return Client(cluster), cluster


def run_campaign(client: Client, workers: int, shared, runs: list[RunSpec],
                 timeout_per_run_s: float, step_s: float | None, progress: bool = True) -> Outcome:
    """Every run of `runs` (`shared`: the scattered `Bundle`); Ctrl-C stops early with what
    has finished."""
    futures = [
        client.submit(run_batch, shared, [r.request() for r in batch], timeout_per_run_s, step_s,
                      retries=RETRIES, pure=False)
        for batch in batches(runs, workers)
    ]
    replies: dict[int, dict] = {}
    interrupted = False
    bar = tqdm(total=len(runs), unit="run", disable=not progress, file=sys.stderr)
    try:
        for future, batch_replies in as_completed(futures, with_results=True, raise_errors=False):
            if future.status == "error":
                # the batch failed on every retry (its workers died): its runs are rows
                # with that error
                error = f"the batch failed on every worker it ran on: {future.exception()!r}"
                batch_replies = [{"id": r["id"], "error": error} for r in _requests_of(future, futures, runs, workers)]
            for reply in batch_replies:
                replies[reply["id"]] = reply
            bar.update(len(batch_replies))
    except KeyboardInterrupt:
        interrupted = True
        client.cancel(futures)
    finally:
        bar.close()
    return Outcome(replies, interrupted)


def time_series(client: Client, shared, runs: list[RunSpec], step_s: float | None) -> dict[int, bytes]:
    """The CSV time series of `runs`, each run again through `bench run` on the cluster."""
    futures = {run.id: client.submit(run_kept, shared, run.bench_run_args(), step_s, pure=False) for run in runs}
    return {run_id: future.result() for run_id, future in futures.items()}


def _requests_of(future, futures, runs: list[RunSpec], workers: int) -> list[dict]:
    index = futures.index(future)
    return [r.request() for r in batches(runs, workers)[index]]
