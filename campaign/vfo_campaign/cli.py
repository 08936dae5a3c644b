"""`python -m vfo_campaign` (what `cargo xtask campaign` runs)."""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import time
from pathlib import Path

from .bench import Bundle
from .results import plots, rows, summary, write_parquet
from .runner import connect, run_campaign, time_series
from .spec import CampaignError, draw, load


def parse(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="cargo xtask campaign",
        description="Run a validation campaign (a TOML file: scenarios, dispersions, faults, seeds) "
        "through the Rust bench on Dask; one Parquet row per run.",
    )
    p.add_argument("campaign", nargs="?", default="campaigns/dispersion.toml", type=Path,
                   help="the campaign file (default: campaigns/dispersion.toml)")
    p.add_argument("--runs", type=int, help="number of runs (default: the file's `runs`)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="worker processes of the LocalCluster (default: the cores)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786 "
                   "(then --workers only sizes the batches)")
    p.add_argument("--out", type=Path, default=Path("results/campaign"), help="output directory")
    p.add_argument("--seed", type=int, help="seed of the draws (default: the file's `seed`)")
    p.add_argument("--timeout", type=float, default=120.0, help="seconds a run may take before it fails")
    p.add_argument("--step", type=float, help="communication step [s] (default: the bench's 1 ms)")
    p.add_argument("--no-plot", action="store_true", help="skip the plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--bench", type=Path, default=Path("target/release/bench"), help="the bench executable")
    p.add_argument("--ssp", type=Path, default=Path("fmu/ObserverBench.ssp"), help="the system to simulate")
    p.add_argument("--scenario-dir", type=Path, default=Path("scenarios"), help="the scenario files")
    args = p.parse_args(argv)
    if args.runs is not None and args.runs < 1:
        p.error("--runs must be >= 1")
    if args.workers < 1:
        p.error("--workers must be >= 1")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse(sys.argv[1:] if argv is None else argv)
    for what, path in (("bench executable", args.bench), ("system file", args.ssp), ("scenario directory", args.scenario_dir)):
        if not path.exists():
            print(f"campaign: error: the {what} {path} does not exist (cargo xtask campaign builds it)", file=sys.stderr)
            return 2
    try:
        campaign = load(args.campaign, args.ssp)
    except CampaignError as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 2
    if args.seed is not None:
        campaign.seed = args.seed
    n = args.runs or campaign.runs
    runs = draw(campaign, n, campaign.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    bundle = Bundle.pack(args.bench, args.ssp, args.scenario_dir)
    started = time.monotonic()
    try:
        client, cluster = connect(args.workers, args.scheduler)
    except (OSError, TimeoutError) as e:
        print(f"campaign: error: cannot reach the Dask scheduler at {args.scheduler}: {e}", file=sys.stderr)
        return 2
    try:
        print(f"campaign {campaign.name}: {n} runs, seed {campaign.seed}, dashboard {client.dashboard_link}",
              file=sys.stderr)
        shared = client.scatter(bundle, broadcast=True)
        outcome = run_campaign(client, args.workers, shared, runs, args.timeout, args.step,
                               progress=not args.quiet)
        table_rows = rows(runs, outcome.replies, campaign)
        if campaign.keep and not outcome.interrupted:
            worst = _worst(runs, table_rows, campaign.keep)
            if worst:
                kept = time_series(client, shared, worst, args.step)
                folder = args.out / "kept"
                folder.mkdir(exist_ok=True)
                for run in worst:
                    (folder / f"run{run.id:05d}-{run.scenario}.csv").write_bytes(kept[run.id])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall_s = time.monotonic() - started
    write_parquet(args.out / "runs.parquet", table_rows)
    where = f"scheduler {args.scheduler}" if args.scheduler else f"LocalCluster of {args.workers} workers"
    command = "cargo xtask campaign " + shlex.join(sys.argv[1:] if argv is None else argv)
    # the bench's own time per run against the workers' time: what Dask, the batches and the
    # process starts cost
    busy_s = sum(r.get("wall_s", 0.0) for r in outcome.replies.values())
    where += f"; the runs' own time {busy_s:.1f} s, {100 * busy_s / (wall_s * args.workers):.0f} % of the workers' time"
    (args.out / "summary.md").write_text(summary(campaign, table_rows, n, outcome.interrupted, command, wall_s, where))
    written = [args.out / "runs.parquet", args.out / "summary.md"]
    if not args.no_plot and table_rows:
        written += plots(args.out, table_rows)
    for path in written:
        print(f"wrote {path}")
    failed = sum(1 for r in table_rows if r["error"] is not None)
    print(f"{len(table_rows)} runs, {failed} failed, {wall_s:.1f} s")
    return 130 if outcome.interrupted else 0


def _worst(runs, table_rows, keep):
    """The runs to keep the time series of: the worst by keep.metric."""
    good = [r for r in table_rows if r["error"] is None]
    if good and keep.metric not in good[0]:
        known = ", ".join(k for k in good[0] if k not in ("id", "scenario", "error"))
        print(f"campaign: warning: [keep] metric {keep.metric!r} is not a column (known: {known}); "
              "no time series kept", file=sys.stderr)
        return []
    scored = [r for r in good if r[keep.metric] is not None]
    scored.sort(key=lambda r: (r[keep.metric] if keep.lowest else -r[keep.metric], r["id"]))
    wanted = {r["id"] for r in scored[: keep.worst]}
    return [run for run in runs if run.id in wanted]
