"""A campaign file (TOML) and the runs drawn from it.

A campaign names scenarios, the parameters it disperses (each with its distribution), the
sensor faults it injects and the noise seeds; `draw` turns it into runs. Run i is drawn
from its own generator, seeded by (campaign seed, i): the same seed gives the same runs
whatever the number of workers, and the first 24 runs of a 1000-run campaign are the runs
of the 24-run campaign.
"""

from __future__ import annotations

import tomllib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"

#: Draws are cut at this many standard deviations (a stiffness never turns negative), as
#: the bench's own dispersion does.
TRUNCATE_SIGMAS = 3.0


class CampaignError(Exception):
    """A campaign file a user must fix: the message names the entry."""


@dataclass(frozen=True)
class Dispersion:
    """One dispersed parameter, "Component.variable"."""

    name: str
    nominal: float
    #: "normal" (sigma absolute) or "uniform" (low, high)
    kind: str
    sigma: float = 0.0
    low: float = 0.0
    high: float = 0.0
    #: a parameter that moves the other way, keeping the sum (lf and lr: the wheelbase)
    keep_sum_with: str | None = None
    keep_sum_nominal: float = 0.0
    #: the range the value is clipped to (a model's valid range, e.g. the Magic Formula's C)
    clip: tuple[float, float] | None = None

    def draw(self, rng: np.random.Generator) -> tuple[float, float]:
        """(value, z): z is how many sigma from nominal (0 for a uniform draw)."""
        if self.kind == "uniform":
            value, z = float(rng.uniform(self.low, self.high)), 0.0
        else:
            z = float(np.clip(rng.standard_normal(), -TRUNCATE_SIGMAS, TRUNCATE_SIGMAS))
            value = self.nominal + self.sigma * z
        if self.clip:
            value = min(max(value, self.clip[0]), self.clip[1])
        return value, z


@dataclass(frozen=True)
class Fault:
    name: str
    weight: float
    set: dict[str, float | int | bool]


@dataclass(frozen=True)
class Keep:
    """Which runs keep their time series: the `worst` runs by `metric`."""

    metric: str
    worst: int
    #: True: the lowest values are the worst (coverage); False: the highest (errors)
    lowest: bool


@dataclass(frozen=True)
class ScenarioChoice:
    """A scenario and the variants a run of it draws from."""

    id: str
    mu_inits: list[float | None]
    mirror: list[bool]


@dataclass
class Campaign:
    name: str
    runs: int
    seed: int
    mode: str
    #: taken in turn: run i runs scenarios[i % len]
    scenarios: list[ScenarioChoice]
    dispersions: list[Dispersion]
    faults: list[Fault]
    #: noise seeds are drawn from 1..noise_seeds (0: the scenario's own seed)
    noise_seeds: int
    keep: Keep | None
    source: Path = field(default=Path())


@dataclass(frozen=True)
class RunSpec:
    """One run: what the bench is asked to simulate, and what was drawn for it."""

    id: int
    scenario: str
    mode: str
    mu_init: float | None
    mirror: bool
    fault: str
    noise_seed: int | None
    #: "Component.variable" -> value, every override of this run (draws and fault)
    set: dict[str, float | int | bool]
    #: dispersed parameter -> z (sigmas from nominal)
    z: dict[str, float]

    def request(self) -> dict:
        """The bench's batch request (`bench batch`)."""
        return {
            "id": self.id,
            "scenario": self.scenario,
            "mode": self.mode,
            "mu_init": self.mu_init,
            "mirror": self.mirror,
            "set": self.set,
        }

    def bench_run_args(self) -> list[str]:
        """The same run as `bench run` arguments."""
        args = ["run", self.scenario, "--mode", self.mode]
        if self.mu_init is not None:
            args += ["--mu-init", repr(self.mu_init)]
        if self.mirror:
            args.append("--mirror")
        for key, value in self.set.items():
            text = str(value).lower() if isinstance(value, bool) else repr(value)
            args += ["--set", f"{key}={text}"]
        return args


def ssd_bindings(ssp: Path) -> dict[str, float]:
    """The parameter values the system file binds, "Component.variable" -> value."""
    try:
        with zipfile.ZipFile(ssp) as archive:
            root = ET.fromstring(archive.read("SystemStructure.ssd"))
    except (OSError, KeyError, zipfile.BadZipFile, ET.ParseError) as e:
        raise CampaignError(f"cannot read the system file {ssp}: {e}") from e
    values: dict[str, float] = {}
    for component in root.iter(f"{SSD}Component"):
        name = component.get("name")
        for parameter in component.iter(f"{SSV}Parameter"):
            for child in parameter:
                raw = child.get("value")
                if raw is None:
                    continue
                try:
                    values[f"{name}.{parameter.get('name')}"] = float(raw)
                except ValueError:
                    pass
    return values


def _nominal(bound: dict[str, float], key: str, where: str) -> float:
    if key not in bound:
        raise CampaignError(f"{where}: the system file binds no value to {key} (bind it in the SSD, or give `nominal`)")
    return bound[key]


def _dispersion(name: str, entry: dict, bound: dict[str, float], where: str) -> Dispersion:
    known = {"nominal", "sigma", "sigma_rel", "declared_by", "scale", "uniform", "keep_sum_with", "clip"}
    unknown = set(entry) - known
    if unknown:
        raise CampaignError(f"{where}: unknown keys {sorted(unknown)} (known: {sorted(known)})")
    if "." not in name:
        raise CampaignError(f"{where}: expected \"Component.variable\"")
    nominal = float(entry["nominal"]) if "nominal" in entry else None
    keep_sum_with = entry.get("keep_sum_with")
    keep_sum_nominal = _nominal(bound, keep_sum_with, where) if keep_sum_with else 0.0
    clip = _range(entry["clip"], f"{where}: clip") if "clip" in entry else None
    if "uniform" in entry:
        low, high = _range(entry["uniform"], f"{where}: uniform")
        return Dispersion(name, nominal or 0.0, "uniform", low=low, high=high,
                          keep_sum_with=keep_sum_with, keep_sum_nominal=keep_sum_nominal, clip=clip)
    if nominal is None:
        nominal = _nominal(bound, name, where)
    ways = [k for k in ("sigma", "sigma_rel", "declared_by") if k in entry]
    if len(ways) != 1:
        raise CampaignError(f"{where}: give exactly one of sigma, sigma_rel, declared_by, uniform")
    if "sigma" in entry:
        sigma = float(entry["sigma"])
    elif "sigma_rel" in entry:
        sigma = float(entry["sigma_rel"]) * abs(nominal)
    else:
        # the observer's declared uncertainty, as the bench's dispersion uses it
        declared = _nominal(bound, entry["declared_by"], where)
        scale = entry.get("scale", "relative")
        if scale not in ("relative", "absolute"):
            raise CampaignError(f"{where}: scale must be \"relative\" or \"absolute\"")
        sigma = declared * abs(nominal) if scale == "relative" else declared
    if not sigma >= 0.0:
        raise CampaignError(f"{where}: the standard deviation must be >= 0 (got {sigma})")
    return Dispersion(name, nominal, "normal", sigma=sigma,
                      keep_sum_with=keep_sum_with, keep_sum_nominal=keep_sum_nominal, clip=clip)


def _range(value, where: str) -> tuple[float, float]:
    try:
        low, high = (float(x) for x in value)
    except (TypeError, ValueError):
        raise CampaignError(f"{where} needs [low, high]") from None
    if not low < high:
        raise CampaignError(f"{where} needs [low, high] with low < high")
    return low, high


def load(path: Path, ssp: Path) -> Campaign:
    """Reads and checks a campaign file; nominal values come from the SSP's system file."""
    try:
        data = tomllib.loads(path.read_text())
    except OSError as e:
        raise CampaignError(f"cannot read the campaign file {path}: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise CampaignError(f"{path}: {e}") from e
    bound = ssd_bindings(ssp)
    top = {"name", "runs", "seed", "mode", "scenario", "dispersion", "fault", "noise", "keep"}
    unknown = set(data) - top
    if unknown:
        raise CampaignError(f"{path}: unknown sections {sorted(unknown)} (known: {sorted(top)})")
    scenarios = []
    for k, entry in enumerate(data.get("scenario", [])):
        if "id" not in entry:
            raise CampaignError(f"{path}: [[scenario]] {k} needs an id (a scenario id, file stem or path)")
        mu_inits = [float(m) for m in entry.get("mu_init", [])] or [None]
        mirror = [bool(m) for m in entry.get("mirror", [False])]
        scenarios.append(ScenarioChoice(str(entry["id"]), mu_inits, mirror))
    if not scenarios:
        raise CampaignError(f"{path}: name at least one [[scenario]]")
    mode = data.get("mode", "extended")
    if mode not in ("extended", "paper"):
        raise CampaignError(f"{path}: mode must be \"extended\" or \"paper\"")
    dispersions = [
        _dispersion(name, entry, bound, f"{path}: [dispersion] {name}")
        for name, entry in data.get("dispersion", {}).items()
    ]
    faults = []
    for k, entry in enumerate(data.get("fault", [{"name": "none"}])):
        weight = float(entry.get("weight", 1.0))
        if not weight > 0:
            raise CampaignError(f"{path}: [[fault]] {k}: weight must be > 0")
        faults.append(Fault(entry.get("name", f"fault{k}"), weight, dict(entry.get("set", {}))))
    keep = None
    if "keep" in data:
        entry = data["keep"]
        keep = Keep(entry.get("metric", "band_coverage_settled"), int(entry.get("worst", 3)),
                    bool(entry.get("lowest", True)))
    runs = int(data.get("runs", 24))
    if runs < 1:
        raise CampaignError(f"{path}: runs must be >= 1")
    return Campaign(
        name=data.get("name", path.stem),
        runs=runs,
        seed=int(data.get("seed", 1)),
        mode=mode,
        scenarios=scenarios,
        dispersions=dispersions,
        faults=faults,
        noise_seeds=int(data.get("noise", {}).get("seeds", 0)),
        keep=keep,
        source=path,
    )


def draw(campaign: Campaign, runs: int, seed: int) -> list[RunSpec]:
    """Runs 0..runs-1, each from its own generator (see the module's doc)."""
    weights = np.array([f.weight for f in campaign.faults])
    weights = weights / weights.sum()
    out = []
    for i in range(runs):
        rng = np.random.default_rng([seed, i])
        choice = campaign.scenarios[i % len(campaign.scenarios)]
        scenario = choice.id
        mu_init = choice.mu_inits[int(rng.integers(len(choice.mu_inits)))]
        mirror = choice.mirror[int(rng.integers(len(choice.mirror)))]
        fault = campaign.faults[int(rng.choice(len(campaign.faults), p=weights))]
        settings: dict[str, float | int | bool] = {}
        z: dict[str, float] = {}
        for d in campaign.dispersions:
            value, z[d.name] = d.draw(rng)
            settings[d.name] = value
            if d.keep_sum_with:
                settings[d.keep_sum_with] = d.nominal + d.keep_sum_nominal - value
        settings.update(fault.set)
        noise_seed = int(rng.integers(1, campaign.noise_seeds + 1)) if campaign.noise_seeds > 0 else None
        if noise_seed is not None:
            settings["Plant.noiseSeed"] = noise_seed
        out.append(RunSpec(i, scenario, campaign.mode, mu_init, mirror, fault.name, noise_seed, settings, z))
    return out
