"""Parameter studies: grids or lists of cases over any configuration key, run on Dask.

A study file (TOML)::

    [study]
    name = "table3"
    preset = "paper"            # or: config = "base.toml"
    seeds = 0                   # >0: that many random-irregularity seeds per case
    [study.set]                 # fixed overrides of the base
    "solver.time_step" = 1e-4
    [study.grid]                # full factorial over dotted keys ...
    "slab.thickness" = [0.2, 0.3, 0.4]
    "bearings.stiffness" = ["25 MN/m^2", "50 MN/m^2"]
    # ... or an explicit list:  [[study.cases]]  "slab.thickness" = 0.2

Every finished case is written at once, atomically, to ``OUT/cases/<digest>.json``
(the digest hashes the case's full configuration), so a re-run computes only
what is missing and yields the same table.  A failed case is recorded with its
error and does not stop the others.
"""

from __future__ import annotations

import itertools
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .config import ConfigError, SimulationConfig, load_config, read_toml

METRICS = (
    "max_rail_deflection",
    "max_slab_deflection",
    "max_rail_moment",
    "max_slab_moment",
    "max_contact_force",
    "min_contact_force",
    "max_foundation_force",
)
"""Metrics collected per case (at the first sensor, mid-track by default)."""

ISOLATION_METRICS = ("slab_frequency", "insertion_loss_20_100")
"""Frequency-domain isolation metrics (slabtrack.isolation) of every floating-slab case."""

METRICS = (*METRICS, *ISOLATION_METRICS)


def _band_metrics() -> tuple[str, ...]:
    from .bands import NOMINAL_THIRD_OCTAVE
    from .isolation import band_metric

    return tuple(band_metric(f) for f in NOMINAL_THIRD_OCTAVE)


BAND_METRICS = _band_metrics()
"""The band IL of every nominal 1/3-octave band, ``insertion_loss_<band>Hz`` [dB]."""

RECORD_METRICS = (*METRICS, "min_rail_moment", "min_slab_moment", *BAND_METRICS)
"""Every metric a case record may hold (what ``Result.metrics()`` gives); a record with
another name is rejected on resume, so a metric added to ``run_case`` belongs here."""

TABLE3_GRID = {
    "slab.thickness": [0.2, 0.3, 0.4],
    "bearings.stiffness": [25e6, 50e6, 70e6, 110e6],
    "vehicle.axle_load": [11000.0, 14500.0, 20000.0],
}
"""The paper's Table 3 (theory §7.3): 3 x 4 x 3 = 36 cases."""


@dataclass(frozen=True)
class Case:
    """One run of a study: its parameter values, seed and validated configuration."""

    index: int
    params: dict[str, Any]
    seed: int | None
    config: SimulationConfig

    @property
    def digest(self) -> str:
        """Hash of the full configuration: the case's identity on disk."""
        return self.config.digest()


@dataclass
class Study:
    """A parameter study: the base configuration and the cases derived from it."""

    name: str
    base: SimulationConfig
    keys: list[str]
    cases: list[Case]
    grid: dict[str, list[Any]] | None = None
    metrics: tuple[str, ...] = METRICS
    source: dict = field(default_factory=dict)


def _si_value(cfg: SimulationConfig, key: str) -> Any:
    node: Any = cfg
    for part in key.split("."):
        node = getattr(node, part)
    return node


def build_study(spec: dict | None = None, *, base_dir: Path | None = None) -> Study:
    """Build a :class:`Study` from the parsed ``[study]`` table (None: the paper's Table 3).

    Raises
    ------
    ConfigError
        Naming the study key and what is wrong, or the case whose configuration
        is invalid.
    """
    spec = dict(spec or {"name": "table3", "preset": "paper", "grid": TABLE3_GRID})
    allowed = {"name", "preset", "config", "seeds", "set", "grid", "cases", "metrics"}
    unknown = sorted(set(spec) - allowed)
    if unknown:
        raise ConfigError([(f"study.{unknown[0]}", spec[unknown[0]],
                            f"unknown key (known: {', '.join(sorted(allowed))})")])  # fmt: skip
    if "grid" in spec and "cases" in spec:
        raise ConfigError([("study.cases", "...", "give either study.grid or study.cases")])
    _check_types(spec)
    config_path = spec.get("config")
    if config_path is not None and base_dir is not None:
        config_path = base_dir / config_path
    base = load_config(config_path, preset=spec.get("preset"), overrides=spec.get("set", {}))
    metrics = tuple(spec.get("metrics", METRICS + _default_bands(base)))
    bad = [m for m in metrics if m not in METRICS + BAND_METRICS]
    if bad:
        raise ConfigError([("study.metrics", bad, f"unknown metric (known: "
                            f"{', '.join(METRICS)}, insertion_loss_<band>Hz)")])  # fmt: skip
    seeds = spec.get("seeds", 0)
    if not isinstance(seeds, int) or seeds < 0:
        raise ConfigError([("study.seeds", seeds, "must be a whole number >= 0")])
    if seeds and base.irregularity.type not in ("fra", "german"):
        problem = (f"needs a random irregularity (irregularity.type fra or german), the base "
                   f"has {base.irregularity.type!r}")  # fmt: skip
        raise ConfigError([("study.seeds", seeds, problem)])
    grid = spec.get("grid")
    if grid is not None:
        if not isinstance(grid, dict) or not grid:
            raise ConfigError([("study.grid", grid, "must map dotted keys to lists of values")])
        for key, values in grid.items():
            if not isinstance(values, list) or not values:
                raise ConfigError([(f"study.grid.{key}", values, "must be a non-empty list")])
            _check_distinct(base, key, values)
        keys = list(grid)
        rows = [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*grid.values())]
    else:
        rows = spec.get("cases")
        if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
            raise ConfigError([("study", "...", "give study.grid or a list of [[study.cases]]")])
        keys = list(dict.fromkeys(k for r in rows for k in r))
    cases: list[Case] = []
    for row in rows:
        for seed in range(seeds) if seeds else [None]:
            updates = dict(row) | ({"irregularity.seed": seed} if seed is not None else {})
            try:
                cfg = base.with_updates(updates)
            except ConfigError as exc:
                where = ", ".join(f"{k}={v!r}" for k, v in row.items())
                raise ConfigError([(f"study case ({where})", p[1], f"{p[0]}: {p[2]}")
                                   for p in exc.problems]) from None  # fmt: skip
            params = {k: _si_value(cfg, k) for k in keys}
            cases.append(Case(len(cases), params, seed, cfg))
    seen: dict[str, int] = {}
    for case in cases:
        if case.digest in seen:
            first = seen[case.digest]
            raise ConfigError([(f"study.cases[{case.index}]", case.params,
                                f"the same configuration as study.cases[{first}]: each case "
                                "must differ")])  # fmt: skip
        seen[case.digest] = case.index
    si_grid = None
    if grid is not None:
        si_grid = {k: sorted({c.params[k] for c in cases}) for k in keys}
    return Study(spec.get("name", "study"), base, keys, cases, si_grid, metrics, spec)


_TYPES = {
    "name": (str, "a string"),
    "preset": (str, "a preset name (string)"),
    "config": (str, "the path of a TOML file (string)"),
    "set": (dict, "a table of dotted keys and values"),
    "metrics": (list, "a list of metric names"),
}


def _check_types(spec: dict) -> None:
    """Each study key of the type it needs (``set = 5`` names ``study.set``)."""
    for key, (kind, what) in _TYPES.items():
        if key in spec and (not isinstance(spec[key], kind) or isinstance(spec[key], bool)):
            raise ConfigError([(f"study.{key}", spec[key], f"must be {what}")])
    if "metrics" in spec and not all(isinstance(m, str) for m in spec["metrics"]):
        raise ConfigError([("study.metrics", spec["metrics"], "must be a list of metric names")])


def _check_distinct(base: SimulationConfig, key: str, values: list) -> None:
    """Grid values of one key must differ once in SI units (``0.3`` and ``"0.3 m"`` do not)."""
    seen: dict[Any, Any] = {}
    for value in values:
        try:
            si = _si_value(base.with_updates({key: value}), key)
        except (ConfigError, AttributeError):
            continue  # reported with its case below
        marker = json.dumps(si, sort_keys=True, default=str)
        if marker in seen:
            raise ConfigError([(f"study.grid.{key}", values,
                                f"{value!r} repeats {seen[marker]!r} (both {si!r} in SI "
                                "units): give each value once")])  # fmt: skip
        seen[marker] = value


def load_study(path: str | Path | None) -> Study:
    """Read a study TOML file (``[study]`` table); None gives the paper's Table 3."""
    if path is None:
        return build_study(None)
    path = Path(path)
    data = read_toml(path, "study file")
    if "study" not in data or set(data) != {"study"} or not isinstance(data["study"], dict):
        raise ConfigError([("study file", str(path), "must hold exactly one [study] table")])
    return build_study(data["study"], base_dir=path.parent)


# ---- running ----------------------------------------------------------------------
def _default_bands(base: SimulationConfig) -> tuple[str, ...]:
    """The band-IL metrics of the base configuration's ``[isolation]`` bands."""
    from .bands import third_octave_bands

    iso = base.isolation
    try:
        labels = third_octave_bands(iso.band_min, iso.band_max).nominal
    except ValueError:
        return ()
    from .isolation import band_metric

    return tuple(band_metric(f) for f in labels)


def run_case(config_json: str) -> dict:
    """Run one case (on a worker): metrics and wall time, or the error."""
    from .checks import physics_warnings
    from .config import validate
    from .simulate import simulate

    started = time.perf_counter()
    said: list[str] = []  # the case's physics warnings: recorded, printed once by the CLI

    def outcome(**fields: Any) -> dict:
        return {**fields, "warnings": said, "wall_time": time.perf_counter() - started}

    try:
        cfg = validate(json.loads(config_json))
        # asked of the checks, not caught from the warnings module, whose state is the
        # process's: a worker running cases in threads would mix them up
        said = physics_warnings(cfg)
        res = simulate(cfg, warn=False)
        if not res.success:
            return outcome(status="failed", error=res.message)
        from .isolation import isolation_metrics

        metrics = {**res.metrics(), **isolation_metrics(cfg)}
        metrics = {k: v for k, v in metrics.items() if math.isfinite(v)}
        return outcome(status="ok", metrics=metrics, error="")
    except Exception as exc:  # noqa: BLE001 - recorded, the study goes on
        return outcome(status="failed", error=f"{type(exc).__name__}: {exc}")


def case_path(out_dir: Path, case: Case) -> Path:
    """Where a case's record lives."""
    return out_dir / "cases" / f"{case.digest}.json"


def _write_case(out_dir: Path, case: Case, outcome: dict) -> None:
    from .outputs import atomic_write
    from .records import record_text

    record = {
        "digest": case.digest,
        "index": case.index,
        "params": case.params,
        "seed": case.seed,
        **outcome,
        "config_toml": case.config.to_toml(),
    }
    text = record_text(json.loads(json.dumps(record)))  # checksum of the JSON as stored
    atomic_write(case_path(out_dir, case), lambda p: p.write_text(text))


def read_record(out_dir: Path, case: Case) -> dict | None:
    """The verified record of ``case`` (see :mod:`slabtrack.records`), None when absent.

    Raises
    ------
    slabtrack.records.RecordError
        The record exists but cannot be trusted.
    """
    from .records import verify_record

    path = case_path(out_dir, case)
    if not path.exists():
        return None
    return verify_record(path, case.digest, RECORD_METRICS)


def reject_bad_records(
    study: Study, out_dir: Path, log: Callable[[str], None] | None = None
) -> list[str]:
    """Verify every record of ``study``; move each bad one to ``cases/rejected/``.

    Returns
    -------
    list of str
        One line per rejected record: file, reason, where it went.
    """
    from .records import RecordError, reject

    lines = []
    for case in study.cases:
        try:
            read_record(out_dir, case)
        except RecordError as exc:
            path = case_path(out_dir, case)
            moved = reject(path)
            lines.append(f"rejected case record {path}: {exc}; moved to {moved}, "
                         "the case is computed again")  # fmt: skip
            if log is not None:
                log(lines[-1])
    return lines


def pending_cases(study: Study, out_dir: Path, retry_failed: bool = False) -> list[Case]:
    """Cases with no trusted record yet (and failed ones when ``retry_failed``)."""
    from .records import RecordError

    todo = []
    for case in study.cases:
        try:
            record = read_record(out_dir, case)
        except RecordError:
            record = None
        if record is None or (retry_failed and record["status"] != "ok"):
            todo.append(case)
    return todo


def run_study(
    study: Study,
    out_dir: str | Path,
    *,
    workers: int = 2,
    scheduler: str | None = None,
    retry_failed: bool = False,
    progress: Callable[[int, int], None] | None = None,
    force: bool = False,
    log: Callable[[str], None] | None = None,
    connect_timeout: float | None = None,
    worker_timeout: float | None = None,
) -> dict:
    """Run the missing cases of ``study`` on dask.distributed, writing each as it finishes.

    Parameters
    ----------
    study : Study
        The cases.
    out_dir : path
        Output folder; ``cases/`` inside holds one JSON record per case.
    workers : int
        Worker processes of the LocalCluster (ignored with ``scheduler``).
    scheduler : str, optional
        Address of a running Dask scheduler, e.g. ``tcp://10.0.0.5:8786``.
    progress : callable, optional
        ``progress(done, total)`` after each finished case (done counts earlier runs).
    force : bool
        Run into a folder that holds another study (``study.json``).
    log : callable, optional
        ``log(line)`` for each record rejected on resume.
    connect_timeout, worker_timeout : float, optional
        With ``scheduler``: seconds to reach it, and to wait for its first worker
        (defaults :data:`slabtrack.cluster.CONNECT_TIMEOUT`, ``WORKER_TIMEOUT``).

    Returns
    -------
    dict
        ``computed``, ``skipped``, ``failed`` counts, ``seconds`` (cluster included),
        ``rejected``: one line per record that failed verification, and ``warnings``:
        each distinct warning of the cases computed, with the number of cases that
        gave it (each case's own are in its record).

    Raises
    ------
    slabtrack.outputs.OutputError
        ``out_dir`` is a file, cannot be written, or holds another study.
    ValueError
        A malformed ``scheduler`` address.
    slabtrack.cluster.SchedulerError
        The scheduler does not answer, or has no workers, in time.
    """
    from dask.distributed import as_completed

    from . import cluster as dask_cluster
    from .outputs import remove_stale_temporaries
    from .records import claim_folder

    out_dir = Path(out_dir)
    if scheduler is not None:
        dask_cluster.scheduler_address(scheduler)  # malformed: before anything is written
    new_folder = not out_dir.exists()
    claim_folder(out_dir, study.name, [c.digest for c in study.cases], force)
    (out_dir / "cases").mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(out_dir / "cases", ".json")  # left by a killed run
    remove_stale_temporaries(out_dir)
    started = time.perf_counter()
    rejected = reject_bad_records(study, out_dir, log)
    todo = pending_cases(study, out_dir, retry_failed)
    total = len(study.cases)
    done = total - len(todo)
    failed = 0
    said: dict[str, int] = {}
    if progress is not None:
        progress(done, total)
    if todo:
        timeouts = {
            "connect_timeout": dask_cluster.CONNECT_TIMEOUT
            if connect_timeout is None else connect_timeout,
            "worker_timeout": dask_cluster.WORKER_TIMEOUT
            if worker_timeout is None else worker_timeout,
        }  # fmt: skip
        try:
            with dask_cluster.dask_client(scheduler, workers, **timeouts) as client:
                futures = {
                    client.submit(run_case, json.dumps(c.config.model_dump(mode="json")),
                                  key=f"case-{c.digest}", pure=False): c
                    for c in todo
                }  # fmt: skip
                for future in as_completed(futures):
                    outcome = future.result()
                    _write_case(out_dir, futures[future], outcome)
                    failed += outcome["status"] != "ok"
                    for message in outcome.get("warnings", []):
                        said[message] = said.get(message, 0) + 1
                    done += 1
                    if progress is not None:
                        progress(done, total)
        except dask_cluster.SchedulerError:  # raised before any case ran
            if new_folder:
                _remove_empty_study(out_dir)  # leave no folder behind
            raise
    return {"computed": len(todo), "skipped": total - len(todo), "failed": failed,
            "seconds": time.perf_counter() - started, "rejected": rejected,
            "warnings": said}  # fmt: skip


def _remove_empty_study(out_dir: Path) -> None:
    """Remove a study folder this run created, when it holds no case record."""
    from .records import STUDY_FILE

    cases = out_dir / "cases"
    if cases.is_dir() and not any(cases.iterdir()):
        cases.rmdir()
    (out_dir / STUDY_FILE).unlink(missing_ok=True)
    if not any(out_dir.iterdir()):
        out_dir.rmdir()


# ---- collecting ---------------------------------------------------------------------
def collect(study: Study, out_dir: str | Path):  # noqa: ANN201
    """One tidy table (pandas DataFrame), one row per case in study order."""
    import pandas as pd

    out_dir = Path(out_dir)
    rows = []
    from .records import RecordError

    for case in study.cases:
        try:
            record = read_record(out_dir, case) or {"status": "missing"}
        except RecordError:
            record = {"status": "missing"}
        row = {"case": case.index, **case.params, "seed": case.seed}
        metrics = record.get("metrics", {})
        for m in study.metrics:
            row[m] = metrics.get(m, math.nan)
        row["wall_time"] = record.get("wall_time", math.nan)
        row["status"] = record.get("status", "missing")
        row["error"] = record.get("error", "")
        row["digest"] = case.digest
        rows.append(row)
    return pd.DataFrame(rows)


def coordinate_name(key: str) -> str:
    """The results.nc name of a dotted configuration key: ``slab.thickness`` ->
    ``slab_thickness`` (attribute access, ``ds.slab_thickness``)."""
    return key.replace(".", "_")


def to_dataset(study: Study, table):  # noqa: ANN001, ANN201
    """xarray Dataset of the metrics with the varied parameters as dimensions
    (grid studies), or over a ``case`` dimension (lists of cases).

    Values stay in SI units; every variable and coordinate has a ``units``
    attribute, and a varied key is named with underscores (:func:`coordinate_name`)
    with the dotted key in its ``config_key`` attribute.
    """
    from .report import header, quantity

    metrics = list(study.metrics) + ["wall_time"]
    frame = table.copy()
    if study.grid is not None:
        index = [k for k in study.keys] + (["seed"] if table["seed"].notna().any() else [])
        ds = frame.set_index(index)[metrics].to_xarray()
    else:
        ds = frame.set_index("case")[metrics + study.keys].to_xarray()
    for m in metrics:
        ds[m].attrs["units"] = quantity(m)[0]
        ds[m].attrs["long_name"] = header(m).rsplit(" [", 1)[0]
    ds = ds.rename({k: coordinate_name(k) for k in study.keys})
    for key in study.keys:
        var = ds[coordinate_name(key)]
        var.attrs["config_key"] = key
        var.attrs["long_name"] = key
        si = quantity(key)[0]
        if si:
            var.attrs["units"] = si
    ds.attrs["study"] = study.name
    ds.attrs["base_config_toml"] = study.base.to_toml()
    return ds


def write_outputs(study: Study, out_dir: str | Path) -> dict[str, Path]:
    """Table (CSV, Parquet), Dataset (NetCDF), figures and report.md in ``out_dir``."""
    from .outputs import atomic_write, write_netcdf

    out_dir = Path(out_dir)
    table = collect(study, out_dir)
    paths = {
        "csv": atomic_write(out_dir / "results.csv", lambda p: table.to_csv(p, index=False)),
        "parquet": atomic_write(
            out_dir / "results.parquet", lambda p: table.to_parquet(p, index=False)
        ),  # fmt: skip
    }
    complete = table[table.status == "ok"]
    if len(complete):
        ds = to_dataset(study, complete)
        paths["netcdf"] = atomic_write(out_dir / "results.nc", lambda p: write_netcdf(ds, p))
    from .report import write_report

    paths.update(write_report(study, table, out_dir))
    return paths
