"""A campaign's results: one Parquet row per run, a Markdown summary and plots.

The rows hold what was drawn and what was measured, never timings: the same seed gives the
same file whatever the number of workers (`tests/python/test_campaign.py` checks it).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from .spec import Campaign, RunSpec

#: The bench's friction-use bins of `band_width_by_use` (crates/bench/src/metrics.rs).
USE_BINS = (0.3, 0.5, 0.7, 0.9, 1.0)


def _flat_metrics(metrics: dict) -> dict:
    out = {}
    for key, value in metrics.items():
        if key == "band_width_by_use":
            for centre, width in zip(USE_BINS, value):
                out[f"band_width_use_{centre}"] = width
        else:
            out[key] = value
    return out


def rows(runs: list[RunSpec], replies: dict[int, dict], campaign: Campaign) -> list[dict]:
    """One row per run that has a reply, in run order."""
    dispersed = [d.name for d in campaign.dispersions]
    out = []
    for run in runs:
        reply = replies.get(run.id)
        if reply is None:
            continue
        row = {
            "id": run.id,
            # the bench's id of the scenario the request named (by id, file stem or path)
            "scenario": reply.get("scenario", run.scenario),
            "mode": run.mode,
            "mu_init": run.mu_init,
            "mirror": run.mirror,
            "fault": run.fault,
            "noise_seed": run.noise_seed,
            "max_sigmas": max((abs(z) for z in run.z.values()), default=0.0),
        }
        for name in dispersed:
            row[name] = float(run.set[name])
        row["error"] = reply.get("error")
        row.update(_flat_metrics(reply.get("metrics") or {}))
        out.append(row)
    return out


def write_parquet(path: Path, table_rows: list[dict]) -> pa.Table:
    # a failed run has no metrics: its columns are null there, typed by the other rows
    keys: list[str] = []
    for row in table_rows:
        keys += [k for k in row if k not in keys]
    table = pa.Table.from_pylist([{k: row.get(k) for k in keys} for row in table_rows])
    pq.write_table(table, path)
    return table


def _quantile(values: list[float], q: float) -> float:
    return float(np.quantile(values, q)) if values else math.nan


def _fmt(x: float | None, digits: int = 3) -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def summary(campaign: Campaign, table_rows: list[dict], total: int, interrupted: bool,
            command: str, wall_s: float, workers: str) -> str:
    lines = [
        f"# Campaign `{campaign.name}`",
        "",
        f"`{command}`: {len(table_rows)} of {total} runs"
        + (" (interrupted: the rows that finished)" if interrupted else "")
        + f", seed {campaign.seed}, {workers}, {wall_s:.1f} s wall.",
        "",
        "Coverage: share of the samples from 0.5 s after the onset with mu_lower <= mu <= "
        "mu_upper. t(±0.05): seconds from the onset until |mu_est - mu| <= 0.05 for good "
        "(never: the runs that do not get there).",
        "",
        "| scenario | runs | errors | coverage lowest | 5th pct | median | t(±0.05) median | never | "
        "|final mu error| median | RMSE vy median | max |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for scenario in dict.fromkeys(r["scenario"] for r in table_rows):
        group = [r for r in table_rows if r["scenario"] == scenario]
        good = [r for r in group if r["error"] is None]
        coverage = [r["band_coverage_settled"] for r in good]
        times = [r["mu_convergence_s"] for r in good if r["mu_convergence_s"] is not None]
        errors = [abs(r["final_mu_error"]) for r in good]
        vy = [r["rmse_vy"] for r in good]
        lines.append(
            f"| {scenario} | {len(group)} | {len(group) - len(good)} | "
            f"{_fmt(min(coverage, default=math.nan))} | {_fmt(_quantile(coverage, 0.05))} | "
            f"{_fmt(_quantile(coverage, 0.5))} | {_fmt(_quantile(times, 0.5), 2)} | "
            f"{len(good) - len(times)} | {_fmt(_quantile(errors, 0.5))} | {_fmt(_quantile(vy, 0.5))} | "
            f"{_fmt(max(vy, default=math.nan))} |"
        )
    failed = [r for r in table_rows if r["error"] is not None]
    if failed:
        lines += ["", "## Failed runs", ""]
        lines += [f"- run {r['id']} ({r['scenario']}): {r['error']}" for r in failed[:20]]
        if len(failed) > 20:
            lines.append(f"- ... and {len(failed) - 20} more (column `error` of runs.parquet)")
    return "\n".join(lines) + "\n"


def plots(out: Path, table_rows: list[dict]) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = [r for r in table_rows if r["error"] is None]
    written = []
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = plt.get_cmap("tab20").colors
    for k, scenario in enumerate(dict.fromkeys(r["scenario"] for r in good)):
        group = [r for r in good if r["scenario"] == scenario]
        ax.scatter([r["peak_friction_use"] for r in group], [100 * r["band_coverage_settled"] for r in group],
                   s=12, label=scenario, color=colours[k % len(colours)], marker="os^D"[k // len(colours) % 4])
    ax.axhline(95, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("peak friction use |a| / (mu g)")
    ax.set_ylabel("band coverage from 0.5 s after onset [%]")
    ax.set_title("Coverage against friction use")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    written.append(out / "coverage-vs-use.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    axes[0].hist([r["final_mu_error"] for r in good], bins=30)
    axes[0].set_xlabel("final mu_est - mu")
    axes[1].hist([r["rmse_vy"] for r in good], bins=30)
    axes[1].set_xlabel("RMSE vy [m/s]")
    for a in axes:
        a.set_ylabel("runs")
    fig.tight_layout()
    written.append(out / "errors.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    return written
